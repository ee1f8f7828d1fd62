#pragma once
// What the device level-set tests share: their grid, the velocity they advect particles
// with, a float ulp distance and the bitwise comparison of two particle sets.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include <gtest/gtest.h>

#include "sim/grid/mac_grid.h"
#include "sim/levelset/particle_level_set.h"

namespace bubbles::gpu::testing {

/// A grid of res cells of edge dx (m), its origin off zero on every axis (so no test
/// passes by an origin-at-0 accident).
inline GridDesc grid_of(Vec3i res, float dx) {
  GridDesc g;
  g.res = res;
  g.dx = dx;
  g.origin = Vec3f(-0.1f, 0.05f, -0.2f);
  return g;
}

/// Distance in units in the last place between two floats of the same sign (large when
/// the signs differ), for reporting.
inline int64_t ulps(float a, float b) {
  int32_t ia, ib;
  std::memcpy(&ia, &a, 4);
  std::memcpy(&ib, &b, 4);
  if ((ia < 0) != (ib < 0)) return a == b ? 0 : INT64_MAX;
  return std::llabs(int64_t(ia) - int64_t(ib));
}

/// The two particle sets are bitwise equal (positions, radii, signs, in order).
inline void expect_same_particles(const ParticleLevelSet& a, const ParticleLevelSet& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.x(), b.x());
  EXPECT_EQ(a.y(), b.y());
  EXPECT_EQ(a.z(), b.z());
  EXPECT_EQ(a.radius(), b.radius());
  EXPECT_EQ(a.sign(), b.sign());
}

/// A swirl around the y axis through the domain centre plus a vertical shear (m/s), on
/// the MAC faces of g: u = -2 z' + 0.3 sin(9 y'), v = 0.8 cos(6 x' + 3 z'), w = 2 x'
/// (primes: offsets from the centre, m). Divergence-free in the continuum.
inline MacVelocity swirl(const GridDesc& g) {
  MacVelocity v(g);
  const Vec3f c = g.origin + g.extent() * 0.5f;
  for (int a = 0; a < 3; ++a) {
    const Vec3i r = g.face_res(a);
    for (int k = 0; k < r.z; ++k)
      for (int j = 0; j < r.y; ++j)
        for (int i = 0; i < r.x; ++i) {
          const Vec3f p = g.face_center(a, i, j, k) - c;
          const float u[3] = {-2.0f * p.z + 0.3f * std::sin(9.0f * p.y), 0.8f * std::cos(6.0f * p.x + 3.0f * p.z),
                              2.0f * p.x};
          v[a](i, j, k) = u[a];
        }
  }
  return v;
}

}  // namespace bubbles::gpu::testing
