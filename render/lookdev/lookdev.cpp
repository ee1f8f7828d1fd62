// --vary parsing, the lookdev keys and the variant product (no rendering here; that is
// run_lookdev.cpp).
#include "render/lookdev/lookdev.h"

#include <algorithm>
#include <charconv>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <set>
#include <sstream>

#include "sim/core/error.h"
#include "sim/scene/spelling.h"

namespace bubbles::render {
namespace {

enum class ValueKind { Real, Integer, Environment };

// One --vary key: what it sets, its allowed closed range [lo, hi] (lo_open: (lo, hi]).
struct KeySpec {
  const char* name;
  const char* help;
  ValueKind kind;
  double lo, hi;
  bool lo_open;
  void (*set)(RenderSettings&, double);
};

void set_ior(RenderSettings& s, double v) {
  // Physical water has one IOR at every interface: bubble walls follow ior when they had
  // the same IOR; a bubble_ior value (applied after ior, key order) decouples them.
  if (s.water.bubble_ior == s.water.ior) s.water.bubble_ior = float(v);
  s.water.ior = float(v);
}

// In application order (ior before bubble_ior).
const std::vector<KeySpec>& key_specs() {
  static const std::vector<KeySpec> specs = {
      {"ior", "IOR of water against air (bubble walls follow unless bubble_ior differs)", ValueKind::Real, 1.0, 3.0, false,
       set_ior},
      {"bubble_ior", "IOR used at bubble walls only", ValueKind::Real, 1.0, 3.0, false,
       [](RenderSettings& s, double v) { s.water.bubble_ior = float(v); }},
      {"absorption_scale", "multiplies the water's absorption coefficients (1/m)", ValueKind::Real, 0.0, 1000.0, false,
       [](RenderSettings& s, double v) { s.water.absorption_scale = float(v); }},
      {"roughness", "GGX alpha of the water surface (0 = smooth)", ValueKind::Real, 0.0, 1.0, false,
       [](RenderSettings& s, double v) { s.water.roughness = float(v); }},
      {"bubble_roughness", "GGX alpha of bubble walls (0 = smooth)", ValueKind::Real, 0.0, 1.0, false,
       [](RenderSettings& s, double v) { s.water.bubble_roughness = float(v); }},
      {"environment", "environment light", ValueKind::Environment, 0, 0,
       false, nullptr},
      {"env_intensity", "multiplies the environment's radiance", ValueKind::Real, 0.0, 1000.0, false,
       [](RenderSettings& s, double v) { s.environment.intensity = float(v); }},
      {"env_rotation", "rotation of the environment about +y (degrees)", ValueKind::Real, -360.0, 360.0, false,
       [](RenderSettings& s, double v) { s.environment.rotation_deg = float(v); }},
      {"exposure", "stops: PNG = tonemap(2^exposure * radiance)", ValueKind::Real, -20.0, 20.0, false,
       [](RenderSettings& s, double v) { s.exposure = float(v); }},
      {"bubble_radius_scale", "multiplies every bubble radius (bubbles rebuilt, not the scene)", ValueKind::Real, 0.0,
       10.0, true, [](RenderSettings& s, double v) { s.bubble_radius_scale = float(v); }},
      {"spp", "samples per pixel", ValueKind::Integer, 1, 65536, false,
       [](RenderSettings& s, double v) { s.spp = int(v); }},
      {"max_depth", "path vertices before termination", ValueKind::Integer, 1, 1024, false,
       [](RenderSettings& s, double v) { s.max_depth = int(v); }},
      {"seed", "seed of the per-pixel random streams", ValueKind::Integer, 0, 4294967295.0, false,
       [](RenderSettings& s, double v) { s.seed = uint64_t(v); }},
  };
  return specs;
}

std::vector<std::string> key_names() {
  std::vector<std::string> names;
  for (const KeySpec& k : key_specs()) names.emplace_back(k.name);
  return names;
}

std::string joined_key_names() {
  std::string out;
  for (const KeySpec& k : key_specs()) out += (out.empty() ? "" : ", ") + std::string(k.name);
  return out;
}

const KeySpec* find_key(const std::string& key) {
  for (const KeySpec& k : key_specs())
    if (key == k.name) return &k;
  return nullptr;
}

std::size_t key_index(const std::string& key) {
  const auto& specs = key_specs();
  for (std::size_t i = 0; i < specs.size(); ++i)
    if (key == specs[i].name) return i;
  return specs.size();
}

[[noreturn]] void unknown_key(const std::string& key) {
  const std::string near = closest_name(key, key_names());
  throw InputError("", 0, "--vary", "unknown key '" + key + "'" + (near.empty() ? "" : "; did you mean '" + near + "'?"),
                   joined_key_names());
}

// Shortest text that reads back as the same double ("1.5", "1000", "0.001").
std::string format_number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string range_text(const KeySpec& k) {
  if (k.kind == ValueKind::Environment) return "sky | uniform | PATH.hdr (an existing file)";
  const std::string lo = format_number(k.lo), hi = format_number(k.hi);
  if (k.kind == ValueKind::Integer) return "integer in [" + lo + ", " + hi + "]";
  return std::string(k.lo_open ? "(" : "[") + lo + ", " + hi + "]";
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

[[noreturn]] void bad_value(const KeySpec& k, const std::string& value, const std::string& why) {
  throw InputError("", 0, std::string("--vary ") + k.name, "value '" + value + "' " + why, range_text(k));
}

void apply_environment(RenderSettings& s, const KeySpec& k, const std::string& value) {
  if (value == "sky") {
    s.environment.kind = EnvironmentSettings::Kind::Sky;
    return;
  }
  if (value == "uniform") {
    s.environment.kind = EnvironmentSettings::Kind::Uniform;
    return;
  }
  const std::filesystem::path p(value);
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext != ".hdr") bad_value(k, value, "is neither sky, uniform nor a .hdr file");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(p, ec)) bad_value(k, value, "names a file that does not exist");
  s.environment.kind = EnvironmentSettings::Kind::Hdr;
  s.environment.hdr_path = value;
}

double parse_number(const KeySpec& k, const std::string& value) {
  const char* b = value.data();
  const char* e = b + value.size();
  if (k.kind == ValueKind::Integer) {
    long long v = 0;
    const auto [ptr, ec] = std::from_chars(b, e, v);
    if (ec != std::errc() || ptr != e) bad_value(k, value, "is not an integer");
    return double(v);
  }
  double v = 0;
  const auto [ptr, ec] = std::from_chars(b, e, v);
  if (ec != std::errc() || ptr != e || !std::isfinite(v)) bad_value(k, value, "is not a finite number");
  return v;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> lookdev_keys() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const KeySpec& k : key_specs()) out.emplace_back(k.name, std::string(k.help) + "; " + range_text(k));
  return out;
}

void apply_lookdev_value(RenderSettings& s, const std::string& key, const std::string& value) {
  const KeySpec* k = find_key(key);
  if (!k) unknown_key(key);
  if (k->kind == ValueKind::Environment) {
    apply_environment(s, *k, value);
    return;
  }
  const double v = parse_number(*k, value);
  const bool below = k->lo_open ? !(v > k->lo) : !(v >= k->lo);
  if (below || !(v <= k->hi)) bad_value(*k, value, "is out of range");
  k->set(s, v);
}

LookdevVary parse_vary(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos)
    throw InputError("", 0, "--vary", "'" + text + "' has no '='; expected KEY=V1,V2,...", joined_key_names());
  LookdevVary out;
  out.key = trim(text.substr(0, eq));
  if (out.key.empty()) throw InputError("", 0, "--vary", "'" + text + "' has no key before '='", joined_key_names());
  if (!find_key(out.key)) unknown_key(out.key);
  const std::string list = text.substr(eq + 1);
  if (trim(list).empty()) throw InputError("", 0, "--vary " + out.key, "'" + text + "' has no values after '='");
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = list.find(',', start);
    const std::string v = trim(list.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (v.empty())
      throw InputError("", 0, "--vary " + out.key, "'" + text + "' has an empty value (value " +
                                                       std::to_string(out.values.size() + 1) + ")");
    if (std::find(out.values.begin(), out.values.end(), v) != out.values.end())
      throw InputError("", 0, "--vary " + out.key, "'" + text + "' lists the value '" + v + "' twice");
    RenderSettings scratch;
    apply_lookdev_value(scratch, out.key, v);  // range check now, before any rendering
    out.values.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

void apply_lookdev_variant(RenderSettings& s, const LookdevVariant& variant) {
  std::vector<std::pair<std::string, std::string>> ordered = variant;
  std::stable_sort(ordered.begin(), ordered.end(),
                   [](const auto& a, const auto& b) { return key_index(a.first) < key_index(b.first); });
  for (const auto& [k, v] : ordered) apply_lookdev_value(s, k, v);
}

void check_vary_keys_unique(const std::vector<LookdevVary>& vary) {
  std::set<std::string> seen;
  for (const LookdevVary& v : vary)
    if (!seen.insert(v.key).second)
      throw InputError("", 0, "--vary " + v.key, "key '" + v.key + "' is varied by more than one --vary flag");
}

std::vector<LookdevVariant> lookdev_variants(const std::vector<LookdevVary>& vary) {
  std::size_t n = 1;
  for (const LookdevVary& v : vary) {
    if (v.values.empty()) throw InputError("", 0, "--vary " + v.key, "no values");
    n *= v.values.size();
    if (n > kMaxLookdevVariants)
      throw InputError("", 0, "--vary", "the flags make more than " + std::to_string(kMaxLookdevVariants) + " variants",
                       "at most " + std::to_string(kMaxLookdevVariants) + " combinations");
  }
  std::vector<LookdevVariant> out(n);
  // Mixed-radix counter, last flag fastest: variant i has digit (i / stride_f) % size_f.
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t stride = n;
    for (const LookdevVary& v : vary) {
      stride /= v.values.size();
      out[i].emplace_back(v.key, v.values[(i / stride) % v.values.size()]);
    }
  }
  return out;
}

std::string lookdev_label(const LookdevVariant& variant) {
  if (variant.empty()) return "base";
  std::string out;
  for (const auto& [k, v] : variant) out += (out.empty() ? "" : ", ") + k + "=" + v;
  return out;
}

std::string lookdev_image_name(std::size_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "lookdev_%03zu.png", index + 1);
  return buf;
}

}  // namespace bubbles::render
