#include "app/info_command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <nlohmann/json.hpp>
#include "app/run_summary.h"
#include "sim/io/vdb_cache.h"

namespace bubbles {

namespace {

// Radius range and top speed of the cached bubbles (zeros when there are none).
struct BubbleSummary {
  int64_t count = 0;
  double radius_min = 0, radius_mean = 0, radius_max = 0;  // m
  double max_speed = 0;                                    // m/s
};

BubbleSummary summarise(const std::vector<CachedBubble>& bubbles) {
  BubbleSummary s;
  s.count = int64_t(bubbles.size());
  if (bubbles.empty()) return s;
  s.radius_min = s.radius_max = bubbles.front().radius;
  double sum = 0;
  for (const CachedBubble& b : bubbles) {
    s.radius_min = std::min(s.radius_min, double(b.radius));
    s.radius_max = std::max(s.radius_max, double(b.radius));
    sum += b.radius;
    const double vx = b.velocity.x, vy = b.velocity.y, vz = b.velocity.z;
    s.max_speed = std::max(s.max_speed, std::sqrt(vx * vx + vy * vy + vz * vz));
  }
  s.radius_mean = sum / double(bubbles.size());
  return s;
}

// A float as the shortest decimal that reads back as the same float (0.01f -> 0.01, not
// 0.009999999776482582), so JSON shows what was stored without double noise.
double shortest(float v) {
  if (!std::isfinite(v)) return double(v);
  char buf[32];
  for (int digits = 6; digits < 9; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, double(v));
    if (std::strtof(buf, nullptr) == v) return std::strtod(buf, nullptr);
  }
  std::snprintf(buf, sizeof buf, "%.9g", double(v));
  return std::strtod(buf, nullptr);
}

nlohmann::json vec(const Vec3i& v) { return nlohmann::json::array({v.x, v.y, v.z}); }
nlohmann::json vec(const Vec3f& v) { return nlohmann::json::array({shortest(v.x), shortest(v.y), shortest(v.z)}); }

std::string text(const Vec3f& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%g, %g, %g)", double(v.x), double(v.y), double(v.z));
  return buf;
}
std::string text(const Vec3i& v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "[%d, %d, %d]", v.x, v.y, v.z);
  return buf;
}

// The domain's far corner (m).
Vec3f domain_max(const GridDesc& g) {
  return g.origin + Vec3f(float(g.res.x), float(g.res.y), float(g.res.z)) * g.dx;
}

nlohmann::json to_json(const std::string& path, const CacheFileInfo& info) {
  const SurfaceFrame& f = info.frame;
  nlohmann::json j;
  j["file"] = path;
  j["frame"] = f.meta.frame;
  j["time"] = f.meta.time;
  j["scene_hash"] = f.meta.scene_hash;
  j["version"] = f.meta.version;
  j["domain"] = {{"res", vec(f.grid.res)},
                 {"dx", shortest(f.grid.dx)},
                 {"min", vec(f.grid.origin)},
                 {"max", vec(domain_max(f.grid))}};
  nlohmann::json grids = nlohmann::json::array();
  for (const CacheGridInfo& g : info.grids) {
    nlohmann::json o = {{"name", g.name},
                        {"type", g.value_type},
                        {"class", g.grid_class},
                        {"voxel_size", g.voxel_size},
                        {"active_voxels", g.active_voxels}};
    if (g.empty) o["bbox"] = nullptr;
    else
      o["bbox"] = {{"index_min", vec(g.index_min)}, {"index_max", vec(g.index_max)},
                   {"world_min", vec(g.world_min)}, {"world_max", vec(g.world_max)}};
    if (g.point_grid) {
      o["points"] = g.points;
      o["attributes"] = g.attributes;
    }
    grids.push_back(std::move(o));
  }
  j["grids"] = std::move(grids);
  j["surface"] = {{"active_voxels", f.active_voxels}, {"voxel_size", shortest(f.grid.dx)}};
  const BubbleSummary s = summarise(f.bubbles);
  nlohmann::json b = {{"count", s.count}};
  if (s.count > 0) {
    b["radius"] = {
        {"min", shortest(float(s.radius_min))}, {"mean", s.radius_mean}, {"max", shortest(float(s.radius_max))}};
    b["max_speed"] = s.max_speed;
  } else {
    b["radius"] = nullptr;
    b["max_speed"] = nullptr;
  }
  j["bubbles"] = std::move(b);
  return j;
}

void print_text(const std::string& path, const CacheFileInfo& info) {
  const SurfaceFrame& f = info.frame;
  std::printf("file: %s\n", path.c_str());
  std::printf("frame: %d\ntime: %.9g s\nscene_hash: %s\nversion: %s\n", f.meta.frame, f.meta.time,
              f.meta.scene_hash.c_str(), f.meta.version.c_str());
  std::printf("domain: %d x %d x %d cells of %g m, %s to %s m\n", f.grid.res.x, f.grid.res.y, f.grid.res.z,
              double(f.grid.dx), text(f.grid.origin).c_str(), text(domain_max(f.grid)).c_str());
  std::printf("grids: %zu\n", info.grids.size());
  for (const CacheGridInfo& g : info.grids) {
    std::printf("  %s: %s, class %s, voxel size %g m, %lld active voxels", g.name.c_str(), g.value_type.c_str(),
                g.grid_class.c_str(), g.voxel_size, static_cast<long long>(g.active_voxels));
    if (g.point_grid) {
      std::printf(", %lld points, attributes", static_cast<long long>(g.points));
      if (g.attributes.empty()) std::printf(" none");
      for (size_t n = 0; n < g.attributes.size(); ++n) std::printf("%s %s", n ? "," : "", g.attributes[n].c_str());
    }
    std::printf("\n");
    if (g.empty) std::printf("    bbox: empty\n");
    else
      std::printf("    bbox: index %s to %s, world %s to %s m\n", text(g.index_min).c_str(), text(g.index_max).c_str(),
                  text(g.world_min).c_str(), text(g.world_max).c_str());
  }
  std::printf("surface: %lld active voxels\n", static_cast<long long>(f.active_voxels));
  const BubbleSummary s = summarise(f.bubbles);
  std::printf("bubbles: %lld\n", static_cast<long long>(s.count));
  if (s.count > 0)
    std::printf("  radius: min %g, mean %g, max %g m\n  max |v|: %g m/s\n", s.radius_min, s.radius_mean, s.radius_max,
                s.max_speed);
}

}  // namespace

void run_info(const InfoCommandOptions& o) {
  std::error_code ec;
  if (std::filesystem::is_directory(o.path, ec)) {
    const RunSummary s = summarise_run(o.path);
    if (o.json) std::cout << run_summary_json(s, o.per_frame).dump(2) << "\n";
    else std::cout << run_summary_text(s, o.per_frame);
    return;
  }
  const CacheFileInfo info = read_cache_file_info(o.path);
  if (o.json) std::cout << to_json(o.path, info).dump(2) << "\n";
  else print_text(o.path, info);
}

}  // namespace bubbles
