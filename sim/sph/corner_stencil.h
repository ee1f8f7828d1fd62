#pragma once
/// The 8-corner trilinear stencil of a point in an array's index space, with the clamps
/// of TrilinearStencil (sim/grid/mac_grid.h: fmin(fmax(c, 0), n - 1), NaN -> 0) but no
/// libm calls; shared by the bubbles' vorticity and velocity(+feedback) samples so they
/// stay bitwise equal to the reference samplers.
#include <algorithm>
#include <cstddef>
#include "sim/core/vec.h"

namespace bubbles {

struct CornerStencil {
  float f[3];       ///< fractional position in the cell along x, y, z, in [0, 1]
  size_t idx[8];    ///< flat indices of the corners, x fastest: (x0y0z0, x1y0z0, x0y1z0, ...)

  /// Trilinear value of the array `v` (same layout) in TrilinearStencil's lerp order.
  float value(const float* v) const {
    auto lerp = [](float p, float q, float t) { return p + (q - p) * t; };
    return lerp(lerp(lerp(v[idx[0]], v[idx[1]], f[0]), lerp(v[idx[2]], v[idx[3]], f[0]), f[1]),
                lerp(lerp(v[idx[4]], v[idx[5]], f[0]), lerp(v[idx[6]], v[idx[7]], f[0]), f[1]), f[2]);
  }
};

/// Stencil of index-space point c in an array of n cells (x fastest).
inline CornerStencil corner_stencil(const Vec3i& n, const Vec3f& c) {
  CornerStencil s;
  int lo[3], hi[3];
  for (int d = 0; d < 3; ++d) {
    const float top = float(n[d] - 1);
    float f = c[d] > 0.0f ? c[d] : 0.0f;
    f = f < top ? f : top;
    lo[d] = std::min(int(f), std::max(n[d] - 2, 0));
    hi[d] = std::min(lo[d] + 1, n[d] - 1);
    s.f[d] = f - float(lo[d]);
  }
  const size_t sy = size_t(n.x), sz = size_t(n.x) * size_t(n.y);
  const size_t i0 = size_t(lo[0]), i1 = size_t(hi[0]), j0 = size_t(lo[1]) * sy, j1 = size_t(hi[1]) * sy,
               k0 = size_t(lo[2]) * sz, k1 = size_t(hi[2]) * sz;
  const size_t idx[8] = {k0 + j0 + i0, k0 + j0 + i1, k0 + j1 + i0, k0 + j1 + i1,
                         k1 + j0 + i0, k1 + j0 + i1, k1 + j1 + i0, k1 + j1 + i1};
  std::copy(idx, idx + 8, s.idx);
  return s;
}

}  // namespace bubbles
