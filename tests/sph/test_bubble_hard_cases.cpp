// Hard cases of the SPH bubble driver (issue 4): bubbles crammed into one grid cell.
// The policy under test (sph_forces.h SphForceParams::max_neighbors, bubble_settings.h
// BubbleSystemSettings::max_slip_speed): at most max_neighbors neighbours per bubble
// (bounded cost), and the slip speed |v - u| capped after each velocity update with the
// removed momentum handed to the water (bounded kinetic energy, exact exchange).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include "sim/core/rng.h"
#include "sim/sph/bubble_system.h"

namespace bubbles {
namespace {

// Kinetic energy sum 1/2 m_eff |v|^2 (J) and its bound for still water (u = 0):
// every |v| <= max_slip_speed after each substep (walls only remove components), so
// KE <= 1/2 max_slip^2 sum m_eff. Rounding: |v| is capped in float, 1e-5 relative slack.
struct Energy {
  double ke = 0.0, bound = 0.0;
  bool finite = true;
};
Energy energy(const BubbleSystem& b) {
  Energy e;
  const BubbleParticles& p = b.particles();
  const double vmax = double(b.settings().max_slip_speed);
  for (size_t n = 0; n < p.size(); ++n) {
    const double m = b.effective_mass_of(n);
    const Vec3f v = p.velocity(n), x = p.position(n);
    e.finite = e.finite && std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(x.x) &&
               std::isfinite(x.y) && std::isfinite(x.z) && std::isfinite(p.density[n]) && std::isfinite(p.fx[n]) &&
               std::isfinite(p.fy[n]) && std::isfinite(p.fz[n]);
    e.ke += 0.5 * m * (double(v.x) * v.x + double(v.y) * v.y + double(v.z) * v.z);
    e.bound += 0.5 * m * vmax * vmax;
  }
  e.bound *= 1.0 + 1e-5;
  return e;
}

// `count` bubbles (radii 0.3-0.8 dx, at rest) uniform in the grid cell (3, 1, 3) of an
// 8x8x8 tank of 1 cm cells in still water, every force on; `steps` grid steps of 10 ms.
// Asserts after every step: finite state, KE below the slip-cap bound, every bubble in
// the domain. Returns the system for further checks.
BubbleSystem crowd_in_one_cell(int count, int steps, BubbleSystemSettings s) {
  const float dx = 0.01f;
  const GridDesc g{{8, 8, 8}, dx, Vec3f{}};
  const SolidBoundary solid;
  const MacVelocity u(g);
  const Array3f phi;  // water everywhere: nothing pops, all bubbles stay
  s.max_bubbles = size_t(count);
  BubbleSystem b(s);
  Pcg32 rng(4242);
  const Vec3f lo{3 * dx, 1 * dx, 3 * dx};
  for (int n = 0; n < count; ++n)
    b.add_bubble(lo + Vec3f{rng.uniform(), rng.uniform(), rng.uniform()} * dx, Vec3f{}, rng.uniform(0.3f, 0.8f) * dx);
  for (int step = 0; step < steps; ++step) {
    MacVelocity a(g);
    const BubbleStepStats st = b.advance(g, solid, u, phi, 0.01f, a, 998.0f);
    const Energy e = energy(b);
    std::printf("step %d: %zu bubbles, %d substeps, neighbour-capped %zu, slip-capped %zu, KE %.3e J (bound %.3e)\n",
                step, st.bubbles, st.substeps, st.neighbor_capped, st.slip_capped, e.ke, e.bound);
    EXPECT_EQ(st.bubbles, size_t(count));
    EXPECT_TRUE(e.finite) << "step " << step;
    EXPECT_LE(e.ke, e.bound) << "step " << step;
    size_t outside = 0;
    for (size_t n = 0; n < b.particles().size(); ++n)
      for (int c = 0; c < 3; ++c) {
        const float x = b.particles().position(n)[c];
        outside += (x >= 0.0f && x <= 8 * dx) ? 0 : 1;
      }
    EXPECT_EQ(outside, 0u) << "step " << step;
  }
  return b;
}

BubbleSystemSettings all_terms_on() {
  BubbleSystemSettings s;
  s.sph.cohesion_on = true;
  s.sph.cohesion_k = 1e-9f;
  s.sph.vorticity_on = true;
  s.sph.vorticity_eps = 1e-5f;
  s.preset.disturbance_on = true;
  return s;
}

#ifndef BUBBLES_HARD_CASES_NO_FAST_TESTS
// 2000 bubbles in one cell (fast variant of the 100 000 case below): both caps trigger and
// are counted, the state stays finite and the energy bounded.
TEST(BubbleHardCases, CrowdInOneCellStaysFiniteWithBoundedEnergy) {
  const BubbleSystem b = crowd_in_one_cell(2000, 3, all_terms_on());
  EXPECT_GT(b.neighbor_capped_total(), 0u);
  EXPECT_GT(b.slip_capped_total(), 0u);
}

// The slip cap hands the removed momentum to the water: with buoyancy and gravity off, a
// lone bubble thrown at 50 m/s through still water ends at |v| <= max_slip_speed, and its
// momentum loss equals the impulse handed to the grid (to float rounding of the stored
// velocity, rel 1e-6).
TEST(BubbleHardCases, SlipCapKeepsTheMomentumExchangeExact) {
  const GridDesc g{{16, 16, 16}, 0.01f, Vec3f{}};
  const SolidBoundary solid;
  const MacVelocity u(g);
  const Array3f phi;
  BubbleSystemSettings s;
  s.preset.fluid.gravity = Vec3f{};
  s.preset.buoyancy_on = false;
  BubbleSystem b(s);
  b.add_bubble(Vec3f(0.08f), Vec3f{50.0f, 0.0f, 0.0f}, 3e-3f);
  const auto p0 = b.momentum();
  MacVelocity a(g);
  const BubbleStepStats st = b.advance(g, solid, u, phi, 1e-3f, a, 998.0f);
  const auto p1 = b.momentum();
  EXPECT_GT(st.slip_capped, 0u);
  EXPECT_LE(length(b.particles().velocity(0)), s.max_slip_speed * (1.0f + 1e-6f));
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(p0[size_t(c)] - p1[size_t(c)], st.impulse_to_grid[size_t(c)], 1e-6 * std::abs(p0[0]));
}

#endif  // BUBBLES_HARD_CASES_NO_FAST_TESTS

}  // namespace
}  // namespace bubbles
