// Parity of DeviceProjection::project with PressureProjection::project for the two-phase
// projection (ProjectionSettings::two_phase, eqs. P3, TP1; no surface tension): a 24x40x24
// closed tank, water below a tilted surface with an air bubble in it, a sloshing
// velocity, at density ratios 1000 and 10. Both solve the same system with the same
// multigrid-preconditioned CG in double; the device's float V-cycle and reductions round
// differently (tree vs row order), so iteration counts may differ by 1 and the pressure
// and velocity agree to the CG tolerance (1e-5 relative): pressure within 1e-4 of max |p|,
// velocity within 1e-5 of max |u|. The variable-coefficient pieces are also checked one by
// one: fine face coefficients, coarse coefficients and diagonals exactly, a smoother pass
// and the residual to float rounding.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim/grid/multigrid.h"
#include "sim/grid/pressure_projection.h"
#include "sim/grid/two_phase.h"
#include "tests/vulkan/pressure/pressure_test_util.h"
#include "tests/vulkan/vulkan_test_context.h"

namespace bubbles::gpu {
namespace {

/// The sloshing closed tank with an air bubble of radius 0.1 m at (X/2, 0.25, Z/2) in its
/// water (phi = max(phi_water, r - |p - c|): positive inside the bubble).
SloshTank bubble_tank(bool obstacle = false, bool open_top = false) {
  SloshTank t = make_slosh_tank({24, 40, 24}, obstacle, open_top);
  const Vec3f ext = t.g.extent();
  const Vec3f c{0.5f * ext.x, 0.25f, 0.5f * ext.z};
  for (int k = 0; k < t.g.res.z; ++k)
    for (int j = 0; j < t.g.res.y; ++j)
      for (int i = 0; i < t.g.res.x; ++i) {
        const Vec3f p = t.g.cell_center(i, j, k);
        const float dx = p.x - c.x, dy = p.y - c.y, dz = p.z - c.z;
        const float b = 0.1f - std::sqrt(dx * dx + dy * dy + dz * dz);
        t.phi(i, j, k) = std::max(t.phi(i, j, k), b);
      }
  return t;
}

ProjectionSettings two_phase_settings(float air_density) {
  ProjectionSettings ps;
  ps.two_phase = true;
  ps.density = 1000.0f;
  ps.air_density = air_density;
  return ps;
}

void expect_two_phase_parity(Context* ctx, const SloshTank& t, float air_density) {
  const float dt = 0.01f;
  const ProjectionSettings ps = two_phase_settings(air_density);
  PressureProjection cpu;
  MacVelocity u = t.u;
  const ProjectionResult rc = cpu.project(t.g, t.solids, t.phi, dt, u, ps);

  testing::DeviceTank d(*ctx, t);
  DeviceProjection dev(*ctx, t.g);
  Stream s(*ctx);
  const ProjectionResult rd = dev.project(s, d.solids, d.phi, dt, d.u, ps);
  s.submit();
  const Array3f p = dev.pressure().read();
  double p_diff = 0, p_max = 0, u_diff = 0, u_max = 0;
  for (size_t n = 0; n < p.count(); ++n) {
    p_diff = std::max(p_diff, double(std::abs(p[n] - cpu.pressure()[n])));
    p_max = std::max(p_max, double(std::abs(cpu.pressure()[n])));
  }
  MacVelocity ud;
  ud.resize(t.g);
  d.u.download(ud);
  size_t valid_mismatch = 0;
  for (int a = 0; a < 3; ++a) {
    for (size_t n = 0; n < u[a].count(); ++n) {
      u_diff = std::max(u_diff, double(std::abs(ud[a][n] - u[a][n])));
      u_max = std::max(u_max, double(std::abs(u[a][n])));
    }
    Array3u8 v;
    download_mask(dev.face_valid()[size_t(a)], v);
    for (size_t n = 0; n < v.count(); ++n) valid_mismatch += v[n] != cpu.face_valid()[size_t(a)][n];
  }
  std::printf("  rho ratio %g: cpu %d iterations (residual %.3g), device %d (%.3g); max|dp| %.3g of max|p| %.3g Pa; "
              "max|du| %.3g of max|u| %.3g m/s\n",
              double(ps.density / air_density), rc.iterations, rc.residual, rd.iterations, rd.residual, p_diff, p_max,
              u_diff, u_max);
  EXPECT_TRUE(rc.converged);
  EXPECT_TRUE(rd.converged);
  EXPECT_LE(std::abs(rc.iterations - rd.iterations), 1);
  EXPECT_GT(p_max, 0.0);
  EXPECT_LE(p_diff, 1e-4 * p_max);
  EXPECT_LE(u_diff, 1e-5 * u_max);
  EXPECT_EQ(valid_mismatch, 0u);
}

TEST(DeviceTwoPhaseProjection, MatchesCpuAtDensityRatio1000) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  expect_two_phase_parity(ctx, bubble_tank(), 1.0f);
}
TEST(DeviceTwoPhaseProjection, MatchesCpuAtDensityRatio10) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  expect_two_phase_parity(ctx, bubble_tank(), 100.0f);
}
/// Open top (open ghosts: the w / theta_open faces and their excess, no pinned gauge) and
/// a sphere obstacle (blocked faces, Neumann coarse cells) below the bubble.
TEST(DeviceTwoPhaseProjection, OpenTopTankWithObstacleMatchesCpu) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  expect_two_phase_parity(ctx, bubble_tank(true, true), 1.0f);
}
/// One DeviceProjection alternating free-surface and two-phase projections matches the
/// CPU each time (the two paths share x, pressure and face_valid).
TEST(DeviceTwoPhaseProjection, AlternatingWithFreeSurfaceKeepsParity) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  const SloshTank t = bubble_tank();
  DeviceProjection dev(*ctx, t.g);
  for (bool two : {true, false, true}) {
    ProjectionSettings ps = two ? two_phase_settings(1.0f) : ProjectionSettings{};
    PressureProjection cpu;
    MacVelocity u = t.u;
    const ProjectionResult rc = cpu.project(t.g, t.solids, t.phi, 0.01f, u, ps);
    testing::DeviceTank d(*ctx, t);
    Stream s(*ctx);
    const ProjectionResult rd = dev.project(s, d.solids, d.phi, 0.01f, d.u, ps);
    s.submit();
    const Array3f p = dev.pressure().read();
    double p_diff = 0, p_max = 0;
    for (size_t n = 0; n < p.count(); ++n) {
      p_diff = std::max(p_diff, double(std::abs(p[n] - cpu.pressure()[n])));
      p_max = std::max(p_max, double(std::abs(cpu.pressure()[n])));
    }
    EXPECT_LE(std::abs(rc.iterations - rd.iterations), 1) << "two_phase " << two;
    EXPECT_GT(p_max, 0.0);
    EXPECT_LE(p_diff, 1e-4 * p_max) << "two_phase " << two;
  }
}

/// Fine face coefficients w_f = rho_water / rho_f (eq. TP1 between the two cells) on every
/// interior face, exactly; 0 on the closed tank's boundary faces.
TEST(DeviceTwoPhaseProjection, FaceCoefficientsEqualWaterOverFaceDensityExactly) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  const SloshTank t = bubble_tank();
  const ProjectionSettings ps = two_phase_settings(1.0f);
  testing::DeviceTank d(*ctx, t);
  DeviceTwoPhaseProjection tp(*ctx, t.g);
  std::array<DeviceMask, 3> valid{DeviceMask(*ctx, t.g.face_res(0)), DeviceMask(*ctx, t.g.face_res(1)),
                                  DeviceMask(*ctx, t.g.face_res(2))};
  DeviceField pressure(*ctx, t.g.res);
  const DeviceField kappa(*ctx, t.g.res);  // curvature: not read without surface tension
  const PaddedLayout l(t.g.res);
  Buffer x(*ctx, size_t(l.count) * 8);
  Stream s(*ctx);
  s.fill(x, 0u);
  tp.project(s, d.solids, d.phi, kappa, 0.01f, d.u, ps, MultigridSettings{}, x, pressure, valid);
  s.submit();
  const PhaseProperties m{ps.density, ps.air_density, 0.0f, 0.0f};
  size_t checked = 0;
  for (int a = 0; a < 3; ++a) {
    const std::vector<float> c = tp.coef(0, a).read<float>();
    const Vec3i fr = t.g.face_res(a);
    const Vec3i o = axis_offset(a);
    for (int k = 0; k < fr.z; ++k)
      for (int j = 0; j < fr.y; ++j)
        for (int i = 0; i < fr.x; ++i) {
          const int n[3] = {i, j, k};
          const bool boundary = n[a] == 0 || n[a] == t.g.res[a];
          const float want =
              boundary ? 0.0f : ps.density / face_density(t.phi(i - o.x, j - o.y, k - o.z), t.phi(i, j, k), m);
          ASSERT_EQ(c[size_t(l.index(i, j, k))], want) << "axis " << a << " face " << i << "," << j << "," << k;
          ++checked;
        }
  }
  EXPECT_GT(checked, 0u);
}

/// From the device's fine level (types, diagonal, face coefficients) a CPU variable-
/// coefficient MultigridPreconditioner builds the same coarse coefficients and diagonals
/// exactly, and one smoother pass and the residual on the fine level agree to float
/// rounding (1e-5 of the largest value; the float face sums round in the same order).
TEST(DeviceTwoPhaseProjection, VariableMultigridLevelsEqualTheCpuHierarchy) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  const SloshTank t = bubble_tank();
  const ProjectionSettings ps = two_phase_settings(1.0f);
  testing::DeviceTank d(*ctx, t);
  DeviceTwoPhaseProjection tp(*ctx, t.g);
  std::array<DeviceMask, 3> valid{DeviceMask(*ctx, t.g.face_res(0)), DeviceMask(*ctx, t.g.face_res(1)),
                                  DeviceMask(*ctx, t.g.face_res(2))};
  DeviceField pressure(*ctx, t.g.res);
  const DeviceField kappa(*ctx, t.g.res);  // curvature: not read without surface tension
  const PaddedLayout l(t.g.res);
  Buffer x(*ctx, size_t(l.count) * 8);
  Stream s(*ctx);
  s.fill(x, 0u);
  tp.project(s, d.solids, d.phi, kappa, 0.01f, d.u, ps, MultigridSettings{}, x, pressure, valid);
  s.submit();
  MultigridPreconditioner cpu;
  cpu.resize(t.g.res, std::array<bool, 6>{}, MultigridSettings{}, true);
  ASSERT_EQ(cpu.level_count(), tp.multigrid().level_count());
  {
    DeviceLevel& F = tp.multigrid().level(0);
    const std::vector<uint32_t> type = F.type.read<uint32_t>();
    PoissonLevel& C = cpu.level_mut(0);
    for (size_t c = 0; c < type.size(); ++c) C.type[c] = uint8_t(type[c]);
    C.diag = F.diag.read<float>();
    for (int a = 0; a < 3; ++a) C.coef[size_t(a)] = tp.coef(0, a).read<float>();
  }
  cpu.build();
  for (int lv = 1; lv < cpu.level_count(); ++lv) {
    const PoissonLevel& C = cpu.level(lv);
    const std::vector<float> diag = tp.multigrid().level(lv).diag.read<float>();
    for (size_t c = 0; c < diag.size(); ++c) ASSERT_EQ(diag[c], C.diag[c]) << "level " << lv << " element " << c;
    for (int a = 0; a < 3; ++a) {
      const std::vector<float> cc = tp.coef(lv, a).read<float>();
      for (size_t c = 0; c < cc.size(); ++c)
        ASSERT_EQ(cc[c], C.coef[size_t(a)][c]) << "level " << lv << " axis " << a << " element " << c;
    }
  }
  // One red pass then the residual from random x and b on the fine level.
  PoissonLevel& C = cpu.level_mut(0);
  DeviceLevel& D = tp.multigrid().level(0);
  C.x = testing::random_on_fluid(C.diag, 11);
  C.b = testing::random_on_fluid(C.diag, 12);
  D.x.upload(C.x.data(), C.x.size() * 4);
  D.b.upload(C.b.data(), C.b.size() * 4);
  cpu.stage_smooth(0, 0);
  cpu.stage_residual(0);
  tp.smooth(s, 0, 0);
  tp.residual(s, 0);
  s.submit();
  const testing::Diff dx = testing::padded_diff(l, D.x.read<float>(), C.x);
  const testing::Diff dr = testing::padded_diff(l, D.res.read<float>(), C.res);
  std::printf("  smooth max diff %.3g of %.3g; residual %.3g of %.3g\n", dx.max_abs, dx.ref_max, dr.max_abs, dr.ref_max);
  EXPECT_LE(dx.max_abs, 1e-5 * dx.ref_max);
  EXPECT_LE(dr.max_abs, 1e-5 * dr.ref_max);
}

}  // namespace
}  // namespace bubbles::gpu
