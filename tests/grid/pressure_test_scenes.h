#pragma once
// Scenes shared by the pressure tests: tanks with a free surface, obstacles, random
// velocities, and the oracles (discrete divergence) the tests compare against.
#include <algorithm>
#include <cmath>
#include <functional>
#include "sim/core/rng.h"
#include "sim/grid/mac_grid.h"
#include "sim/grid/pressure_projection.h"
#include "sim/grid/tank_scene.h"

namespace bubbles::test {

/// The shared tank (sim/grid/tank_scene.h).
using bubbles::make_tank;
using bubbles::Tank;

/// Fills every face with uniform random velocity in [-amp, amp] (m/s), fixed seed.
inline void randomize(MacVelocity& u, uint64_t seed, float amp) {
  Pcg32 rng(seed);
  for (int a = 0; a < 3; ++a)
    for (size_t n = 0; n < u[a].count(); ++n) u[a][n] = rng.uniform(-amp, amp);
}

/// True when cell (i,j,k) is water for the projection (phi < 0, not solid).
inline bool is_water(const Tank& t, int i, int j, int k) {
  return t.phi(i, j, k) < 0.0f && !t.solids.cell_solid(i, j, k);
}

/// Net outflow (m/s, = dx * div u) of cell (i,j,k), summed in double.
inline double net_outflow(const MacVelocity& u, int i, int j, int k) {
  return double(u[0](i + 1, j, k)) - u[0](i, j, k) + double(u[1](i, j + 1, k)) - u[1](i, j, k) +
         double(u[2](i, j, k + 1)) - u[2](i, j, k);
}

/// Sets blocked faces (solids.face_blocked) to 0, as the projection does, so a test can
/// compute the right-hand side the projection sees.
inline void zero_blocked(const Tank& t, MacVelocity& u) {
  for (int a = 0; a < 3; ++a) {
    const Vec3i fr = t.g.face_res(a);
    for (int k = 0; k < fr.z; ++k)
      for (int j = 0; j < fr.y; ++j)
        for (int i = 0; i < fr.x; ++i)
          if (t.solids.face_blocked(t.g, a, i, j, k)) u[a](i, j, k) = 0.0f;
  }
}

/// max over water cells of |net outflow|.
inline double max_water_outflow(const Tank& t, const MacVelocity& u) {
  double m = 0;
  for (int k = 0; k < t.g.res.z; ++k)
    for (int j = 0; j < t.g.res.y; ++j)
      for (int i = 0; i < t.g.res.x; ++i)
        if (is_water(t, i, j, k)) m = std::max(m, std::abs(net_outflow(u, i, j, k)));
  return m;
}

}  // namespace bubbles::test
