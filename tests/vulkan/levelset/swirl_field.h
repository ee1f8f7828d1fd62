#pragma once
// The face velocity the device level-set tests advect their particles with.
#include <cmath>

#include "sim/grid/mac_grid.h"

namespace bubbles::gpu::testing {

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
