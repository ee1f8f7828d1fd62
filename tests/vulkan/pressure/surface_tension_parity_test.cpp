// Surface tension (ProjectionSettings::surface_tension > 0; Kang, Fedkiw & Liu 2000) in
// DeviceProjection::project against PressureProjection::project and against the
// Young-Laplace jump [p] = sigma kappa = 2 sigma / R of a sphere: the device curvature
// kernel against level_set_curvature, a water drop at rest (free surface), an air bubble
// at rest in a closed full tank (two-phase) and a tank with a wavy surface (both models,
// at rest and with a sloshing flow).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim/grid/curvature.h"
#include "sim/grid/pressure_projection.h"
#include "tests/vulkan/pressure/pressure_test_util.h"
#include "tests/vulkan/vulkan_test_context.h"

namespace bubbles::gpu {
namespace {

constexpr float kSigmaWater = 0.0728f;  // N/m, water/air at 20 C
constexpr float kDt = 0.01f;            // s

/// A closed 32^3 box (dx = 1/32 m) holding a sphere of radius r (m) at its centre, at rest:
/// phi = |p - c| - r (a water drop) or r - |p - c| inside water everywhere else (an air
/// bubble).
SloshTank sphere_scene(float r, bool bubble) {
  SloshTank t = make_slosh_tank({32, 32, 32}, false, false);
  const Vec3f c = 0.5f * t.g.extent();
  for (int k = 0; k < t.g.res.z; ++k)
    for (int j = 0; j < t.g.res.y; ++j)
      for (int i = 0; i < t.g.res.x; ++i) {
        const Vec3f d = t.g.cell_center(i, j, k) - c;
        const float s = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z) - r;
        t.phi(i, j, k) = bubble ? -s : s;
      }
  for (int a = 0; a < 3; ++a) t.u[a].fill(0.0f);
  return t;
}

/// A tank of res cells with water below y = 0.5 + 0.05 sin(4 pi x / X) (two waves across,
/// crest curvature 0.05 (4 pi / X)^2 ~ 8 1/m at X = 1 m), at rest or with the sloshing
/// velocity of make_slosh_tank.
SloshTank wavy_tank(Vec3i res, bool moving, bool open_top) {
  SloshTank t = make_slosh_tank(res, false, open_top);
  const float width = t.g.extent().x, pi = 3.14159265f;
  for (int k = 0; k < res.z; ++k)
    for (int j = 0; j < res.y; ++j)
      for (int i = 0; i < res.x; ++i) {
        const Vec3f p = t.g.cell_center(i, j, k);
        t.phi(i, j, k) = p.y - (0.5f + 0.05f * std::sin(4.0f * pi * p.x / width));
      }
  if (!moving)
    for (int a = 0; a < 3; ++a) t.u[a].fill(0.0f);
  return t;
}

struct Outcome {
  ProjectionResult cpu, dev;
  Array3f p_cpu, p_dev;
  MacVelocity u_cpu, u_dev;
  double p_diff = 0, p_max = 0, u_diff = 0, u_max = 0;
  size_t valid_mismatch = 0;
};

/// One projection of scene t on both backends with settings ps.
Outcome run_both(Context& ctx, const SloshTank& t, const ProjectionSettings& ps) {
  Outcome o;
  PressureProjection cpu;
  o.u_cpu = t.u;
  o.cpu = cpu.project(t.g, t.solids, t.phi, kDt, o.u_cpu, ps);
  o.p_cpu = cpu.pressure();

  testing::DeviceTank d(ctx, t);
  DeviceProjection dev(ctx, t.g);
  Stream s(ctx);
  o.dev = dev.project(s, d.solids, d.phi, kDt, d.u, ps);
  s.submit();
  o.p_dev = dev.pressure().read();
  o.u_dev.resize(t.g);
  d.u.download(o.u_dev);
  for (size_t n = 0; n < o.p_dev.count(); ++n) {
    o.p_diff = std::max(o.p_diff, double(std::abs(o.p_dev[n] - o.p_cpu[n])));
    o.p_max = std::max(o.p_max, double(std::abs(o.p_cpu[n])));
  }
  for (int a = 0; a < 3; ++a) {
    for (size_t n = 0; n < o.u_cpu[a].count(); ++n) {
      o.u_diff = std::max(o.u_diff, double(std::abs(o.u_dev[a][n] - o.u_cpu[a][n])));
      o.u_max = std::max(o.u_max, double(std::abs(o.u_cpu[a][n])));
    }
    Array3u8 v;
    download_mask(dev.face_valid()[size_t(a)], v);
    for (size_t n = 0; n < v.count(); ++n) o.valid_mismatch += v[n] != cpu.face_valid()[size_t(a)][n];
  }
  std::printf("  cpu %d iterations (residual %.3g), device %d (%.3g); max|dp| %.3g of max|p| %.3g Pa; "
              "max|du| %.3g of max|u| %.3g m/s\n",
              o.cpu.iterations, o.cpu.residual, o.dev.iterations, o.dev.residual, o.p_diff, o.p_max, o.u_diff, o.u_max);
  return o;
}

/// The tolerances of projection_parity_test.cpp: both solve the same system with the same
/// double CG and float V-cycle to ||r|| <= 1e-5 ||b||; they differ by rounding (reduction
/// trees, coarsest inverse), so the stopping test may flip by one iteration, the pressure
/// agrees within 1e-4 of max |p| and the velocity within 1e-5 of max |u| (+ 1e-9 m/s for
/// scenes at rest, whose |u| after the projection is itself only the CG residual).
void expect_parity(const Outcome& o) {
  EXPECT_TRUE(o.cpu.converged);
  EXPECT_TRUE(o.dev.converged);
  EXPECT_LE(std::abs(o.cpu.iterations - o.dev.iterations), 1) << o.cpu.iterations << " vs " << o.dev.iterations;
  EXPECT_GT(o.p_max, 0.0);
  EXPECT_LE(o.p_diff, 1e-4 * o.p_max) << "max |p| " << o.p_max;
  EXPECT_LE(o.u_diff, 1e-5 * o.u_max + 1e-9) << "max |u| " << o.u_max;
  EXPECT_EQ(o.valid_mismatch, 0u);
}

ProjectionSettings with_tension(float sigma, bool two_phase) {
  ProjectionSettings ps;
  ps.surface_tension = sigma;
  ps.two_phase = two_phase;
  ps.air_density = 1.2f;
  return ps;
}

void expect_curvature_parity(Context& ctx, const SloshTank& t) {
  Array3f cpu;
  level_set_curvature(t.g, t.phi, cpu);
  testing::DeviceTank d(ctx, t);
  DeviceCurvature dev(ctx);
  DeviceField kappa(ctx, t.g.res);
  Stream s(ctx);
  dev.record(s, t.g, d.phi, kappa);
  s.submit();
  const Array3f k = kappa.read();
  double diff = 0, kmax = 0;
  for (size_t n = 0; n < k.count(); ++n) {
    diff = std::max(diff, double(std::abs(k[n] - cpu[n])));
    kmax = std::max(kmax, double(std::abs(cpu[n])));
  }
  std::printf("  curvature: max|dk| %.3g of max|k| %.3g 1/m\n", diff, kmax);
  EXPECT_GT(kmax, 0.0);
  // Same double operations in the same order (precise), rounded once to float: equal on an
  // IEEE device (lavapipe); 4 float ulps of max |k| allow a device whose double divide or
  // square root is off by an ulp.
  EXPECT_LE(diff, 4 * 1.2e-7 * kmax);
}

TEST(DeviceSurfaceTension, CurvatureKernelMatchesLevelSetCurvature) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  expect_curvature_parity(*ctx, sphere_scene(0.25f, false));  // 3D, clamp at +-2/dx in the far corners
  expect_curvature_parity(*ctx, wavy_tank({32, 32, 1}, false, false));  // slab: z inactive, clamp 1/dx
}

TEST(DeviceSurfaceTension, DropAtRestHoldsYoungLaplacePressureLikeCpu) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  // Water drop of radius R = 0.25 m (8 cells) in air, at rest: inside, p = sigma 2 / R.
  const float R = 0.25f;
  const SloshTank t = sphere_scene(R, false);
  const Outcome o = run_both(*ctx, t, with_tension(kSigmaWater, false));
  expect_parity(o);
  // Analytic: the ghost-fluid Dirichlet values are sigma kappa with kappa = 2/r (the level
  // set through each cell centre, r = R - theta dx and R + (1 - theta) dx) interpolated
  // linearly to the interface: off 2/R by at most (dx/R)^2 / 4 = 0.4% at 8 cells per
  // radius, plus the O((dx/R)^2) error of the central differences (~0.4%); the interior
  // pressure is a weighted mean of them: every water cell within 1% of 2 sigma / R.
  const double laplace = 2.0 * kSigmaWater / R;
  double worst_cpu = 0, worst_dev = 0;
  for (size_t n = 0; n < t.phi.count(); ++n) {
    if (t.phi[n] >= 0.0f) continue;
    worst_cpu = std::max(worst_cpu, std::abs(double(o.p_cpu[n]) - laplace));
    worst_dev = std::max(worst_dev, std::abs(double(o.p_dev[n]) - laplace));
  }
  std::printf("  2 sigma / R = %.5g Pa; max |p - 2 sigma/R| cpu %.3g, device %.3g Pa\n", laplace, worst_cpu, worst_dev);
  EXPECT_LE(worst_cpu, 0.01 * laplace);
  EXPECT_LE(worst_dev, 0.01 * laplace);
}

TEST(DeviceTwoPhaseSurfaceTension, BubbleAtRestHoldsYoungLaplaceJumpLikeCpu) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  // Air bubble of radius R = 0.25 m in a closed tank full of water, at rest (two-phase, the
  // gauge pinned at the first cell): p_air - p_water = 2 sigma / R.
  const float R = 0.25f;
  const SloshTank t = sphere_scene(R, true);
  const Outcome o = run_both(*ctx, t, with_tension(kSigmaWater, true));
  expect_parity(o);
  // Analytic: the jump of the bubble's centre cell over the tank's corner cell (water far
  // from the bubble), both backends; interpolated curvature as for the drop: within 1%.
  const double laplace = 2.0 * kSigmaWater / R;
  const Vec3i c{t.g.res.x / 2, t.g.res.y / 2, t.g.res.z / 2}, corner{0, 0, 0};
  const double jump_cpu = double(o.p_cpu(c.x, c.y, c.z)) - o.p_cpu(corner.x, corner.y, corner.z);
  const double jump_dev = double(o.p_dev(c.x, c.y, c.z)) - o.p_dev(corner.x, corner.y, corner.z);
  std::printf("  2 sigma / R = %.5g Pa; p_air - p_water cpu %.5g, device %.5g Pa\n", laplace, jump_cpu, jump_dev);
  EXPECT_NEAR(jump_cpu, laplace, 0.01 * laplace);
  EXPECT_NEAR(jump_dev, laplace, 0.01 * laplace);
}

TEST(DeviceSurfaceTension, WavySurfaceTankMatchesCpuProjection) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  // At rest: the pressure is sigma kappa at the surface only (~0.6 Pa at the crests).
  expect_parity(run_both(*ctx, wavy_tank({32, 32, 16}, false, false), with_tension(kSigmaWater, false)));
  // Sloshing, open top: sigma = 100 N/m (unphysical) so the jump (~800 Pa) is not lost in
  // the ~1e4 Pa the flow needs; it must move the pressure by far more than the parity
  // tolerance, so the test sees the jump terms.
  const SloshTank t = wavy_tank({32, 32, 16}, true, true);
  const Outcome with = run_both(*ctx, t, with_tension(100.0f, false));
  expect_parity(with);
  const Outcome without = run_both(*ctx, t, ProjectionSettings{});
  double change = 0;
  for (size_t n = 0; n < with.p_dev.count(); ++n)
    change = std::max(change, double(std::abs(with.p_dev[n] - without.p_dev[n])));
  EXPECT_GT(change, 100 * 1e-4 * with.p_max);
}

TEST(DeviceTwoPhaseSurfaceTension, WavySurfaceTankMatchesCpuProjection) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  expect_parity(run_both(*ctx, wavy_tank({32, 32, 16}, false, true), with_tension(kSigmaWater, true)));
  expect_parity(run_both(*ctx, wavy_tank({32, 32, 16}, true, false), with_tension(100.0f, true)));
}

}  // namespace
}  // namespace bubbles::gpu
