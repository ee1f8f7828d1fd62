#pragma once
/// Shared fixtures of the geometry tests: level sets sampled from analytic water, random
/// bubbles and rays, and the classification of oracle disagreements.
#include <cmath>
#include <vector>
#include "render/analytic/analytic_csg.h"
#include "render/scene/render_frame.h"
#include "sim/core/rng.h"

namespace bubbles::render::testing {

/// phi = water.sdf at the cell centres of a res^3 grid over [0, 1]^3 (dx = 1/res).
inline WaterLevelSet sample_water(const AnalyticWater& water, int res) {
  return sample_water_level_set(water, GridDesc{Vec3i(res, res, res), 1.0f / float(res), Vec3f(0.0f)});
}

/// Uniform unit direction.
inline Vec3f random_direction(Pcg32& rng) {
  for (;;) {
    const Vec3f v(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    const float l2 = dot(v, v);
    if (l2 > 1e-4f && l2 <= 1.0f) return v / std::sqrt(l2);
  }
}

/// Distance (m) from p to the nearest CSG surface other than `skip_bubble` (water
/// surface by its sdf, bubble spheres exactly), brute force.
inline double distance_to_other_surface(const AnalyticWater& water, const std::vector<float>& b, const Vec3f& p,
                                        int64_t skip_bubble, bool skip_water) {
  double best = skip_water ? 1e30 : std::fabs(water.sdf(p));
  for (std::size_t i = 0; i < b.size() / 4; ++i) {
    if (int64_t(i) == skip_bubble) continue;
    const double dx = double(p.x) - b[4 * i], dy = double(p.y) - b[4 * i + 1], dz = double(p.z) - b[4 * i + 2];
    best = std::min(best, std::fabs(std::sqrt(dx * dx + dy * dy + dz * dz) - double(b[4 * i + 3])));
  }
  return best;
}

}  // namespace bubbles::render::testing
