#pragma once
// Shared set-up of the SPH-BUBBLE parity tests: a 24x48x24 water box (dx = 5 mm) with a
// swirling velocity, ~2000 random bubbles (r in [0.5, 2] mm) inside it, an obstacle block,
// a free surface (phi > 0 above y = 0.19 m) and comparison helpers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/core/rng.h"
#include "sim/grid/mac_grid.h"
#include "sim/sph/bubble_particles.h"

namespace bubbles::gpu::testing {

inline GridDesc bubble_test_grid() {
  GridDesc g;
  g.res = {24, 48, 24};
  g.dx = 0.005f;
  g.origin = {-0.06f, 0.0f, -0.06f};
  return g;
}

/// Swirl about the vertical axis plus shear and a vertical wave: non-zero curl everywhere.
inline MacVelocity swirling_velocity(const GridDesc& g) {
  MacVelocity u(g);
  const float two_pi = 6.2831853f;
  for (int a = 0; a < 3; ++a) {
    const Vec3i n = g.face_res(a);
    for (int k = 0; k < n.z; ++k)
      for (int j = 0; j < n.y; ++j)
        for (int i = 0; i < n.x; ++i) {
          const Vec3f p = g.face_center(a, i, j, k);
          float v = 0;
          if (a == 0) v = -2.0f * p.z + 0.05f * std::sin(two_pi * p.y / 0.24f);
          if (a == 1) v = 0.08f * std::cos(two_pi * p.x / 0.12f) * std::sin(two_pi * p.z / 0.12f) + 0.02f;
          if (a == 2) v = 2.0f * p.x + 0.04f * std::cos(two_pi * p.y / 0.24f);
          u[a](i, j, k) = v;
        }
  }
  return u;
}

/// Obstacle block of cells [4,8) x [6,12) x [4,8).
inline SolidBoundary bubble_test_solid(const GridDesc& g) {
  SolidBoundary s;
  s.solid.resize(g.res, 0);
  for (int k = 4; k < 8; ++k)
    for (int j = 6; j < 12; ++j)
      for (int i = 4; i < 8; ++i) s.solid(i, j, k) = 1;
  return s;
}

/// Level set: water below y = 0.19 m (phi < 0), slightly wavy.
inline Array3f bubble_test_phi(const GridDesc& g) {
  Array3f phi(g.res, 0.0f);
  for (int k = 0; k < g.res.z; ++k)
    for (int j = 0; j < g.res.y; ++j)
      for (int i = 0; i < g.res.x; ++i) {
        const Vec3f c = g.cell_center(i, j, k);
        phi(i, j, k) = c.y - (0.19f + 0.01f * std::sin(40.0f * c.x));
      }
  return phi;
}

/// n random bubbles in free cells, away from the walls, with random velocities.
inline BubbleParticles random_bubbles(const GridDesc& g, const SolidBoundary* solid, size_t n, uint64_t seed) {
  BubbleParticles p;
  Pcg32 rng(seed, 7);
  const Vec3f ext = g.extent();
  while (p.size() < n) {
    const Vec3f x{g.origin.x + rng.uniform(0.01f, ext.x - 0.01f), g.origin.y + rng.uniform(0.01f, ext.y - 0.005f),
                  g.origin.z + rng.uniform(0.01f, ext.z - 0.01f)};
    const Vec3f c = g.to_cell_space(x);
    const int ci = int(std::floor(c.x + 0.5f)), cj = int(std::floor(c.y + 0.5f)), ck = int(std::floor(c.z + 0.5f));
    if (solid && solid->cell_solid(ci, cj, ck)) continue;
    const float r = rng.uniform(0.0005f, 0.002f);
    const Vec3f v{rng.uniform(-0.2f, 0.2f), rng.uniform(-0.1f, 0.4f), rng.uniform(-0.2f, 0.2f)};
    p.add(x, v, r, mass_for_radius(r, 1.2f));
  }
  return p;
}

/// Largest |a - b| over the elements divided by the largest |b| (0 when b is all 0).
inline double rel_max_diff(const std::vector<double>& a, const std::vector<double>& b) {
  EXPECT_EQ(a.size(), b.size());
  double d = 0, m = 0;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    d = std::max(d, std::fabs(a[i] - b[i]));
    m = std::max(m, std::fabs(b[i]));
  }
  return m > 0 ? d / m : d;
}

}  // namespace bubbles::gpu::testing
