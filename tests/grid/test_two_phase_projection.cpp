// Two-phase projection (variable density, ghost-fluid density jump and surface tension)
// and the variable-coefficient mode of the multigrid preconditioner.
#include <gtest/gtest.h>

#include <cmath>
#include "pressure_test_scenes.h"
#include "sim/core/rng.h"
#include "sim/grid/curvature.h"
#include "sim/grid/multigrid.h"
#include "sim/grid/pressure_projection.h"

namespace bubbles {
namespace {

using test::Tank;

constexpr float kG = 9.81f;
constexpr float kRhoWater = 1000.0f;

/// Settings of a two-phase projection at density ratio rho_water / rho_air = ratio.
ProjectionSettings two_phase_settings(float ratio, float tol = 1e-6f) {
  ProjectionSettings s;
  s.two_phase = true;
  s.density = kRhoWater;
  s.air_density = kRhoWater / ratio;
  s.tolerance = tol;
  s.max_iterations = 500;
  return s;
}

/// Closed tank with a flat interface at height h (m); slab when res.z == 1.
Tank flat_tank(Vec3i res, float h) { return test::make_tank(res, [h](float, float) { return h; }, false, false); }

/// Gravity applied for dt to every face (what the solver does before projecting).
void add_gravity(Tank& t, float dt) {
  for (size_t n = 0; n < t.u[1].count(); ++n) t.u[1][n] -= kG * dt;
}

/// A 48 x 48 unit slab at rest, no solids, with the signed distance to a circle of
/// radius R at its centre: air inside (phi > 0) or a water drop (phi < 0 inside).
Tank circle_slab(float R, bool air_inside) {
  Tank t;
  t.g = GridDesc{{48, 48, 1}, 1.0f / 48.0f, {0, 0, 0}};
  t.phi.resize(t.g.res);
  t.solids.solid.resize(t.g.res, 0);
  for (int j = 0; j < t.g.res.y; ++j)
    for (int i = 0; i < t.g.res.x; ++i) {
      const Vec3f p = t.g.cell_center(i, j, 0);
      const float d = std::hypot(p.x - 0.5f, p.y - 0.5f) - R;
      t.phi(i, j, 0) = air_inside ? -d : d;
    }
  t.u.resize(t.g);
  return t;
}

class TwoPhaseRatios : public ::testing::TestWithParam<float> {};

TEST_P(TwoPhaseRatios, HydrostaticColumnStaysAtRestWithPiecewiseLinearPressure) {
  // Water below y = 0.53 (between cell centres, so theta is fractional), air above, closed
  // box, gravity for one step. The ghost-fluid face density theta rho_w + (1-theta) rho_a
  // makes the discrete hydrostatic pressure exact: the projected velocity must vanish to
  // the solver tolerance (u* = g dt = 0.098 m/s, tol 1e-6 relative: < 1e-6 m/s with the
  // air faces' weight 1000 amplifying the residual), and pressure differences must follow
  // rho g dy in each phase and the mixed density across the interface.
  const float ratio = GetParam();
  Tank t = flat_tank({12, 32, 10}, 0.53f);
  const float dt = 0.01f;
  add_gravity(t, dt);
  test::zero_blocked(t, t.u);
  PressureProjection proj;
  const ProjectionResult r = proj.project(t.g, t.solids, t.phi, dt, t.u, two_phase_settings(ratio, 1e-7f));
  EXPECT_TRUE(r.converged);
  double umax = 0;
  for (int a = 0; a < 3; ++a)
    for (size_t n = 0; n < t.u[a].count(); ++n) umax = std::max(umax, std::abs(double(t.u[a][n])));
  EXPECT_LE(umax, 1e-6) << "ratio " << ratio;
  // Pressure: exact hydrostatic p(y) up to the gauge, in both phases.
  const float rho_air = kRhoWater / ratio;
  auto exact = [&](float y) {  // relative to the interface at 0.53
    const float h = 0.53f;
    return y < h ? kRhoWater * kG * (h - y) : -rho_air * kG * (y - h);
  };
  const Array3f& p = proj.pressure();
  const float gauge = p(5, 0, 4) - exact(t.g.cell_center(5, 0, 4).y);
  double perr = 0;
  for (int j = 0; j < t.g.res.y; ++j)
    perr = std::max(perr, std::abs(double(p(3, j, 7) - gauge - exact(t.g.cell_center(3, j, 7).y))));
  EXPECT_LE(perr, 1e-3 * kRhoWater * kG * 0.53f) << "ratio " << ratio;
}

TEST_P(TwoPhaseRatios, LeavesDivergenceBelowToleranceInBothPhases) {
  // Random velocities, wavy interface, sphere obstacle, open top: after the projection the
  // net outflow of every open cell (water and air) is below the solve's tolerance times
  // the initial maximum (the CG residual is exactly minus the new net outflow).
  const float ratio = GetParam();
  Tank t = test::make_tank({32, 32, 24}, [](float x, float z) { return 0.5f + 0.08f * std::sin(6.0f * x) * std::cos(5.0f * z); },
                           true, true);
  test::randomize(t.u, 11, 1.0f);
  test::zero_blocked(t, t.u);
  double b0 = 0;
  for (int k = 0; k < t.g.res.z; ++k)
    for (int j = 0; j < t.g.res.y; ++j)
      for (int i = 0; i < t.g.res.x; ++i)
        if (!t.solids.cell_solid(i, j, k)) b0 = std::max(b0, std::abs(test::net_outflow(t.u, i, j, k)));
  PressureProjection proj;
  const float tol = 1e-5f;
  const ProjectionResult r = proj.project(t.g, t.solids, t.phi, 0.01f, t.u, two_phase_settings(ratio, tol));
  ASSERT_TRUE(r.converged) << r.iterations;
  double after = 0;
  for (int k = 0; k < t.g.res.z; ++k)
    for (int j = 0; j < t.g.res.y; ++j)
      for (int i = 0; i < t.g.res.x; ++i)
        if (!t.solids.cell_solid(i, j, k)) after = std::max(after, std::abs(test::net_outflow(t.u, i, j, k)));
  // float face storage adds ~1e-7 * |u| rounding per face on top of the solver tolerance.
  EXPECT_LE(after, 1.5 * tol * b0 + 1e-6) << "ratio " << ratio << ", iterations " << r.iterations;
  std::printf("[ two-phase projection 32x32x24 ] ratio %g: %d MGPCG iterations to %.1e\n", double(ratio), r.iterations,
              double(tol));
}

INSTANTIATE_TEST_SUITE_P(DensityRatios, TwoPhaseRatios, ::testing::Values(10.0f, 1000.0f));

TEST(TwoPhaseProjection, StaticBubblePressureJumpIsSigmaOverR) {
  // Laplace's law in a slab: a circular air bubble of radius R in water, no gravity, at
  // rest. The surface-tension jump of the ghost-fluid method must give p_in - p_out =
  // sigma / R (2D). Curvature from central differences of a signed distance on a grid
  // with R = 12 dx is accurate to ~1%; we accept 3%.
  const float R = 0.25f;
  Tank t = circle_slab(R, /*air_inside=*/true);
  const GridDesc& g = t.g;
  ProjectionSettings s = two_phase_settings(1000.0f, 1e-8f);
  s.surface_tension = 0.0728f;
  PressureProjection proj;
  const float dt = 0.001f;
  proj.project(g, t.solids, t.phi, dt, t.u, s);
  const Array3f& p = proj.pressure();
  const double jump = double(p(24, 24, 0)) - double(p(2, 2, 0));
  EXPECT_NEAR(jump, 0.0728 / R, 0.03 * 0.0728 / R);
  // The pressure inside is uniform (constant curvature): no spurious push from the jump.
  EXPECT_NEAR(double(p(20, 26, 0)), double(p(24, 24, 0)), 0.03 * 0.0728 / R);
}

TEST(FreeSurfaceProjection, SurfaceTensionGivesLaplacePressureInADrop) {
  // The free-surface model with surface tension: a water drop of radius R at rest in a
  // slab, no gravity: the Dirichlet value sigma kappa at the surface makes the drop's
  // pressure sigma / R (air at 0).
  const float R = 0.25f;
  Tank t = circle_slab(R, /*air_inside=*/false);
  const GridDesc& g = t.g;
  ProjectionSettings s;
  s.surface_tension = 0.0728f;
  s.tolerance = 1e-8f;
  PressureProjection proj;
  proj.project(g, t.solids, t.phi, 0.001f, t.u, s);
  EXPECT_NEAR(double(proj.pressure()(24, 24, 0)), 0.0728 / R, 0.03 * 0.0728 / R);
}

TEST(LevelSetCurvature, MatchesSphereAndCircle) {
  // kappa of a signed distance to a sphere of radius R is 2/r at distance r from the
  // centre (1/r for a circle in a slab); second-order differences at R = 10 dx: < 1%.
  GridDesc g{{40, 40, 40}, 0.025f, {0, 0, 0}};
  Array3f phi(g.res), kappa;
  const Vec3f c(0.5f, 0.5f, 0.5f);
  for (int k = 0; k < 40; ++k)
    for (int j = 0; j < 40; ++j)
      for (int i = 0; i < 40; ++i) phi(i, j, k) = length(g.cell_center(i, j, k) - c) - 0.25f;
  level_set_curvature(g, phi, kappa);
  const float r = length(g.cell_center(30, 20, 20) - c);
  EXPECT_NEAR(kappa(30, 20, 20), 2.0f / r, 0.01f * 2.0f / r);
  GridDesc s{{40, 40, 1}, 0.025f, {0, 0, 0}};
  Array3f phi2(s.res);
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 40; ++i) phi2(i, j, 0) = 0.25f - length(s.cell_center(i, j, 0) - Vec3f(0.5f, 0.5f, s.cell_center(i, j, 0).z));
  level_set_curvature(s, phi2, kappa);
  const float r2 = length(s.cell_center(30, 20, 0) - Vec3f(0.5f, 0.5f, s.cell_center(30, 20, 0).z));
  EXPECT_NEAR(kappa(30, 20, 0), -1.0f / r2, 0.01f / r2);  // air inside: concave water side
}

TEST(MultigridPreconditioner, VariableCoefficientsStaySymmetricAndPositive) {
  // Variable mode with coefficients spanning 1..1000 (a two-phase tank), Dirichlet ghosts
  // on an open top and a pinned cell: <M x, y> = <x, M y> to float rounding (2e-5
  // relative, as for the constant mode) and <M x, x> > 0.
  const Vec3i res{40, 36, 20};
  PaddedLayout lay(res);
  MultigridPreconditioner mg;
  const std::array<bool, 6> open{false, false, false, true, false, false};
  mg.resize(res, open, {}, true);
  PoissonLevel& F = mg.fine();
  const int64_t stride[3] = {1, lay.sy, lay.sz};
  for (int k = -1; k <= res.z; ++k)
    for (int j = -1; j <= res.y; ++j)
      for (int i = -1; i <= res.x; ++i) {
        const size_t c = size_t(lay.index(i, j, k));
        const bool ghost = i < 0 || j < 0 || k < 0 || i >= res.x || j >= res.y || k >= res.z;
        F.type[c] = uint8_t(ghost ? (j >= res.y ? PoissonCell::Dirichlet : PoissonCell::Neumann) : PoissonCell::Fluid);
      }
  F.type[size_t(lay.index(3, 3, 3))] = uint8_t(PoissonCell::Dirichlet);  // a pinned gauge cell
  auto w_of = [&](int j) { return j > 20 ? 1000.0f : 1.0f; };             // air above y = 20
  for (int a = 0; a < 3; ++a)
    for (int k = 0; k <= res.z; ++k)
      for (int j = 0; j <= res.y; ++j)
        for (int i = 0; i <= res.x; ++i) F.coef[size_t(a)][size_t(lay.index(i, j, k))] = w_of(j);
  for (int k = 0; k < res.z; ++k)
    for (int j = 0; j < res.y; ++j)
      for (int i = 0; i < res.x; ++i) {
        const int64_t c = lay.index(i, j, k);
        if (F.type[size_t(c)] != uint8_t(PoissonCell::Fluid)) { F.diag[size_t(c)] = 0; continue; }
        float d = 0;
        for (int a = 0; a < 3; ++a)
          for (int side = 0; side < 2; ++side) {
            const int64_t n = c + (side ? stride[a] : -stride[a]);
            if (F.type[size_t(n)] == uint8_t(PoissonCell::Neumann)) continue;
            const bool wall_ghost = a == 1 && side == 1 && j == res.y - 1;
            d += (wall_ghost ? 2.0f : 1.0f) * F.coef[size_t(a)][size_t(side ? n : c)];
          }
        F.diag[size_t(c)] = d;
      }
  mg.build();
  Pcg32 rng(5);
  std::vector<float> x(size_t(lay.count), 0.0f), y(size_t(lay.count), 0.0f);
  for (int k = 0; k < res.z; ++k)
    for (int j = 0; j < res.y; ++j)
      for (int i = 0; i < res.x; ++i) {
        const size_t c = size_t(lay.index(i, j, k));
        if (F.diag[c] == 0) continue;
        x[c] = rng.uniform(-1, 1);
        y[c] = rng.uniform(-1, 1);
      }
  std::vector<float> mx(size_t(lay.count)), my(size_t(lay.count));
  const float* z = mg.apply(x.data());
  std::copy(z, z + lay.count, mx.begin());
  z = mg.apply(y.data());
  std::copy(z, z + lay.count, my.begin());
  double mxy = 0, xmy = 0, xmx = 0, scale = 0;
  for (size_t c = 0; c < size_t(lay.count); ++c) {
    mxy += double(mx[c]) * y[c];
    xmy += double(x[c]) * my[c];
    xmx += double(mx[c]) * x[c];
    scale += std::abs(double(mx[c]) * y[c]);
  }
  EXPECT_NEAR(mxy, xmy, 2e-5 * scale);
  EXPECT_GT(xmx, 0.0);
}

}  // namespace
}  // namespace bubbles
