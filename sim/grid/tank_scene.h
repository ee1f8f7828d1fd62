#pragma once
/// The tank used by the projection's tests and benchmarks (CPU and Vulkan): unit height
/// (dx = 1/res.y), water below a given surface, an optional sphere obstacle in the water,
/// closed walls and an optionally open top. Header-only, so benches and tests of any
/// family can share it without a link dependency.
#include <functional>

#include "sim/core/array3.h"
#include "sim/grid/mac_grid.h"

namespace bubbles {

/// Everything one projection needs.
struct Tank {
  GridDesc g;
  SolidBoundary solids;
  Array3f phi;   ///< m, negative in water
  MacVelocity u; ///< m/s (zero; callers fill it)
};

/// A tank of res cells with water below y = surface(x, z) (m, world), a sphere obstacle of
/// radius 0.12 m at (X/2, 0.22, Z/2) when asked (a disk in a one-cell slab), all walls
/// closed except the top when open_top.
inline Tank make_tank(Vec3i res, const std::function<float(float, float)>& surface, bool obstacle, bool open_top) {
  Tank t;
  t.g.res = res;
  t.g.dx = 1.0f / float(res.y);
  t.g.origin = Vec3f(0.0f);
  if (open_top) t.solids.walls[size_t(wall_index(1, 1))] = WallType::Open;
  t.phi.resize(res);
  t.solids.solid.resize(res, 0);
  const Vec3f ext = t.g.extent();
  const Vec3f centre(0.5f * ext.x, 0.22f, 0.5f * ext.z);
  for (int k = 0; k < res.z; ++k)
    for (int j = 0; j < res.y; ++j)
      for (int i = 0; i < res.x; ++i) {
        const Vec3f p = t.g.cell_center(i, j, k);
        t.phi(i, j, k) = p.y - surface(p.x, p.z);
        Vec3f d = p - centre;
        if (res.z == 1) d.z = 0.0f;
        if (obstacle && length(d) < 0.12f) t.solids.solid(i, j, k) = 1;
      }
  t.u.resize(t.g);
  return t;
}

}  // namespace bubbles
