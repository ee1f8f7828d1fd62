// Parity of DeviceProjection::project with PressureProjection::project (free surface):
// same CG iteration count (within 1), pressure, velocity and face_valid, on a 32^3
// half-full closed tank with a sloshing velocity, a 24x40x24 open-top box with an
// obstacle, and a closed full tank (the enclosed-region gauge).
#include <gtest/gtest.h>

#include <cstdio>

#include "sim/grid/pressure_projection.h"
#include "tests/vulkan/pressure/pressure_test_util.h"
#include "tests/vulkan/vulkan_test_context.h"

namespace bubbles::gpu {
namespace {

struct Outcome {
  ProjectionResult cpu, dev;
  double p_diff = 0, p_max = 0, u_diff = 0, u_max = 0;
  size_t valid_mismatch = 0, valid_count = 0;
};

Outcome run_both(Context& ctx, const SloshTank& t, float dt, DeviceProjection& dev) {
  Outcome o;
  ProjectionSettings ps;
  PressureProjection cpu;
  MacVelocity u = t.u;
  o.cpu = cpu.project(t.g, t.solids, t.phi, dt, u, ps);

  testing::DeviceTank dt_(ctx, t);
  Stream s(ctx);
  o.dev = dev.project(s, dt_.solids, dt_.phi, dt, dt_.u, ps);
  s.submit();
  const Array3f p = dev.pressure().read();
  for (size_t n = 0; n < p.count(); ++n) {
    o.p_diff = std::max(o.p_diff, double(std::abs(p[n] - cpu.pressure()[n])));
    o.p_max = std::max(o.p_max, double(std::abs(cpu.pressure()[n])));
  }
  MacVelocity ud;
  ud.resize(t.g);
  dt_.u.download(ud);
  for (int a = 0; a < 3; ++a) {
    for (size_t n = 0; n < u[a].count(); ++n) {
      o.u_diff = std::max(o.u_diff, double(std::abs(ud[a][n] - u[a][n])));
      o.u_max = std::max(o.u_max, double(std::abs(u[a][n])));
    }
    Array3u8 v;
    download_mask(dev.face_valid()[size_t(a)], v);
    for (size_t n = 0; n < v.count(); ++n) {
      o.valid_mismatch += v[n] != cpu.face_valid()[size_t(a)][n];
      o.valid_count += v[n];
    }
  }
  return o;
}

Outcome run_both(Context& ctx, const SloshTank& t, float dt) {
  DeviceProjection dev(ctx, t.g);
  return run_both(ctx, t, dt, dev);
}

void expect_parity(const Outcome& o) {
  std::printf("  cpu %d iterations (residual %.3g), device %d (%.3g); max|dp| %.3g of max|p| %.3g Pa; max|du| %.3g of max|u| %.3g m/s; valid faces %zu\n",
              o.cpu.iterations, o.cpu.residual, o.dev.iterations, o.dev.residual, o.p_diff, o.p_max, o.u_diff, o.u_max,
              o.valid_count);
  EXPECT_TRUE(o.cpu.converged);
  EXPECT_TRUE(o.dev.converged);
  // Both run the same double CG with the same float preconditioner; they differ by
  // rounding (reduction trees, coarsest inverse), so the stopping test may flip by one.
  EXPECT_LE(std::abs(o.cpu.iterations - o.dev.iterations), 1) << o.cpu.iterations << " vs " << o.dev.iterations;
  // Both solve to ||r|| <= 1e-5 ||b||; the pressure error of either is well below that,
  // and the rounding differences are ~1e-7: 1e-4 of max |p| bounds both.
  EXPECT_GT(o.p_max, 0.0);
  EXPECT_LE(o.p_diff, 1e-4 * o.p_max) << "max |p| " << o.p_max;
  EXPECT_LE(o.u_diff, 1e-5 * o.u_max) << "max |u| " << o.u_max;
  EXPECT_EQ(o.valid_mismatch, 0u);
  EXPECT_GT(o.valid_count, 0u);
}

TEST(DeviceProjection, HalfFullClosedTankMatchesCpuProjection) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  const SloshTank t = make_slosh_tank({32, 32, 32}, false, false);
  const Outcome o = run_both(*ctx, t, 0.01f);
  expect_parity(o);
}

TEST(DeviceProjection, OpenBoxWithObstacleMatchesCpuProjection) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  const SloshTank t = make_slosh_tank({24, 40, 24}, true, true);
  const Outcome o = run_both(*ctx, t, 0.01f);
  expect_parity(o);
}

TEST(DeviceProjection, ClosedFullTankPinsItsGaugeLikeCpu) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  SloshTank t = make_slosh_tank({16, 16, 16}, true, false);
  t.phi.fill(-1.0f);  // water everywhere, no air: one enclosed region
  const Outcome o = run_both(*ctx, t, 0.01f);
  expect_parity(o);
}

TEST(DeviceProjection, WaterSealedBelowASolidSlabIsPinnedLikeCpu) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  // A half-full 16 x 20 x 12 tank cut by a solid plate at j = 3: the water under it is a
  // region without air (mean-removed right side, gauge at its first cell, pinned
  // residual in the stopping test), the water above reaches the surface.
  SloshTank t = make_slosh_tank({16, 20, 12}, false, false);
  for (int k = 0; k < 12; ++k)
    for (int i = 0; i < 16; ++i) t.solids.solid(i, 3, k) = 1;
  const Outcome o = run_both(*ctx, t, 0.01f);
  expect_parity(o);
}

TEST(DeviceProjection, SlabKeepsItsZWallsClosedLikeCpu) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  // res.z == 1: z is never coarsened (the non-coarsened transfer paths) and the z walls
  // block even when marked open.
  SloshTank t = make_slosh_tank({32, 32, 1}, true, true);
  t.solids.walls[size_t(wall_index(2, 0))] = WallType::Open;
  t.u[2].fill(0.0f);
  const Outcome o = run_both(*ctx, t, 0.01f);
  expect_parity(o);
}

TEST(DeviceProjection, RepeatedProjectionsOnChangingScenesEachMatchCpu) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  // One DeviceProjection reused: half-full, then sealed full (pinned), then half-full
  // with an obstacle and open top: no state of one call leaks into the next.
  const Vec3i res{16, 24, 16};
  SloshTank a = make_slosh_tank(res, false, false);
  SloshTank b = make_slosh_tank(res, true, false);
  b.phi.fill(-1.0f);
  SloshTank c = make_slosh_tank(res, true, true);
  DeviceProjection dev(*ctx, a.g);
  for (const SloshTank* t : {&a, &b, &c}) expect_parity(run_both(*ctx, *t, 0.01f, dev));
}

}  // namespace
}  // namespace bubbles::gpu
