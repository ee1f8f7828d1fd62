// Implicit variable viscosity (stress form, Jacobi-preconditioned CG): the operator is the
// gradient of the discrete dissipation (V2), symmetric and positive; rigid motions carry
// no stress; divergence-free modes decay by their discrete factor; two-layer Poiseuille.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <ostream>
#include <vector>
#include "sim/core/error.h"
#include "sim/core/rng.h"
#include "sim/grid/viscosity.h"

namespace bubbles {

// gtest prints parameters with this (found by argument-dependent lookup).
void PrintTo(const Vec3i& v, std::ostream* os) { *os << v.x << "x" << v.y << "x" << v.z; }

namespace {

constexpr double kPi = std::numbers::pi;

GridDesc make_grid(Vec3i res, float dx) {
  GridDesc g;
  g.res = res;
  g.dx = dx;
  return g;
}

SolidBoundary make_walls(std::array<WallType, 6> walls) {
  SolidBoundary s;
  s.walls = walls;
  return s;
}

bool unknown(const GridDesc& g, const SolidBoundary& s, int a, Vec3i f) {
  return g.res[a] > 1 && !s.face_blocked(g, a, f.x, f.y, f.z);
}

template <class F>
void for_faces(const GridDesc& g, F&& f) {
  for (int a = 0; a < 3; ++a) {
    const Vec3i fr = g.face_res(a);
    for (int k = 0; k < fr.z; ++k)
      for (int j = 0; j < fr.y; ++j)
        for (int i = 0; i < fr.x; ++i) f(a, Vec3i(i, j, k));
  }
}

float uniform(Pcg32& rng, float lo, float hi) { return lo + (hi - lo) * rng.uniform(); }

// Brute-force transcription of (V2): e = sum_cells mu_c sum_a D_aa^2 + sum_edges 2 w mu_e D_ab^2,
// straight from the header's boundary rules: blocked faces 0, ghost -u outside no-slip
// walls, edge weight 1/2 per no-slip wall and 0 per free-slip (Closed/Open) wall it lies on.
double dissipation(const GridDesc& g, const SolidBoundary& s, const Array3f& mu, const MacVelocity& u) {
  const Vec3i n = g.res;
  const double dx = g.dx;
  auto val = [&](int a, Vec3i f) { return unknown(g, s, a, f) ? double(u[a](f)) : 0.0; };
  auto no_slip = [&](int ax, int side) { return s.walls[size_t(wall_index(ax, side))] == WallType::NoSlip; };
  // Face of axis a at f, possibly one cell outside the domain along axis t.
  auto tangential = [&](int a, Vec3i f, int t) {
    if (f[t] < 0) { f[t] = 0; return (no_slip(t, 0) ? -1.0 : 1.0) * val(a, f); }
    if (f[t] >= n[t]) { f[t] = n[t] - 1; return (no_slip(t, 1) ? -1.0 : 1.0) * val(a, f); }
    return val(a, f);
  };
  double e = 0;
  for (int k = 0; k < n.z; ++k)
    for (int j = 0; j < n.y; ++j)
      for (int i = 0; i < n.x; ++i)
        for (int a = 0; a < 3; ++a) {
          const Vec3i c(i, j, k);
          const double d = (val(a, c + axis_offset(a)) - val(a, c)) / dx;
          e += double(mu(c)) * d * d;
        }
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b) {
      if (n[a] == 1 || n[b] == 1) continue;
      const Vec3i es = n + axis_offset(a) + axis_offset(b);
      for (int k = 0; k < es.z; ++k)
        for (int j = 0; j < es.y; ++j)
          for (int i = 0; i < es.x; ++i) {
            const Vec3i ed(i, j, k);
            double w = 1;
            for (int ax : {a, b}) {
              if (ed[ax] == 0) w *= no_slip(ax, 0) ? 0.5 : 0.0;
              if (ed[ax] == n[ax]) w *= no_slip(ax, 1) ? 0.5 : 0.0;
            }
            if (w == 0) continue;
            double m = 0;
            int cnt = 0;
            for (int da = 0; da < 2; ++da)
              for (int db = 0; db < 2; ++db) {
                Vec3i c = ed;
                c[a] -= da;
                c[b] -= db;
                if (c[a] < 0 || c[b] < 0 || c[a] >= n[a] || c[b] >= n[b]) continue;
                m += mu(c);
                ++cnt;
              }
            m /= cnt;
            const double d = (tangential(a, ed, b) - tangential(a, ed - axis_offset(b), b) + tangential(b, ed, a) -
                              tangential(b, ed - axis_offset(a), a)) /
                             (2 * dx);
            e += 2 * w * m * d * d;
          }
    }
  return e;
}

// <x, y> over the unknown faces.
double dot(const GridDesc& g, const SolidBoundary& s, const MacVelocity& x, const MacVelocity& y) {
  double d = 0;
  for_faces(g, [&](int a, Vec3i f) {
    if (unknown(g, s, a, f)) d += double(x[a](f)) * double(y[a](f));
  });
  return d;
}

// Random variable-viscosity, variable-density problem with an obstacle.
struct RandomProblem {
  GridDesc g;
  SolidBoundary solids;
  Array3f mu;
  MacVelocity rho, u, v;
  float dt = 0.5f;
};

RandomProblem random_problem(Vec3i res, std::array<WallType, 6> walls, uint64_t seed) {
  RandomProblem p;
  p.g = make_grid(res, 0.1f);
  p.solids = make_walls(walls);
  p.solids.solid.resize(res, 0);
  for (int j = 3; j < 6; ++j)
    for (int i = 4; i < 6; ++i) p.solids.solid(i, j, res.z / 2) = 1;  // a 2x3 obstacle
  Pcg32 rng(seed);
  p.mu.resize(res);
  for (size_t n = 0; n < p.mu.count(); ++n) p.mu[n] = uniform(rng, 0.2f, 2.0f);
  p.rho.resize(p.g);
  p.u.resize(p.g);
  p.v.resize(p.g);
  for_faces(p.g, [&](int a, Vec3i f) {
    p.rho[a](f) = uniform(rng, 1.0f, 3.0f);
    p.u[a](f) = uniform(rng, -1.0f, 1.0f);
    p.v[a](f) = uniform(rng, -1.0f, 1.0f);
  });
  return p;
}

struct OperatorCase {
  Vec3i res;
  std::array<WallType, 6> walls;
};
void PrintTo(const OperatorCase& c, std::ostream* os) { *os << c.res.x << "x" << c.res.y << "x" << c.res.z; }

constexpr WallType C = WallType::Closed, O = WallType::Open, N = WallType::NoSlip;

class ViscosityOperator : public ::testing::TestWithParam<OperatorCase> {};

// The stress part H u = A u - (rho/dt) u must be the exact gradient of (V2): for the
// quadratic e, u.Hu = 2 e(u) and v.Hu = (e(u+v) - e(u-v)) / 2. Both sides in double from
// float fields: agreement to 1e-6 of the energy scale (float rounding of A u, ~1e-7).
TEST_P(ViscosityOperator, IsTheGradientOfTheDissipation) {
  RandomProblem p = random_problem(GetParam().res, GetParam().walls, 7);
  ViscositySolver solver;
  MacVelocity au;
  solver.apply(p.g, p.solids, p.mu, p.rho, p.dt, p.u, au);
  MacVelocity hu = au, upv = p.u, umv = p.u;
  for_faces(p.g, [&](int a, Vec3i f) {
    hu[a](f) = float(double(au[a](f)) - double(p.rho[a](f)) / p.dt * double(p.u[a](f)));
    upv[a](f) += p.v[a](f);
    umv[a](f) -= p.v[a](f);
  });
  const double eu = dissipation(p.g, p.solids, p.mu, p.u), ev = dissipation(p.g, p.solids, p.mu, p.v);
  ASSERT_GT(eu, 0.0);
  EXPECT_NEAR(dot(p.g, p.solids, p.u, hu), 2 * eu, 1e-6 * eu);
  const double cross = 0.5 * (dissipation(p.g, p.solids, p.mu, upv) - dissipation(p.g, p.solids, p.mu, umv));
  EXPECT_NEAR(dot(p.g, p.solids, p.v, hu), cross, 1e-6 * (eu + ev));
  // Blocked faces of the output are 0.
  for_faces(p.g, [&](int a, Vec3i f) {
    if (!unknown(p.g, p.solids, a, f)) {
      ASSERT_EQ(au[a](f), 0.0f);
    }
  });
}

// <v, A u> = <u, A v> (relative to the Cauchy-Schwarz bound sqrt(<u,Au><v,Av>); float
// rounding of the outputs gives ~1e-7) and <u, A u> > <u, (rho/dt) u> > 0.
TEST_P(ViscosityOperator, IsSymmetricPositiveDefinite) {
  RandomProblem p = random_problem(GetParam().res, GetParam().walls, 11);
  ViscositySolver solver;
  MacVelocity au, av;
  solver.apply(p.g, p.solids, p.mu, p.rho, p.dt, p.u, au);
  solver.apply(p.g, p.solids, p.mu, p.rho, p.dt, p.v, av);
  const double uau = dot(p.g, p.solids, p.u, au), vav = dot(p.g, p.solids, p.v, av);
  EXPECT_NEAR(dot(p.g, p.solids, p.v, au), dot(p.g, p.solids, p.u, av), 1e-5 * std::sqrt(uau * vav));
  double mass = 0;
  for_faces(p.g, [&](int a, Vec3i f) {
    if (unknown(p.g, p.solids, a, f)) mass += double(p.rho[a](f)) / p.dt * double(p.u[a](f)) * p.u[a](f);
  });
  EXPECT_GT(uau, mass);
  EXPECT_GT(mass, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Walls, ViscosityOperator,
                         ::testing::Values(OperatorCase{{9, 8, 7}, {N, O, C, N, O, N}},
                                           OperatorCase{{8, 9, 6}, {O, N, N, O, C, C}},
                                           OperatorCase{{10, 9, 1}, {N, O, O, N, N, N}}));

// mu = 0: A = rho/dt exactly, so the solve returns u* bit for bit with no iteration.
TEST(ViscositySolve, ZeroViscosityLeavesVelocityUnchanged) {
  RandomProblem p = random_problem({9, 8, 7}, {N, O, C, N, O, N}, 3);
  p.mu.fill(0.0f);
  MacVelocity u = p.u;
  ViscositySolver solver;
  const ViscosityResult r = solver.solve(p.g, p.solids, p.mu, p.rho, p.dt, u);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.iterations, 0);
  for_faces(p.g, [&](int a, Vec3i f) {
    ASSERT_EQ(u[a](f), unknown(p.g, p.solids, a, f) ? p.u[a](f) : 0.0f) << a << " " << f.x << " " << f.y << " " << f.z;
  });
}

// A rigid motion U + Omega x (x - c) has D = 0: with Open walls (free slip, normal flow
// allowed) every stress vanishes, and with dx = 1/8 and small integer Omega every face
// value and difference is exact in float, so u comes back bit for bit for any mu.
TEST(ViscositySolve, RigidMotionHasNoViscousStress) {
  const GridDesc g = make_grid({8, 10, 6}, 0.125f);
  const SolidBoundary solids = make_walls({O, O, O, O, O, O});
  const Vec3f U(0.5f, -1.0f, 0.25f), omega(1.0f, -2.0f, 3.0f), c(0.5f, 0.625f, 0.375f);
  Pcg32 rng(5);
  Array3f mu(g.res);
  for (size_t n = 0; n < mu.count(); ++n) mu[n] = uniform(rng, 0.1f, 5.0f);
  MacVelocity rho(g), u(g);
  rho.fill(1.0f);
  for_faces(g, [&](int a, Vec3i f) {
    const Vec3f r = g.face_center(a, f.x, f.y, f.z) - c;
    const Vec3f w(omega.y * r.z - omega.z * r.y, omega.z * r.x - omega.x * r.z, omega.x * r.y - omega.y * r.x);
    u[a](f) = U[a] + w[a];
  });
  const MacVelocity u0 = u;
  ViscositySolver solver;
  const ViscosityResult r = solver.solve(g, solids, mu, rho, 1e-2f, u);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.iterations, 0);
  for_faces(g, [&](int a, Vec3i f) { ASSERT_EQ(u[a](f), u0[a](f)); });
}

// Uniform flow along x between free-slip (Closed) y and z walls, through Open x walls:
// zero strain, unchanged exactly.
TEST(ViscositySolve, UniformFlowAlongFreeSlipWallsIsUnchanged) {
  const GridDesc g = make_grid({10, 7, 6}, 0.1f);
  const SolidBoundary solids = make_walls({O, O, C, C, C, C});
  Pcg32 rng(9);
  Array3f mu(g.res);
  for (size_t n = 0; n < mu.count(); ++n) mu[n] = uniform(rng, 0.1f, 5.0f);
  MacVelocity rho(g), u(g);
  rho.fill(1.0f);
  u[0].fill(0.7f);
  ViscositySolver solver;
  const ViscosityResult r = solver.solve(g, solids, mu, rho, 1.0f, u);
  EXPECT_EQ(r.iterations, 0);
  for_faces(g, [&](int a, Vec3i f) { ASSERT_EQ(u[a](f), a == 0 ? 0.7f : 0.0f); });
}

// Divergence-free cellular mode u = curl(psi) g(z), psi = sin(pi x/Lx) sin(pi y/Ly) on the
// edges, g = sin(pi z/Lz) (or 1 in a slab), in a box with free-slip x and y walls and
// no-slip z walls. Its mirror images across the walls are exactly the ghost rules, and
// the stress operator is -mu (lap_h + grad_h div_h) with div_h u = 0, so the mode is an
// exact eigenvector: one step scales it by 1 / (1 + nu dt k_d^2), with
//   k_d^2 = (4 / dx^2) sum_{active a} sin^2(pi / (2 n_a)).
struct CellularMode {
  GridDesc g;
  SolidBoundary solids;
  MacVelocity u;
  double kd2 = 0;  // discrete wavenumber squared (1/m^2)
  double k2 = 0;   // continuous wavenumber squared (1/m^2)
};

CellularMode cellular_mode(Vec3i res) {
  CellularMode m;
  const float dx = 1.0f / float(res.x);
  m.g = make_grid(res, dx);
  m.solids = make_walls({C, C, C, C, N, N});
  m.u.resize(m.g);
  auto psi = [&](int i, int j) { return std::sin(kPi * i / res.x) * std::sin(kPi * j / res.y); };
  auto gz = [&](int k) { return res.z == 1 ? 1.0 : std::sin(kPi * (k + 0.5) / res.z); };
  for_faces(m.g, [&](int a, Vec3i f) {
    if (a == 0 && f.y < res.y) m.u[0](f) = float((psi(f.x, f.y + 1) - psi(f.x, f.y)) / dx * gz(f.z));
    if (a == 1 && f.x < res.x) m.u[1](f) = float(-(psi(f.x + 1, f.y) - psi(f.x, f.y)) / dx * gz(f.z));
  });
  for (int a = 0; a < 3; ++a) {
    if (res[a] == 1) continue;
    const double s = std::sin(kPi / (2.0 * res[a]));
    m.kd2 += 4.0 / (double(dx) * dx) * s * s;
    const double k = kPi / (res[a] * double(dx));
    m.k2 += k * k;
  }
  return m;
}

class CellularModeDecay : public ::testing::TestWithParam<Vec3i> {};

// One implicit step against the exact discrete factor. Solver tolerance 1e-7 on the
// residual bounds the error of u by ~1e-7 |u| (A >= rho/dt); float fields add ~1e-7.
TEST_P(CellularModeDecay, OneStepMatchesDiscreteFactor) {
  CellularMode m = cellular_mode(GetParam());
  const float mu_value = 0.01f, rho_value = 2.0f;
  const float dt = 0.5f * rho_value / mu_value * m.g.dx * m.g.dx;  // nu dt / dx^2 = 0.5
  Array3f mu(m.g.res, mu_value);
  MacVelocity rho(m.g);
  rho.fill(rho_value);
  MacVelocity u = m.u;
  ViscositySolver solver;
  ViscositySettings s;
  s.tolerance = 1e-6f;
  const ViscosityResult r = solver.solve(m.g, m.solids, mu, rho, dt, u, s);
  ASSERT_TRUE(r.converged) << r.residual;
  const double factor = 1.0 / (1.0 + double(mu_value) / rho_value * dt * m.kd2);
  double umax = 0, err = 0;
  for_faces(m.g, [&](int a, Vec3i f) {
    umax = std::max(umax, std::abs(double(m.u[a](f))));
    err = std::max(err, std::abs(double(u[a](f)) - factor * m.u[a](f)));
  });
  EXPECT_LT(err, 1e-5 * umax) << "factor " << factor << " iterations " << r.iterations;
}

INSTANTIATE_TEST_SUITE_P(Grids, CellularModeDecay, ::testing::Values(Vec3i(16, 12, 1), Vec3i(12, 10, 8)));

// Many steps to nu k^2 T = 0.5 with nu dt = dx^2 / 4: the amplitude against
// exp(-nu k^2 T). Space (k_d^2 - k^2) and time (backward Euler) errors are both O(dx^2),
// so the error must drop ~4x per grid doubling (asserted within [3.5, 4.5]).
double decay_error(int n) {
  CellularMode m = cellular_mode({n, n, 1});
  const double nu = 1.0;
  const double dx = m.g.dx;
  const double t_end = 0.5 / (nu * m.k2);
  const int steps = int(std::lround(t_end / (0.25 * dx * dx / nu)));
  const float dt = float(t_end / steps);
  Array3f mu(m.g.res, float(nu));
  MacVelocity rho(m.g);
  rho.fill(1.0f);
  MacVelocity u = m.u;
  ViscositySolver solver;
  ViscositySettings s;
  s.tolerance = 1e-6f;
  for (int step = 0; step < steps; ++step) EXPECT_TRUE(solver.solve(m.g, m.solids, mu, rho, dt, u, s).converged);
  const double amplitude = dot(m.g, m.solids, u, m.u) / dot(m.g, m.solids, m.u, m.u);
  // The discrete product must hold too (accumulated solver error <= steps * ~1e-7).
  const double discrete = std::pow(1.0 + nu * dt * m.kd2, -steps);
  EXPECT_NEAR(amplitude, discrete, 1e-7 * steps + 1e-6) << n;
  return std::abs(amplitude - std::exp(-nu * m.k2 * double(dt) * steps));
}

TEST(ViscositySolve, ModeDecayConvergesSecondOrder) {
  const double e16 = decay_error(16), e32 = decay_error(32), e64 = decay_error(64);
  EXPECT_GT(e16 / e32, 3.5) << e16 << " " << e32 << " " << e64;
  EXPECT_LT(e16 / e32, 4.5) << e16 << " " << e32 << " " << e64;
  EXPECT_GT(e32 / e64, 3.5) << e16 << " " << e32 << " " << e64;
  EXPECT_LT(e32 / e64, 4.5) << e16 << " " << e32 << " " << e64;
}

// Steady two-layer Poiseuille flow u_x(y), driven by a body force g along x, between
// no-slip y walls, viscosity mu_bottom for y < h and mu_top above (smeared by
// cell_viscosity). Exact: the shear stress mu u' = -rho g (y - y0) is continuous, so
//   u(y) = -rho g int_0^y (s - y0) / mu(s) ds,  y0 = int_0^1 s/mu ds / int_0^1 1/mu ds,
// piecewise parabolic with a kink at h. x walls are Open (zero shear): their disturbance
// decays over ~1 channel width, so the middle column of a 4:1 channel is compared.
// Returns max |u - u_exact| / max u_exact over that column.
double poiseuille_error(int n, int* iterations) {
  const GridDesc g = make_grid({4 * n, n, 1}, 1.0f / float(n));
  const SolidBoundary solids = make_walls({O, O, N, N, C, C});
  const double h = 0.4 + 0.25 / n, mu_bottom = 4.0, mu_top = 1.0, rho_value = 1.0, force = 1.0;
  Array3f phi(g.res);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < 4 * n; ++i) phi(i, j, 0) = g.cell_center(i, j, 0).y - float(h);
  Array3f mu;
  cell_viscosity(g, phi, float(mu_bottom), float(mu_top), mu);
  MacVelocity rho(g), u(g);
  rho.fill(float(rho_value));
  // nu dt >= 1e4 L^2: each step leaves < 1e-4 of the transient, two reach the steady state.
  const float dt = float(4e4 * rho_value / mu_bottom);
  ViscositySolver solver;
  ViscositySettings s;
  s.tolerance = 1e-6f;
  s.max_iterations = 5000;  // Jacobi CG near the steady limit needs O(n) iterations
  *iterations = 0;
  for (int step = 0; step < 2; ++step) {
    for (size_t q = 0; q < u[0].count(); ++q) u[0][q] += dt * float(force);
    const ViscosityResult r = solver.solve(g, solids, mu, rho, dt, u, s);
    EXPECT_TRUE(r.converged) << step << " " << r.residual;
    *iterations = std::max(*iterations, r.iterations);
  }
  const double y0 = (h * h / (2 * mu_bottom) + (1 - h * h) / (2 * mu_top)) / (h / mu_bottom + (1 - h) / mu_top);
  auto exact = [&](double y) {
    const double yb = std::min(y, h);
    double v = -(yb * yb / 2 - y0 * yb) / mu_bottom;
    if (y > h) v -= ((y * y - h * h) / 2 - y0 * (y - h)) / mu_top;
    return rho_value * force * v;
  };
  double err = 0, umax = 0;
  for (int j = 0; j < n; ++j) {
    const double ue = exact((j + 0.5) / n);
    umax = std::max(umax, ue);
    err = std::max(err, std::abs(double(u[0](2 * n, j, 0)) - ue));
  }
  return err / umax;
}

TEST(ViscositySolve, TwoLayerPoiseuilleMatchesAnalyticProfile) {
  int it32 = 0, it64 = 0;
  const double e32 = poiseuille_error(32, &it32), e64 = poiseuille_error(64, &it64);
  // Smearing mu over 2 eps = 3 cells shifts int 1/mu by O(eps / L): first order, measured
  // 2.7% (n = 32) and 1.4% (n = 64).
  EXPECT_LT(e32, 0.04) << it32;
  EXPECT_LT(e64, 0.6 * e32) << e32 << " " << e64 << " " << it64;
}

// A converged solve meets its criterion on the true residual, recomputed here with the
// public operator: ||rho u*/dt - A u||_inf <= tol ||rho u*/dt||_inf (plus the float
// rounding of the returned u, ~1e-7 relative to the A u terms). A capped solve says so.
TEST(ViscositySolve, ReportsConvergenceOnTheTrueResidual) {
  RandomProblem p = random_problem({12, 10, 9}, {N, O, C, N, O, N}, 21);
  ViscositySolver solver;
  ViscositySettings s;
  s.tolerance = 1e-5f;
  MacVelocity u = p.u;
  const ViscosityResult r = solver.solve(p.g, p.solids, p.mu, p.rho, p.dt, u, s);
  ASSERT_TRUE(r.converged);
  EXPECT_GT(r.iterations, 5);
  EXPECT_LE(r.residual, 1e-5);
  MacVelocity au;
  solver.apply(p.g, p.solids, p.mu, p.rho, p.dt, u, au);
  double bmax = 0, rmax = 0, amax = 0;
  for_faces(p.g, [&](int a, Vec3i f) {
    if (!unknown(p.g, p.solids, a, f)) return;
    const double b = double(p.rho[a](f)) / p.dt * p.u[a](f);
    bmax = std::max(bmax, std::abs(b));
    rmax = std::max(rmax, std::abs(b - au[a](f)));
    amax = std::max(amax, std::abs(double(au[a](f))));
  });
  EXPECT_LE(rmax, 1e-5 * bmax + 1e-6 * amax);

  s.max_iterations = 3;
  MacVelocity capped = p.u;
  const ViscosityResult c = solver.solve(p.g, p.solids, p.mu, p.rho, p.dt, capped, s);
  EXPECT_FALSE(c.converged);
  EXPECT_EQ(c.iterations, 3);
  EXPECT_GT(c.residual, 1e-5);
}

// The documented NaN result: a NumericalError, whether the NaN is in u*, mu or rho.
TEST(ViscositySolve, NonFiniteInputThrowsNumericalError) {
  ViscositySolver solver;
  {
    RandomProblem p = random_problem({9, 8, 7}, {N, O, C, N, O, N}, 4);
    p.u[1](3, 2, 1) = std::numeric_limits<float>::quiet_NaN();
    EXPECT_THROW(solver.solve(p.g, p.solids, p.mu, p.rho, p.dt, p.u), NumericalError);
  }
  {
    RandomProblem p = random_problem({9, 8, 7}, {N, O, C, N, O, N}, 4);
    p.mu(2, 6, 5) = std::numeric_limits<float>::quiet_NaN();
    EXPECT_THROW(solver.solve(p.g, p.solids, p.mu, p.rho, p.dt, p.u), NumericalError);
  }
  {
    RandomProblem p = random_problem({9, 8, 7}, {N, O, C, N, O, N}, 4);
    p.rho[0](5, 1, 2) = std::numeric_limits<float>::infinity();
    EXPECT_THROW(solver.solve(p.g, p.solids, p.mu, p.rho, p.dt, p.u), NumericalError);
  }
}

// Deterministic reductions: one thread and all threads give the same bits and iterations.
TEST(ViscositySolve, ResultIsIndependentOfThreadCount) {
  RandomProblem p = random_problem({16, 14, 12}, {N, O, C, N, O, N}, 8);
  MacVelocity u1 = p.u, un = p.u;
  ViscosityResult r1, rn;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    r1 = ViscositySolver().solve(p.g, p.solids, p.mu, p.rho, p.dt, u1);
  }
  rn = ViscositySolver().solve(p.g, p.solids, p.mu, p.rho, p.dt, un);
  EXPECT_EQ(r1.iterations, rn.iterations);
  EXPECT_EQ(r1.residual, rn.residual);
  for_faces(p.g, [&](int a, Vec3i f) { ASSERT_EQ(u1[a](f), un[a](f)); });
}

// Reusing a solver at the same resolution gives the same answer as a fresh one.
TEST(ViscositySolve, ReusedSolverMatchesFreshSolver) {
  RandomProblem p = random_problem({10, 9, 8}, {N, O, C, N, O, N}, 12);
  RandomProblem q = random_problem({10, 9, 8}, {O, N, N, O, C, C}, 13);
  ViscositySolver reused;
  MacVelocity uq = q.u, up = p.u, fresh = p.u;
  reused.solve(q.g, q.solids, q.mu, q.rho, q.dt, uq);
  reused.solve(p.g, p.solids, p.mu, p.rho, p.dt, up);
  ViscositySolver().solve(p.g, p.solids, p.mu, p.rho, p.dt, fresh);
  for_faces(p.g, [&](int a, Vec3i f) { ASSERT_EQ(up[a](f), fresh[a](f)); });
}

// cell_viscosity: mu_l where phi <= -eps, mu_g where phi >= eps (eps = 1.5 dx), the mean on
// the interface, and 1 - H_eps(phi) (level_set.h) in between.
TEST(CellViscosity, BlendsPhasesWithTheSmearedHeaviside) {
  const GridDesc g = make_grid({8, 1, 1}, 0.1f);
  Array3f phi(g.res);
  const float eps = 0.15f;
  const float values[8] = {-1.0f, -eps, -0.5f * eps, 0.0f, 0.5f * eps, eps, 1.0f, 0.3f * eps};
  for (int i = 0; i < 8; ++i) phi(i, 0, 0) = values[i];
  Array3f mu;
  const float mu_l = 1e-3f, mu_g = 1.8e-5f;
  cell_viscosity(g, phi, mu_l, mu_g, mu);
  ASSERT_EQ(mu.size(), g.res);
  EXPECT_EQ(mu(0, 0, 0), mu_l);
  EXPECT_FLOAT_EQ(mu(1, 0, 0), mu_l);
  EXPECT_FLOAT_EQ(mu(3, 0, 0), 0.5f * (mu_l + mu_g));
  EXPECT_FLOAT_EQ(mu(5, 0, 0), mu_g);
  EXPECT_EQ(mu(6, 0, 0), mu_g);
  for (int i : {2, 4, 7}) {
    const double t = values[i] / eps;
    const double h = 0.5 * (1 + t + std::sin(kPi * t) / kPi);
    EXPECT_NEAR(mu(i, 0, 0), mu_g + (mu_l - mu_g) * (1 - h), 1e-6 * mu_l) << i;
  }
  // Symmetric about the interface: mu(-phi) - mu_g = mu_l - mu(phi).
  EXPECT_NEAR(mu(2, 0, 0) - mu_g, mu_l - mu(4, 0, 0), 1e-6 * mu_l);
}

}  // namespace
}  // namespace bubbles
