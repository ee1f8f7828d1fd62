#include "sim/scene/scene_loader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <toml++/toml.h>
#include "sim/core/error.h"
#include "sim/scene/checked_table.h"
#include "sim/scene/default_scene_text.h"
#include "sim/scene/memory_estimate.h"
#include "sim/scene/scene_schema.h"
#include "sim/scene/scene_sections.h"
#include "sim/scene/spelling.h"

namespace bubbles {

std::string scene_text_hash(const std::string& text) {
  // FNV-1a, 64 bit: offset basis 0xcbf29ce484222325, prime 0x100000001b3.
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

namespace {

int line_of(const toml::node& n) { return int(n.source().begin.line); }

std::string describe(const toml::node& n) {
  std::ostringstream s;
  if (n.is_string()) s << "the string \"" << n.as_string()->get() << "\"";
  else if (n.is_integer()) s << "the integer " << n.as_integer()->get();
  else if (n.is_floating_point()) s << "the float " << format_number(n.as_floating_point()->get());
  else if (n.is_boolean()) s << "the boolean " << (n.as_boolean()->get() ? "true" : "false");
  else if (n.is_array()) s << "an array";
  else if (n.is_table()) s << "a table";
  else s << "a date/time";
  return s.str();
}

// Keys of a table in file order (toml++ iterates in key order), so the first error
// reported is the first in the file.
std::vector<std::pair<const toml::key*, const toml::node*>> in_file_order(const toml::table& t) {
  std::vector<std::pair<const toml::key*, const toml::node*>> out;
  for (auto&& [k, v] : t) out.emplace_back(&k, &v);
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a.first->source().begin.line < b.first->source().begin.line;
  });
  return out;
}

std::vector<std::string> key_names(const SectionSpec& s) {
  std::vector<std::string> names;
  for (const KeySpec& k : s.keys) names.push_back(k.name);
  return names;
}

std::string header(const SectionSpec& s) { return s.array ? "[[" + s.name + "]]" : "[" + s.name + "]"; }

std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates) {
  const std::string best = closest_name(word, candidates);
  return best.empty() ? std::string() : "; did you mean '" + best + "'?";
}

// One number of a Float or Vec3 key: integer or float, not NaN, +inf only if allowed.
double check_number(const toml::node& n, const KeySpec& k, const std::string& file, const std::string& key,
                    const std::string& what) {
  const int line = line_of(n);
  double v = 0;
  if (n.is_integer()) v = double(n.as_integer()->get());
  else if (n.is_floating_point()) v = n.as_floating_point()->get();
  else throw InputError(file, line, key, "expected a number" + what + ", got " + describe(n), allowed_text(k));
  if (std::isnan(v)) throw InputError(file, line, key, what.empty() ? "is nan" : what.substr(1) + " is nan", allowed_text(k));
  if (std::isinf(v) && !(k.range.allow_inf && v > 0))
    throw InputError(file, line, key, (what.empty() ? "" : what.substr(1) + " ") + "is infinite", allowed_text(k));
  if (!k.range.contains(v))
    throw InputError(file, line, key, (what.empty() ? "" : what.substr(1) + " = ") + format_number(v) + " is out of range",
                     allowed_text(k));
  return v;
}

KeyValue check_value(const toml::node& n, const KeySpec& k, const std::string& file, const std::string& key) {
  const int line = line_of(n);
  auto fail = [&](const std::string& msg) -> void { throw InputError(file, line, key, msg, allowed_text(k)); };
  KeyValue v;
  switch (k.type) {
    case KeyType::Bool:
      if (!n.is_boolean()) fail("expected true or false, got " + describe(n));
      v.b = n.as_boolean()->get();
      break;
    case KeyType::Int:
      if (!n.is_integer()) fail("expected an integer, got " + describe(n));
      v.i = n.as_integer()->get();
      if (!k.range.contains(double(v.i))) fail(std::to_string(v.i) + " is out of range");
      break;
    case KeyType::Float: v.f = check_number(n, k, file, key, ""); break;
    case KeyType::String:
      if (!n.is_string()) fail("expected a string, got " + describe(n));
      v.s = n.as_string()->get();
      if (v.s.empty()) fail("is empty");
      break;
    case KeyType::Choice:
      if (!n.is_string()) fail("expected a string, got " + describe(n));
      v.s = n.as_string()->get();
      if (std::find(k.choices.begin(), k.choices.end(), v.s) == k.choices.end())
        fail("\"" + v.s + "\" is not a known choice" + did_you_mean(v.s, k.choices));
      break;
    case KeyType::Vec3: {
      if (!n.is_array()) fail("expected an array of 3 numbers [x, y, z], got " + describe(n));
      const toml::array& a = *n.as_array();
      if (a.size() != 3) fail("expected 3 numbers [x, y, z], got " + std::to_string(a.size()));
      for (size_t c = 0; c < 3; ++c)
        v.v[c] = check_number(*a.get(c), k, file, key, std::string(" ") + "xyz"[c]);
      break;
    }
    case KeyType::Table: break;  // handled by check_table
  }
  return v;
}

// Validates `t` against `spec`: unknown keys, types, ranges, required keys; fills defaults.
CheckedTable check_table(const toml::table& t, const SectionSpec& spec, const std::string& file,
                         const std::string& path, int line) {
  CheckedTable out(&spec, file, path, line);
  for (const auto& [key, node] : in_file_order(t)) {
    const std::string name(key->str());
    if (find_key(spec, name)) continue;
    throw InputError(file, int(key->source().begin.line), out.dotted(name),
                     "unknown key in " + header(spec) + did_you_mean(name, key_names(spec)),
                     "keys of " + header(spec) + ": " + [&] {
                       std::string list;
                       for (const KeySpec& k : spec.keys) list += (list.empty() ? "" : ", ") + k.name;
                       return list;
                     }());
  }
  for (const KeySpec& k : spec.keys) {
    const toml::node* n = t.get(k.name);
    const std::string key = out.dotted(k.name);
    if (k.type == KeyType::Table) {
      const SectionSpec* sub = find_section(k.subsection);
      BUBBLES_CHECK(sub != nullptr);
      if (n && !n->is_table())
        throw InputError(file, line_of(*n), key, "expected a table, got " + describe(*n), allowed_text(k));
      static const toml::table empty;
      const toml::table& st = n ? *n->as_table() : empty;
      const int sub_line = n ? line_of(*n) : line;
      out.set_table(k.name, check_table(st, *sub, file, key, sub_line), n != nullptr, sub_line);
    } else if (n) {
      out.set(k.name, check_value(*n, k, file, key), true, line_of(*n));
    } else if (k.presence == Presence::Required) {
      throw InputError(file, line, key, "is required in " + header(spec), allowed_text(k));
    } else {
      out.set(k.name, k.default_value, false, line);
    }
  }
  return out;
}

std::string top_level_names() {
  std::string list;
  for (const SectionSpec& s : scene_schema())
    if (!s.nested) list += (list.empty() ? "" : ", ") + header(s);
  return list;
}

// Cell indices are int (Array3, Vec3i): at most 2^31 - 1 cells.
constexpr int64_t kMaxCells = 2147483647;

std::string gib(uint64_t bytes) {
  std::ostringstream s;
  s.precision(3);
  s << double(bytes) / double(1ull << 30) << " GiB";
  return s.str();
}

// Largest domain.cells <= `cells` whose estimate fits `budget`, preferring one whose y and
// z extents are whole cells; 0 when not even the smallest grid fits.
int64_t largest_cells(const std::array<double, 3>& extent, int64_t cells, bool slab, const SolverSettings& solver,
                      uint64_t budget) {
  const int64_t smallest = int64_t(find_key(*find_section("domain"), "cells")->range.lo);
  auto fits = [&](int64_t c) {
    const Vec3i res = derive_resolution(extent, c, slab);
    return res.volume() <= kMaxCells && estimate_run_memory(res, solver).total() <= budget;
  };
  if (!fits(smallest)) return 0;
  int64_t lo = smallest, hi = cells;  // fits(lo), !fits(hi)
  while (hi - lo > 1) {
    const int64_t mid = lo + (hi - lo) / 2;
    (fits(mid) ? lo : hi) = mid;
  }
  auto whole = [&](int64_t c) {
    const double dx = extent[0] / double(c);
    for (int a = 1; a < (slab ? 2 : 3); ++a) {
      const double n = extent[size_t(a)] / dx;
      if (std::round(n) < 1.0 || std::fabs(n - std::round(n)) > 1e-3) return false;
    }
    return true;
  };
  for (int64_t c = lo; c >= smallest; --c)
    if (whole(c) && fits(c)) return c;
  return lo;
}

// Rejects a grid whose estimated memory exceeds the budget, before anything allocates.
void check_memory(const CheckedTable& domain, const Scene& scene, uint64_t budget, bool machine_budget) {
  const MemoryEstimate m = estimate_run_memory(scene.domain.res, scene.solver);
  if (m.total() <= budget && scene.domain.res.volume() <= kMaxCells) return;
  const Vec3i r = scene.domain.res;
  const auto lo = domain.vec3("min"), hi = domain.vec3("max");
  const std::array<double, 3> extent{hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
  const int64_t best = largest_cells(extent, domain.integer("cells"), scene.domain.slab(), scene.solver, budget);
  std::ostringstream msg;
  msg << "the grid " << r.x << " x " << r.y << " x " << r.z;
  if (r.volume() > kMaxCells) {
    msg << " has " << r.volume() << " cells, more than the " << kMaxCells << " that cell indices allow";
  } else {
    msg << " needs an estimated " << gib(m.total()) << " (grid " << gib(m.grid) << ", multigrid "
        << gib(m.multigrid) << ", PLS particles " << gib(m.particles);
    if (m.two_phase > 0) msg << ", two-phase coefficients " << gib(m.two_phase);
    if (m.face_density > 0) msg << ", face densities " << gib(m.face_density);
    if (m.viscosity > 0) msg << ", viscosity " << gib(m.viscosity);
    if (m.curvature > 0) msg << ", curvature " << gib(m.curvature);
    msg << "), more than the " << gib(budget)
        << " allowed";
    if (machine_budget)
      msg << " (" << int(kMemoryFraction * 100) << "% of this machine's " << gib(physical_memory_bytes()) << ")";
  }
  const std::string allowed = best > 0 ? "domain.cells <= " + std::to_string(best) + " for this domain and solver on " +
                                             (machine_budget ? "this machine" : "this budget")
                                       : "no grid of this domain fits; shrink the domain or turn PLS off";
  domain.fail("cells", msg.str(), allowed);
}

}  // namespace

Scene load_scene_text(const std::string& text, const std::string& file_label, const SceneLoadOptions& options) {
  toml::table root;
  try {
    root = toml::parse(text, file_label);
  } catch (const toml::parse_error& e) {
    throw InputError(file_label, int(e.source().begin.line), "", "TOML syntax error: " + std::string(e.description()),
                     "TOML v1.0 syntax");
  }

  // 1. Validate every table against the schema, in file order.
  std::map<std::string, std::vector<CheckedTable>> checked;
  for (const auto& [key, node] : in_file_order(root)) {
    const std::string name(key->str());
    const int line = int(key->source().begin.line);
    const SectionSpec* s = find_section(name);
    if (s && s->nested) s = nullptr;
    if (!s) {
      std::vector<std::string> names;
      for (const SectionSpec& sec : scene_schema())
        if (!sec.nested) names.push_back(sec.name);
      std::string msg = node->is_table() || node->is_array() ? "unknown table" : "unknown top-level key";
      std::string hint = did_you_mean(name, names);
      if (hint.empty() && !node->is_table())
        for (const SectionSpec& sec : scene_schema())
          if (find_key(sec, name)) {
            hint = "; it is a key of " + header(sec) + " and belongs under that table";
            break;
          }
      throw InputError(file_label, line, name, msg + hint, "tables: " + top_level_names());
    }
    std::vector<CheckedTable>& list = checked[name];
    if (s->array) {
      if (node->is_table())
        throw InputError(file_label, line, name, "must be an array of tables: write [[" + name + "]], not [" + name + "]",
                         "one or more [[" + name + "]] tables");
      const toml::array* arr = node->as_array();
      if (!arr || !(arr->empty() || arr->is_array_of_tables()))
        throw InputError(file_label, line, name, "expected an array of tables, got " + describe(*node),
                         "one or more [[" + name + "]] tables");
      for (size_t n = 0; n < arr->size(); ++n) {
        const toml::table& t = *arr->get(n)->as_table();
        list.push_back(check_table(t, *s, file_label, name + "[" + std::to_string(n) + "]", line_of(t)));
      }
    } else {
      if (!node->is_table())
        throw InputError(file_label, line, name,
                         node->is_array_of_tables() ? "must be a single table: write [" + name + "], not [[" + name + "]]"
                                                    : "expected a table, got " + describe(*node),
                         "one [" + name + "] table");
      list.push_back(check_table(*node->as_table(), *s, file_label, name, line_of(*node)));
    }
  }
  for (const SectionSpec& s : scene_schema()) {
    if (s.nested || checked.count(s.name)) continue;
    if (s.required)
      throw InputError(file_label, 1, s.name, "the scene has no " + header(s) + " table",
                       "a " + header(s) + " table with its required keys");
    // Absent optional single tables still apply their defaults.
    if (!s.array) {
      checked[s.name].push_back(check_table(toml::table{}, s, file_label, s.name, 1));
      checked[s.name].back().set_written(false);
    }
  }

  // 2. Apply in schema order: [domain] is built before the shapes that are checked against it.
  Scene scene;
  scene.source_file = file_label;
  scene.hash = scene_text_hash(text);
  scene.source_text = text;
  scene.name = std::filesystem::path(file_label).stem().string();
  if (scene.name.empty()) scene.name = "scene";
  for (const SectionSpec& s : scene_schema()) {
    if (s.nested) continue;
    for (const CheckedTable& t : checked[s.name]) s.apply(t, scene);
  }

  // 3. Whole-scene checks.
  if (scene.water.empty() && scene.sources.empty())
    throw InputError(file_label, 1, "water", "the scene has no [[water]] and no [[source]]: there is no water",
                     "at least one [[water]] or [[source]] table");
  if (scene.solver.volume_correction) {
    // The start volume is the target only when nothing enters or leaves.
    const CheckedTable& solver = checked["solver"].front();
    if (!scene.sources.empty())
      solver.fail("volume_correction", "volume_correction = true with [[source]] inflow: the volume is meant to change",
                  "false when the scene has a [[source]]");
    for (WallType w : scene.domain.walls)
      if (w == WallType::Open)
        solver.fail("volume_correction", "volume_correction = true with an open wall: water may leave the domain",
                    "false unless every [domain.walls] face is closed or no-slip");
  }
  {
    // [[emitter]] turns bubbles on unless [bubbles] enabled says otherwise.
    const CheckedTable& bt = checked["bubbles"].front();
    BubbleScene& b = scene.bubbles;
    if (!bt.present("enabled") && !b.system.emitters.empty()) b.enabled = true;
    if (b.enabled && b.escaped_air && bt.present("escaped_air") && !scene.solver.particle_level_set)
      bt.fail("escaped_air", "escaped_air = true needs the particle level set, but [solver] particle_level_set = false",
              "false when particle_level_set = false");
  }
  const bool machine = options.memory_budget_bytes == 0;
  check_memory(checked["domain"].front(), scene, machine ? default_memory_budget_bytes() : options.memory_budget_bytes,
               machine);
  return scene;
}

Scene load_scene_text(const std::string& text, const std::string& file_label) {
  return load_scene_text(text, file_label, SceneLoadOptions{});
}

Scene load_scene_file(const std::string& path, const SceneLoadOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(path, 0, "", std::filesystem::exists(path, ec) ? "is not a regular file" : "no such scene file",
                     "a readable TOML scene file");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw InputError(path, 0, "", "cannot read the scene file", "a readable TOML scene file");
  return load_scene_text(text.str(), path, options);
}

Scene load_scene_file(const std::string& path) { return load_scene_file(path, SceneLoadOptions{}); }

const std::string& builtin_default_scene_text() {
  static const std::string text = default_scene_toml();
  return text;
}

Scene builtin_default_scene() { return load_scene_text(builtin_default_scene_text(), "<builtin>"); }

}  // namespace bubbles
