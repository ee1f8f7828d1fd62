// SPH bubbles inside the full simulation (Hong et al. 2008 §3-§4): they rise through
// still water and pop at its surface, escaped air becomes bubbles with its volume, runs
// reproduce from the seed, and the hard cases of issue 4 stay finite with bounded energy.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim/solver/simulation.h"
#include "sim/sph/bubble_system.h"

namespace bubbles {
namespace {

/// A closed 3D tank of nx x ny x nz cells of dx (m), open at the top, with still water up
/// to `depth` (m) and bubbles on (the physical preset, no emitters).
Scene bubble_tank(int nx, int ny, int nz, float dx, float depth) {
  Scene s;
  s.name = "bubble-tank";
  s.seed = 5;
  s.domain.dx = dx;
  s.domain.res = Vec3i(nx, ny, nz);
  s.domain.min = Vec3f(0.0f);
  s.domain.max = Vec3f(float(nx) * dx, float(ny) * dx, float(nz) * dx);
  s.domain.walls = {WallType::Closed, WallType::Closed, WallType::Closed,
                    WallType::Open,   WallType::Closed, WallType::Closed};
  s.water = {Shape::box(Vec3f(0.0f), Vec3f(float(nx) * dx, depth, float(nz) * dx))};
  s.solver.max_dt = 0.01f;
  s.output.fps = 24.0f;
  s.bubbles.enabled = true;
  s.bubbles.radius_min = 0.3f * dx;
  s.bubbles.radius_max = 0.8f * dx;
  s.bubbles.system.seed = s.seed;
  s.bubbles.system.preset.fluid.rho_w = s.solver.density;
  return s;
}

/// Upper bound (J) on the energy buoyancy can put into the system: every bubble rising
/// the whole domain height H against nothing, sum of (rho_w - rho_a) |g| V H.
double buoyancy_work_bound(const Simulation& sim) {
  const BubbleSystem& b = *sim.bubbles();
  const FluidProps& f = b.settings().preset.fluid;
  const double H = double(sim.grid().extent().y);
  double w = 0;
  for (size_t n = 0; n < b.particles().size(); ++n)
    w += (f.rho_w - f.rho_a) * double(length(f.gravity)) * double(bubble_volume(b.particles().radius[n])) * H;
  return w;
}

/// Adds n bubbles at uniform random positions in [lo, hi) with radii uniform in [r0, r1).
void add_random_bubbles(Simulation& sim, uint64_t seed, int n, Vec3f lo, Vec3f hi, float r0, float r1) {
  Pcg32 rng(seed, 2);
  for (int k = 0; k < n; ++k)
    sim.bubbles()->add_bubble(Vec3f(rng.uniform(lo.x, hi.x), rng.uniform(lo.y, hi.y), rng.uniform(lo.z, hi.z)),
                              Vec3f{}, rng.uniform(r0, r1));
}

bool all_finite(const BubbleParticles& p) {
  for (size_t n = 0; n < p.size(); ++n) {
    const Vec3f x = p.position(n), v = p.velocity(n);
    for (int a = 0; a < 3; ++a)
      if (!std::isfinite(x[a]) || !std::isfinite(v[a])) return false;
  }
  return true;
}

TEST(SimulationBubbles, RiseThroughStillWaterAndPopAtTheSurface) {
  // 16 bubbles of 3-8 mm radius (0.3-0.8 dx) near the floor of 0.20 m of water. They
  // rise at about 0.25 m/s (docs/bubbles.md), so all have reached the surface and popped
  // well within 2 s; none may be lost anywhere else.
  Scene s = bubble_tank(12, 24, 12, 0.01f, 0.20f);
  Simulation sim(s);
  Pcg32 rng(3, 1);
  for (int n = 0; n < 16; ++n)
    sim.bubbles()->add_bubble(Vec3f(rng.uniform(0.03f, 0.09f), rng.uniform(0.01f, 0.03f), rng.uniform(0.03f, 0.09f)),
                              Vec3f{}, rng.uniform(0.003f, 0.008f));
  int popped = 0;
  double highest_mean = 0;
  for (int f = 0; f < 48 && sim.bubbles()->particles().size() > 0; ++f) {
    const FrameStats fs = sim.advance_frame();
    popped += fs.bubbles_popped;
    const BubbleParticles& p = sim.bubbles()->particles();
    double mean_y = 0;
    for (size_t n = 0; n < p.size(); ++n) mean_y += p.y[n] / double(p.size());
    if (p.size() == 16) {
      EXPECT_GE(mean_y, highest_mean - 1e-3) << "frame " << f + 1 << ": the bubbles sank";
      highest_mean = mean_y;
    }
  }
  EXPECT_EQ(sim.bubbles()->particles().size(), 0u);
  EXPECT_EQ(popped, 16);
  EXPECT_LE(sim.time(), 1.5) << "bubbles took longer than 1.5 s to rise 0.2 m";
}

TEST(SimulationBubbles, SameSeedSameBubbles) {
  Scene s = bubble_tank(10, 20, 10, 0.01f, 0.16f);
  s.bubbles.system.preset.disturbance_on = true;
  s.bubbles.system.sph.vorticity_on = true;
  s.bubbles.system.sph.vorticity_eps = 1e-5f;
  s.bubbles.system.emitters.push_back(BubbleEmitter{Vec3f(0.02f, 0.005f, 0.02f), Vec3f(0.08f, 0.02f, 0.08f), 200.0f,
                                                    0.003f, 0.008f, Vec3f{}, 0.0f, 1e9f});
  auto run = [&] {
    Simulation sim(s);
    for (int f = 0; f < 6; ++f) sim.advance_frame();
    return sim.bubbles()->particles();
  };
  const BubbleParticles a = run(), b = run();
  ASSERT_GT(a.size(), 10u);
  ASSERT_EQ(a.size(), b.size());
  for (size_t n = 0; n < a.size(); ++n) {
    EXPECT_EQ(a.x[n], b.x[n]);
    EXPECT_EQ(a.y[n], b.y[n]);
    EXPECT_EQ(a.vz[n], b.vz[n]);
  }
}

TEST(SimulationBubbles, SubGridAirPocketBecomesBubblesWithItsVolume) {
  // Free surface: an air sphere of radius 1.5 dx under water is a void at pressure 0; the
  // water closes it within a step and its air particles, left a cell or more inside the
  // water, escape. They must come back as bubbles holding the air volume they carried
  // (merged per cell), not as a flood of particle-sized bubbles (PLS seeds 16 per cell).
  Scene s = bubble_tank(12, 20, 12, 0.01f, 0.18f);
  s.air = {Shape::sphere(Vec3f(0.06f, 0.06f, 0.06f), 0.015f)};
  Simulation sim(s);
  int from_air = 0;
  for (int f = 0; f < 6; ++f) from_air += sim.advance_frame().bubbles_from_air;
  EXPECT_GT(from_air, 0) << "no escaped air became a bubble";
  EXPECT_LE(from_air, 40) << "escaped air was not merged per cell";
  double v = 0;
  const BubbleParticles& p = sim.bubbles()->particles();
  for (size_t n = 0; n < p.size(); ++n) v += bubble_volume(p.radius[n]);
  // The pocket holds 4/3 pi (15 mm)^3 = 1.4e-5 m^3; the particles sample only its band, so
  // the bubbles carry a fraction of it, but never more than the pocket.
  EXPECT_GT(v, 0.0);
  EXPECT_LE(v, 4.0 / 3.0 * M_PI * 0.015 * 0.015 * 0.015);
}

// ---- hard cases (issue 4): finite, bounded energy ------------------------------------

/// Runs `frames` frames and checks finiteness, containment and the energy bound
/// E_kin(t) <= E_kin(0) + E_extra + buoyancy work bound (every bubble rising the full
/// height), E_extra covering stored SPH potential energy the case puts in.
void expect_stable(Simulation& sim, int frames, double e_extra = 0.0) {
  const double e0 = sim.kinetic_energy() + e_extra + buoyancy_work_bound(sim);
  const GridDesc& g = sim.grid();
  for (int f = 0; f < frames; ++f) {
    sim.advance_frame();
    const BubbleParticles& p = sim.bubbles()->particles();
    ASSERT_TRUE(all_finite(p)) << "frame " << f + 1;
    for (size_t n = 0; n < p.size(); ++n) {
      const Vec3f x = p.position(n);
      for (int a = 0; a < 3; ++a) {
        ASSERT_GT(x[a], g.origin[a]);
        ASSERT_LT(x[a], g.origin[a] + g.extent()[a]);
      }
      const Vec3f c = (x - g.origin) / g.dx;
      ASSERT_FALSE(sim.solids().cell_solid(int(c.x), int(c.y), int(c.z))) << "bubble " << n << " in an obstacle";
    }
    EXPECT_LE(sim.kinetic_energy(), e0) << "frame " << f + 1;
  }
}

TEST(SimulationBubblesHard, BubblesInEveryCornerAndAgainstAnObstacle) {
  Scene s = bubble_tank(12, 16, 12, 0.01f, 0.16f);
  s.domain.walls[3] = WallType::Closed;  // a closed box full of water: bubbles pile up under the lid
  s.obstacles = {Shape::sphere(Vec3f(0.06f, 0.08f, 0.06f), 0.025f)};
  Simulation sim(s);
  const float lo = 0.0005f, hi = 0.1195f, top = 0.1595f;
  for (float x : {lo, hi})
    for (float y : {lo, top})
      for (float z : {lo, hi}) sim.bubbles()->add_bubble(Vec3f(x, y, z), Vec3f(0.3f, -0.3f, 0.3f), 0.006f);
  // Under the obstacle's bottom and against its sides.
  for (int k = 0; k < 8; ++k) {
    const float a = float(k) * 0.785f;
    sim.bubbles()->add_bubble(Vec3f(0.06f + 0.027f * std::cos(a), 0.05f, 0.06f + 0.027f * std::sin(a)), Vec3f{},
                              0.004f);
  }
  expect_stable(sim, 12);
  EXPECT_EQ(sim.bubbles()->particles().size(), 16u) << "bubbles lost without reaching a free surface";
}

TEST(SimulationBubblesHard, RadiiAtBothEndsOfTheAllowedRange) {
  Scene s = bubble_tank(12, 20, 12, 0.01f, 0.18f);
  Simulation sim(s);
  Pcg32 rng(9, 2);
  for (int n = 0; n < 40; ++n) {
    const float r = n % 2 ? 0.01f * 0.01f : 2.0f * 0.01f;  // 0.01 dx and 2 dx
    sim.bubbles()->add_bubble(Vec3f(rng.uniform(0.02f, 0.1f), rng.uniform(0.02f, 0.08f), rng.uniform(0.02f, 0.1f)),
                              Vec3f{}, r);
  }
  expect_stable(sim, 12);
}

TEST(SimulationBubblesHard, LargestAllowedTimeStep) {
  // [solver] cfl and max_dt at the top of their ranges (10 cells per step, 1 s).
  Scene s = bubble_tank(12, 20, 12, 0.01f, 0.18f);
  s.solver.cfl = 10.0f;
  s.solver.max_dt = 1.0f;
  s.output.fps = 4.0f;
  Simulation sim(s);
  add_random_bubbles(sim, 4, 30, Vec3f(0.02f, 0.01f, 0.02f), Vec3f(0.1f, 0.05f, 0.1f), 0.003f, 0.008f);
  expect_stable(sim, 6);
}

TEST(SimulationBubblesHard, CohesionTenTimesTooStrong) {
  // Ten times the cohesion that balances the SPH pressure of a pair at 1.5 r.
  Scene s = bubble_tank(12, 20, 12, 0.01f, 0.18f);
  SphForceParams& sp = s.bubbles.system.sph;
  const float r = 0.005f;
  sp.cohesion_on = true;
  sp.cohesion_k = float(10.0 * cohesion_k_for_balance(r, mass_for_radius(r, 1.2f), 1.5 * r, sp));
  Simulation sim(s);
  add_random_bubbles(sim, 6, 60, Vec3f(0.03f, 0.02f, 0.03f), Vec3f(0.09f, 0.06f, 0.09f), r, r);
  // Cohesion's potential energy: at most k W_const rho (2r) per pair within 2r.
  expect_stable(sim, 12, 60.0 * 60.0 * double(sp.cohesion_k) * 3.0 / (4.0 * M_PI * 8.0 * r * r * r) * 10.0 * 2.0 * r);
}

TEST(SimulationBubblesHard, DensityRatioThousandTwoPhase) {
  Scene s = bubble_tank(12, 20, 12, 0.01f, 0.16f);
  s.solver.model = FluidModel::TwoPhase;
  s.solver.air_density = 1.0f;  // ratio 1000
  Simulation sim(s);
  add_random_bubbles(sim, 8, 30, Vec3f(0.02f, 0.01f, 0.02f), Vec3f(0.1f, 0.05f, 0.1f), 0.003f, 0.008f);
  expect_stable(sim, 12);
}

}  // namespace
}  // namespace bubbles
