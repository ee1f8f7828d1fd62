// Parity of the device viscosity solve (sim/vulkan/grid/device_viscosity.h) with
// ViscositySolver (sim/grid/viscosity.h) and its inputs (cell_viscosity,
// compute_face_densities), on lavapipe or any Vulkan device with shaderFloat64.
//
// Tolerances.
//  - Inputs (cell viscosity, face densities): the same float operations in the same order
//    with `precise`, the Heaviside's sine from a double series rounded to float (the CPU's
//    sinf is correctly rounded to within 1 ulp): 4 float ulp of the field's largest value.
//  - Operator: both sides form every strain and sum in double from the same float inputs
//    and round once to float; the CPU's interior fast path orders the double sum
//    differently, which moves the double result by ~1e-16 of the largest term and can
//    flip the final float rounding: 1 float ulp of the value (2^-23 relative) plus 1e-13
//    of the largest row term (cancellation of terms up to (rho/dt + 12 mu/dx^2) |u|).
//  - Solves: the device repeats the CPU's CG recurrences (float r, p, Ap; double x and
//    reductions); only the order of the double sums differs (alpha, beta move by ~1e-15
//    relative), so iterations agree within 1 (a rounding can move the last one across the
//    stopping test). Oracle 1: the device result meets the stopping rule on the CPU's
//    own operator, ||b - A u||_inf <= tol ||b||_inf plus the float rounding of the
//    returned u (1e-6 of ||A u||_inf, as the CPU test of this rule allows). Oracle 2: the
//    two answers differ by at most 1e-6 ||u*||_inf (16 float ulp): a flipped float
//    rounding of r or p perturbs x by about one ulp of b divided by the mass term rho/dt,
//    i.e. one ulp of u*, and a handful of such flips fit. On lavapipe the operator and
//    the solves come out bit for bit equal to the CPU's (observed, not asserted).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include <gtest/gtest.h>

#include "sim/core/error.h"
#include "sim/core/rng.h"
#include "sim/grid/two_phase.h"
#include "sim/grid/viscosity.h"
#include "sim/levelset/level_set.h"
#include "sim/vulkan/device_grid.h"
#include "sim/vulkan/grid/device_viscosity.h"
#include "tests/vulkan/vulkan_test_context.h"

namespace bubbles::gpu {
namespace {

constexpr WallType C = WallType::Closed, O = WallType::Open, N = WallType::NoSlip;

template <class F>
void for_faces(const GridDesc& g, F&& f) {
  for (int a = 0; a < 3; ++a) {
    const Vec3i fr = g.face_res(a);
    for (int k = 0; k < fr.z; ++k)
      for (int j = 0; j < fr.y; ++j)
        for (int i = 0; i < fr.x; ++i) f(a, Vec3i(i, j, k));
  }
}

bool unknown(const GridDesc& g, const SolidBoundary& s, int a, Vec3i f) {
  return g.res[a] > 1 && !s.face_blocked(g, a, f.x, f.y, f.z);
}

double max_abs(const GridDesc& g, const MacVelocity& u) {
  double m = 0;
  for_faces(g, [&](int a, Vec3i f) { m = std::max(m, std::abs(double(u[a](f)))); });
  return m;
}

/// One viscosity problem: grid, walls and obstacles, level set, face velocity u*, the
/// phases; mu and rho formed as Simulation::phase_viscosity forms them.
struct Problem {
  GridDesc g;
  SolidBoundary solids;
  Array3f phi, mu;
  MacVelocity rho, u;
  PhaseProperties m;
  float dt = 0.01f;
};

/// A tank of res cells (dx 1 cm) filled below `level` (m above the origin) with a
/// sloshing velocity plus noise; `two_phase`: air above with its own density and
/// viscosity, else a free surface (rho = liquid density everywhere, gas viscosity 0).
Problem tank(Vec3i res, std::array<WallType, 6> walls, float level, float mu_l, float mu_g, bool two_phase,
             uint64_t seed) {
  Problem p;
  p.g.res = res;
  p.g.dx = 0.01f;
  p.solids.walls = walls;
  p.solids.solid.resize(res, 0);
  p.m = PhaseProperties{1000.0f, two_phase ? 1.2f : 1000.0f, mu_l, two_phase ? mu_g : 0.0f};
  p.phi.resize(res);
  for (int k = 0; k < res.z; ++k)
    for (int j = 0; j < res.y; ++j)
      for (int i = 0; i < res.x; ++i) {
        const Vec3f c = p.g.cell_center(i, j, k);
        p.phi(i, j, k) = c.y - level - 0.01f * std::sin(40.0f * c.x);
      }
  Pcg32 rng(seed);
  p.u.resize(p.g);
  for_faces(p.g, [&](int a, Vec3i f) {
    const Vec3f x = p.g.face_center(a, f.x, f.y, f.z);
    const float base = a == 0 ? 0.3f * std::sin(30.0f * x.y) : (a == 1 ? 0.2f * std::cos(25.0f * x.x) : 0.1f);
    p.u[a](f) = base + rng.uniform(-0.05f, 0.05f);
  });
  cell_viscosity(p.g, p.phi, p.m.liquid_viscosity, p.m.gas_viscosity, p.mu);
  compute_face_densities(p.g, p.phi, p.m, p.rho);
  return p;
}

/// The device's copies of a problem's arrays.
struct OnDevice {
  DeviceSolids solids;
  DeviceField phi, mu;
  DeviceMac rho, u;
  OnDevice(Context& ctx, const Problem& p)
      : solids(ctx, p.g, p.solids), phi(ctx, p.g.res), mu(ctx, p.g.res), rho(ctx, p.g), u(ctx, p.g) {
    phi.upload(p.phi);
    mu.upload(p.mu);
    rho.upload(p.rho);
    u.upload(p.u);
  }
};

/// Solves p on both backends and checks the properties of the header comment.
void expect_solve_parity(Context& ctx, const Problem& p, const ViscositySettings& vs) {
  ViscositySolver cpu;
  MacVelocity u_cpu = p.u;
  const ViscosityResult rc = cpu.solve(p.g, p.solids, p.mu, p.rho, p.dt, u_cpu, vs);

  OnDevice d(ctx, p);
  DeviceViscositySolver dev(ctx, p.g);
  Stream s(ctx);
  const ViscosityResult rd = dev.solve(s, d.solids, d.mu, d.rho, p.dt, d.u, vs);
  s.submit();
  MacVelocity u_dev;
  u_dev.resize(p.g);
  d.u.download(u_dev);

  ASSERT_TRUE(rc.converged);
  EXPECT_TRUE(rd.converged);
  EXPECT_GT(rc.iterations, 3);  // the scene really exercises the CG
  EXPECT_LE(std::abs(rd.iterations - rc.iterations), 1) << "cpu " << rc.iterations << " device " << rd.iterations;
  EXPECT_LE(rd.residual, double(vs.tolerance));

  // Oracle 1: the stopping rule on the CPU's operator.
  MacVelocity au;
  cpu.apply(p.g, p.solids, p.mu, p.rho, p.dt, u_dev, au);
  double bmax = 0, rmax = 0, amax = 0, dmax = 0;
  for_faces(p.g, [&](int a, Vec3i f) {
    if (!unknown(p.g, p.solids, a, f)) {
      EXPECT_EQ(u_dev[a](f), 0.0f) << "blocked face a=" << a;
      return;
    }
    const double b = double(float(double(p.rho[a](f)) / double(p.dt) * double(p.u[a](f))));
    bmax = std::max(bmax, std::abs(b));
    rmax = std::max(rmax, std::abs(b - double(au[a](f))));
    amax = std::max(amax, std::abs(double(au[a](f))));
    dmax = std::max(dmax, std::abs(double(u_dev[a](f)) - double(u_cpu[a](f))));
  });
  EXPECT_LE(rmax, double(vs.tolerance) * bmax + 1e-6 * amax);
  // Oracle 2: the CPU's answer to 16 float ulp of ||u*||_inf (header comment).
  EXPECT_LE(dmax, 1e-6 * max_abs(p.g, p.u));
}

TEST(DeviceViscosity, CellViscosityAndFaceDensitiesMatchCpu) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  const Problem p = tank({20, 16, 6}, {C, C, C, O, C, C}, 0.08f, 0.5f, 1e-3f, true, 3);
  OnDevice d(*ctx, p);
  DeviceViscositySolver dev(*ctx, p.g);
  Stream s(*ctx);
  DeviceField mu(*ctx, p.g.res);
  DeviceMac rho(*ctx, p.g);
  dev.cell_viscosity(s, d.phi, p.m.liquid_viscosity, p.m.gas_viscosity, mu);
  dev.face_densities(s, d.phi, p.m, rho);
  s.submit();
  const Array3f mu_d = mu.read();
  const double mu_tol = 4 * 1.2e-7 * double(p.m.liquid_viscosity);
  for (size_t n = 0; n < p.mu.count(); ++n) ASSERT_NEAR(mu_d[n], p.mu[n], mu_tol) << "cell " << n;
  MacVelocity rho_d;
  rho.download(rho_d);
  const double rho_tol = 4 * 1.2e-7 * double(p.m.liquid_density);
  for_faces(p.g, [&](int a, Vec3i f) { ASSERT_NEAR(rho_d[a](f), p.rho[a](f), rho_tol) << "face a=" << a; });
}

// Random mu, rho and u with every wall type and an obstacle, on a 3-D grid and a slab.
TEST(DeviceViscosity, OperatorMatchesCpuApply) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  for (Vec3i res : {Vec3i(11, 9, 8), Vec3i(13, 10, 1)}) {
    Problem p;
    p.g.res = res;
    p.g.dx = 0.1f;
    p.dt = 0.5f;
    p.solids.walls = {N, O, C, N, O, N};
    p.solids.solid.resize(res, 0);
    for (int j = 3; j < 6; ++j)
      for (int i = 4; i < 6; ++i) p.solids.solid(i, j, res.z / 2) = 1;
    Pcg32 rng(17);
    p.mu.resize(res);
    for (size_t n = 0; n < p.mu.count(); ++n) p.mu[n] = rng.uniform(0.2f, 2.0f);
    p.rho.resize(p.g);
    p.u.resize(p.g);
    for_faces(p.g, [&](int a, Vec3i f) {
      p.rho[a](f) = rng.uniform(1.0f, 3.0f);
      p.u[a](f) = rng.uniform(-1.0f, 1.0f);
    });
    p.phi.resize(res, -1.0f);
    ViscositySolver cpu;
    MacVelocity out_cpu;
    cpu.apply(p.g, p.solids, p.mu, p.rho, p.dt, p.u, out_cpu);

    OnDevice d(*ctx, p);
    DeviceViscositySolver dev(*ctx, p.g);
    DeviceMac out(*ctx, p.g);
    Stream s(*ctx);
    dev.apply(s, d.solids, d.mu, d.rho, p.dt, d.u, out);
    s.submit();
    MacVelocity out_dev;
    out.download(out_dev);
    // Largest row term: (rho/dt + 12 mu/dx^2) |u| <= (3/0.5 + 12 * 2/0.01) * 1.
    const double term = 3.0 / 0.5 + 12.0 * 2.0 / 0.01;
    int compared = 0;
    for_faces(p.g, [&](int a, Vec3i f) {
      const double c = out_cpu[a](f), v = out_dev[a](f);
      if (!unknown(p.g, p.solids, a, f)) {
        ASSERT_EQ(v, 0.0) << "blocked face a=" << a;
        return;
      }
      ++compared;
      ASSERT_NEAR(v, c, 1.2e-7 * std::abs(c) + 1e-13 * term) << "a=" << a << " f=" << f.x << "," << f.y << "," << f.z;
    });
    EXPECT_GT(compared, 200);
  }
}

// (a) A free-surface tank with viscosity: water below a wavy surface, gas viscosity 0,
// uniform density (Simulation's single-phase inputs), open top. Condition: mu 0.5 Pa s,
// dt 0.01 s, dx 1 cm: 12 mu dt / (rho dx^2) = 0.6, so A/(rho/dt) lies in [1, 1.6].
TEST(DeviceViscosity, FreeSurfaceTankSolveMatchesCpu) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  Problem p = tank({40, 36, 24}, {C, C, C, O, C, C}, 0.2f, 0.5f, 0.0f, false, 5);  // > 256 partials
  ViscositySettings vs;
  vs.tolerance = 1e-6f;
  expect_solve_parity(*ctx, p, vs);
}

// (b) Two-phase water/air with a 1000:1 viscosity jump (and the ~830:1 density jump):
// mu_l 1 Pa s, mu_g 1e-3 Pa s. In the air the ratio 12 mu dt / (rho dx^2) is 1, in the
// water 1.2, so the Jacobi-scaled operator stays well conditioned on both sides.
TEST(DeviceViscosity, TwoPhaseViscosityJumpSolveMatchesCpu) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  Problem p = tank({20, 24, 6}, {C, C, C, C, O, O}, 0.1f, 1.0f, 1e-3f, true, 8);
  ViscositySettings vs;
  vs.tolerance = 1e-6f;
  expect_solve_parity(*ctx, p, vs);
}

// (c) An obstacle and no-slip walls (ghost -u, half-weight wall edges), open top.
TEST(DeviceViscosity, ObstacleAndNoSlipWallsSolveMatchesCpu) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  Problem p = tank({22, 18, 10}, {N, N, N, O, N, N}, 0.11f, 0.8f, 0.0f, false, 13);
  for (int k = 3; k < 7; ++k)
    for (int j = 2; j < 6; ++j)
      for (int i = 8; i < 13; ++i) p.solids.solid(i, j, k) = 1;
  ViscositySettings vs;
  vs.tolerance = 1e-6f;
  expect_solve_parity(*ctx, p, vs);
}

// (d) A slab (res.z == 1): no z unknowns and no shear along z, no-slip floor.
TEST(DeviceViscosity, SlabSolveMatchesCpu) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  Problem p = tank({30, 24, 1}, {C, C, N, O, C, C}, 0.12f, 0.6f, 0.0f, false, 31);
  ViscositySettings vs;
  vs.tolerance = 1e-6f;
  expect_solve_parity(*ctx, p, vs);
}

// A capped solve reports converged = false after exactly max_iterations, as the CPU does.
TEST(DeviceViscosity, CappedSolveReportsNotConverged) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  Problem p = tank({16, 14, 6}, {N, N, N, O, N, N}, 0.08f, 2.0f, 0.0f, false, 21);
  ViscositySettings vs;
  vs.tolerance = 1e-7f;
  vs.max_iterations = 3;
  ViscositySolver cpu;
  MacVelocity u_cpu = p.u;
  const ViscosityResult rc = cpu.solve(p.g, p.solids, p.mu, p.rho, p.dt, u_cpu, vs);
  OnDevice d(*ctx, p);
  DeviceViscositySolver dev(*ctx, p.g);
  Stream s(*ctx);
  const ViscosityResult rd = dev.solve(s, d.solids, d.mu, d.rho, p.dt, d.u, vs);
  s.submit();
  EXPECT_FALSE(rc.converged);
  EXPECT_FALSE(rd.converged);
  EXPECT_EQ(rd.iterations, 3);
  EXPECT_GT(rd.residual, 1e-7);
  // The same three CG steps: the residuals agree to the rounding of the double sums.
  EXPECT_NEAR(rd.residual, rc.residual, 1e-6 * rc.residual);
}

// A NaN in the viscosity reaches the system: NumericalError, and u is left as it was.
TEST(DeviceViscosity, NonFiniteInputThrowsNumericalError) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  Problem p = tank({12, 10, 6}, {C, C, C, O, C, C}, 0.05f, 0.5f, 0.0f, false, 2);
  p.mu(5, 2, 3) = std::numeric_limits<float>::quiet_NaN();
  OnDevice d(*ctx, p);
  DeviceViscositySolver dev(*ctx, p.g);
  Stream s(*ctx);
  EXPECT_THROW(dev.solve(s, d.solids, d.mu, d.rho, p.dt, d.u), NumericalError);
  s.submit();
  MacVelocity u;
  d.u.download(u);
  for_faces(p.g, [&](int a, Vec3i f) { ASSERT_EQ(u[a](f), p.u[a](f)); });
}

// Fixed reduction trees: two solves of one problem give the same bits and iterations.
TEST(DeviceViscosity, SolveIsDeterministic) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  const Problem p = tank({14, 12, 6}, {C, C, C, O, C, C}, 0.07f, 0.5f, 0.0f, false, 9);
  DeviceViscositySolver dev(*ctx, p.g);
  MacVelocity u[2];
  int it[2];
  for (int r = 0; r < 2; ++r) {
    OnDevice d(*ctx, p);
    Stream s(*ctx);
    it[r] = dev.solve(s, d.solids, d.mu, d.rho, p.dt, d.u).iterations;
    s.submit();
    d.u.download(u[r]);
  }
  EXPECT_EQ(it[0], it[1]);
  for_faces(p.g, [&](int a, Vec3i f) { ASSERT_EQ(u[0][a](f), u[1][a](f)); });
}

}  // namespace
}  // namespace bubbles::gpu
