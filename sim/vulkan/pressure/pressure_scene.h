#pragma once
/// Synthetic projection input shared by the pressure parity tests and the kernel bench:
/// a tank of unit height (dx = 1/res.y), water below a tilted surface at about half
/// height, a sloshing velocity, optional sphere obstacle and open top.
#include <cmath>

#include "sim/core/array3.h"
#include "sim/grid/mac_grid.h"
#include "sim/grid/tank_scene.h"

namespace bubbles::gpu {

/// The shared tank (sim/grid/tank_scene.h).
using SloshTank = Tank;

/// Water below y = 0.5 + 0.1 (x/X - 0.5) (m); velocity of the first sloshing mode,
/// u_x = 0.5 sin(pi x/X) cos(pi y), u_y = 0.4 cos(pi x/X) sin(pi y) plus a weak swirl in z
/// (not divergence-free: the projection removes the divergent part). Sphere obstacle of
/// radius 0.12 m at (X/2, 0.22, Z/2) when asked.
inline SloshTank make_slosh_tank(Vec3i res, bool obstacle, bool open_top) {
  const float width = float(res.x) / float(res.y);  // X (m): dx = 1 / res.y
  SloshTank t = make_tank(res, [&](float x, float) { return 0.5f + 0.1f * (x / width - 0.5f); }, obstacle, open_top);
  const Vec3f ext = t.g.extent();
  const float pi = 3.14159265f;
  for (int a = 0; a < 3; ++a) {
    const Vec3i fr = t.g.face_res(a);
    for (int k = 0; k < fr.z; ++k)
      for (int j = 0; j < fr.y; ++j)
        for (int i = 0; i < fr.x; ++i) {
          const Vec3f p = t.g.face_center(a, i, j, k);
          const float sx = p.x / ext.x, sz = p.z / ext.z;
          float v = 0.0f;
          if (a == 0) v = 0.5f * std::sin(pi * sx) * std::cos(pi * p.y);
          else if (a == 1) v = 0.4f * std::cos(pi * sx) * std::sin(pi * p.y) + 0.1f * std::sin(2.0f * pi * sz);
          else v = 0.2f * std::sin(2.0f * pi * sx) * std::cos(pi * sz);
          t.u[a](i, j, k) = v;
        }
  }
  return t;
}

}  // namespace bubbles::gpu
