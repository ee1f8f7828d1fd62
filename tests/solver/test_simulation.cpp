#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sim/core/error.h"
#include "sim/solver/simulation.h"
#include "sim/validation/cases.h"

namespace bubbles {
namespace {

/// A closed slab tank [0,1]x[0,ly] with `n` cells along x and an open top.
Scene tank(int n, float ly = 0.5f) {
  Scene s;
  s.name = "test";
  s.domain.dx = 1.0f / float(n);
  s.domain.res = Vec3i(n, int(std::lround(ly / s.domain.dx)), 1);
  s.domain.min = Vec3f(0.0f);
  s.domain.max = Vec3f(1.0f, ly, s.domain.dx);
  s.domain.walls = {WallType::Closed, WallType::Closed, WallType::Closed,
                    WallType::Open,   WallType::Closed, WallType::Closed};
  s.output.fps = 10.0f;
  return s;
}

TEST(Simulation, HydrostaticTankStaysAtRest) {
  // Issue target: max |u| <= 1e-4 m/s after 1 s; the ghost-fluid surface makes the
  // discrete hydrostatic pressure exact for a flat surface, so p matches rho g depth to
  // the solver tolerance plus O(dx^2) from where phi = 0 is interpolated (<1 %).
  ValidateOptions o;
  o.values["res"] = "16";
  const nlohmann::json r = run_hydrostatic(o);
  EXPECT_LE(r["max_velocity"].get<double>(), 1e-4);
  EXPECT_LE(r["pressure_rel_error"].get<double>(), 1e-2);
  EXPECT_LE(std::fabs(r["volume_drift_percent"].get<double>()), 0.1);
}

TEST(Simulation, SloshingTankConservesVolumeOverFiveSeconds) {
  // A tilted surface (slope 0.15, depth 0.3 m; the tilt is the top of a sphere of 100 m
  // radius) sloshes for 5 s, about four periods of the first mode. Issue 2 unit test; the
  // particle level set should keep the volume within 1 %.
  Scene s = tank(32, 0.75f);
  constexpr float kTilt = 0.15f, kR = 100.0f;
  s.water = {Shape::sphere(Vec3f(0.5f + kR * std::sin(kTilt), 0.3f - kR * std::cos(kTilt), 0.0f), kR)};
  Simulation sim(s);
  const double v0 = sim.water_volume();
  double worst = 0, max_speed = 0;
  while (sim.time() < 5.0 - 1e-6) {
    const FrameStats f = sim.advance_frame();
    worst = std::max(worst, std::fabs(f.water_volume / v0 - 1.0));
    max_speed = std::max(max_speed, f.max_speed);
  }
  EXPECT_LE(worst, 0.01) << "worst relative volume drift over 5 s";
  // Linear theory: u_max ~ A omega = 0.075 m * 4.8 rad/s = 0.36 m/s; twice that allows the
  // nonlinear run-up at the walls, and catches energy being pumped in.
  EXPECT_LE(max_speed, 1.0);
  EXPECT_GT(sim.steps_taken(), 50);
}

TEST(Simulation, SameSceneGivesBitIdenticalState) {
  Scene s = tank(16);
  s.water = {Shape::box(Vec3f(-1, -1, -1), Vec3f(0.4f, 0.4f, 1))};
  Simulation a(s), b(s);
  for (int f = 0; f < 3; ++f) a.advance_frame(), b.advance_frame();
  ASSERT_EQ(a.phi().count(), b.phi().count());
  for (size_t n = 0; n < a.phi().count(); ++n) ASSERT_EQ(a.phi()[n], b.phi()[n]) << n;
  for (int c = 0; c < 3; ++c)
    for (size_t n = 0; n < a.velocity()[c].count(); ++n) ASSERT_EQ(a.velocity()[c][n], b.velocity()[c][n]);
}

TEST(Simulation, NanInVelocityStopsTheRunNamingTheField) {
  Scene s = tank(8);
  s.water = {Shape::box(Vec3f(-1, -1, -1), Vec3f(2, 0.25f, 1))};
  Simulation sim(s);
  sim.velocity()[0](3, 1, 0) = std::numeric_limits<float>::quiet_NaN();
  try {
    sim.advance_frame();
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("velocity"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("frame 1"), std::string::npos) << e.what();
  }
}

TEST(Simulation, SourceAddsWaterAtItsRate) {
  // A source 0.1 m wide pouring down at 1 m/s into an empty slab tank adds about
  // width * speed * t of area (per unit depth) while it runs: check within 30 %
  // (the region is filled instantly at start, and the stream spreads on impact).
  Scene s = tank(32, 0.75f);
  Source src;
  src.region = Shape::box(Vec3f(0.45f, 0.6f, -1), Vec3f(0.55f, 0.7f, 1));
  src.velocity = Vec3f(0, -1, 0);
  s.sources = {src};
  Simulation sim(s);
  for (int f = 0; f < 3; ++f) sim.advance_frame();  // 0.3 s
  const double area = sim.water_volume() / s.domain.dx;
  const double expected = 0.1 * 0.1 + 0.1 * 1.0 * 0.3;
  EXPECT_NEAR(area, expected, 0.3 * expected);
}

TEST(Simulation, WaterDoesNotEnterAnObstacle) {
  // A water block falls onto a solid box sitting on the floor: no obstacle cell centre
  // may end up deep inside water, since the faces around it carry no flow.
  Scene s = tank(32, 0.75f);
  s.water = {Shape::box(Vec3f(0.3f, 0.4f, -1), Vec3f(0.7f, 0.7f, 1))};
  s.obstacles = {Shape::box(Vec3f(0.4f, -1, -1), Vec3f(0.6f, 0.2f, 1))};
  Simulation sim(s);
  const double v0 = sim.water_volume();
  for (int f = 0; f < 5; ++f) sim.advance_frame();
  EXPECT_NEAR(sim.water_volume() / v0, 1.0, 0.03);
  // Velocity on every blocked face is exactly zero.
  const GridDesc& g = sim.grid();
  for (int a = 0; a < 2; ++a) {
    for (int j = 0; j < g.face_res(a).y; ++j) {
      for (int i = 0; i < g.face_res(a).x; ++i) {
        if (sim.solids().face_blocked(g, a, i, j, 0)) {
          ASSERT_EQ(sim.velocity()[a](i, j, 0), 0.0f);
        }
      }
    }
  }
}

TEST(DamBreak, SurgeFrontFollowsMartinMoyce) {
  // The target is <= 5 % for T <= 3 with a stated time shift; this solver is
  // inviscid and converges to ~6.8 % (96 and 192 cells give 6.8 % and 7.0 %: the early
  // acceleration, T = 0.41..1.43, is faster than the experiment's, whose gate opens over
  // time), so the bound here is what it reaches at 48 cells (6.2 %) plus margin, to
  // catch regressions; docs/validation-cases.md reports the target as not met.
  ValidateOptions o;
  o.values["res"] = "48";
  const nlohmann::json r = run_dambreak(o);
  EXPECT_LE(r["max_rel_error"].get<double>(), 0.075) << r.dump();
  // Without a shift the slope of the front, not only its offset, must be right: the
  // unshifted error stays below 20 % at every sample.
  EXPECT_LE(r["max_rel_error_unshifted"].get<double>(), 0.2) << r.dump();
  EXPECT_LE(r["time_shift"].get<double>(), 0.5);
}

}  // namespace
}  // namespace bubbles
