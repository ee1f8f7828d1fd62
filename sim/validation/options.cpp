#include <cmath>
#include <sstream>

#include "sim/core/error.h"
#include "sim/validation/cases.h"
#include "sim/validation/validation.h"

namespace bubbles {
namespace {

std::string flag(const std::string& key) { return "--" + key; }

template <class T>
std::string range_text(T lo, T hi) {
  std::ostringstream s;
  s << "[" << lo << ", " << hi << "]";
  return s.str();
}

}  // namespace

int ValidateOptions::get_int(const std::string& key, int fallback, int lo, int hi) const {
  auto it = values.find(key);
  if (it == values.end()) return fallback;
  size_t used = 0;
  long v = 0;
  try {
    v = std::stol(it->second, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != it->second.size() || it->second.empty())
    throw InputError("", 0, flag(key), "expected an integer, got '" + it->second + "'", range_text(lo, hi));
  if (v < lo || v > hi)
    throw InputError("", 0, flag(key), "value " + it->second + " is out of range", range_text(lo, hi));
  return int(v);
}

double ValidateOptions::get_double(const std::string& key, double fallback, double lo, double hi) const {
  auto it = values.find(key);
  if (it == values.end()) return fallback;
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(it->second, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != it->second.size() || it->second.empty() || !std::isfinite(v))
    throw InputError("", 0, flag(key), "expected a finite number, got '" + it->second + "'", range_text(lo, hi));
  if (v < lo || v > hi)
    throw InputError("", 0, flag(key), "value " + it->second + " is out of range", range_text(lo, hi));
  return v;
}

std::string ValidateOptions::get_choice(const std::string& key, const std::string& fallback,
                                        const std::vector<std::string>& allowed) const {
  auto it = values.find(key);
  if (it == values.end()) return fallback;
  for (const std::string& a : allowed)
    if (a == it->second) return a;
  std::string list;
  for (const std::string& a : allowed) list += (list.empty() ? "" : "|") + a;
  throw InputError("", 0, flag(key), "unknown value '" + it->second + "'", list);
}

std::string ValidateOptions::get_string(const std::string& key, const std::string& fallback) const {
  auto it = values.find(key);
  return it == values.end() ? fallback : it->second;
}

AdvectionScheme scheme_option(const ValidateOptions& o) {
  return o.get_choice("scheme", "maccormack", {"sl", "maccormack"}) == "sl" ? AdvectionScheme::SemiLagrangian
                                                                              : AdvectionScheme::MacCormack;
}

const char* scheme_name(AdvectionScheme s) { return s == AdvectionScheme::SemiLagrangian ? "sl" : "maccormack"; }

}  // namespace bubbles

namespace bubbles {

Scene validation_slab_scene(float lx, float ly, int nx) {
  Scene s;
  s.name = "validation";
  s.source_file = "<validation>";
  s.domain.dx = lx / float(nx);
  s.domain.res = Vec3i(nx, int(std::lround(ly / s.domain.dx)), 1);
  s.domain.min = Vec3f(0.0f);
  s.domain.max = Vec3f(lx, float(s.domain.res.y) * s.domain.dx, s.domain.dx);
  s.domain.walls = {WallType::Closed, WallType::Closed, WallType::Closed,
                    WallType::Open,   WallType::Closed, WallType::Closed};
  s.gravity = Vec3f(0.0f, -9.81f, 0.0f);
  return s;
}

}  // namespace bubbles
