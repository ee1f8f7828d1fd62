// The SPH bubble driver (Hong et al. 2008, §3.2-§4): momentum exchange with the grid,
// reactions applied once per grid step, terminal rise against the drag law, substep
// convergence, determinism, walls/obstacles, popping, the bubble cap and escaped particles.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>
#include "sim/core/rng.h"
#include "sim/sph/bubble_system.h"

namespace bubbles {
namespace {

GridDesc make_grid(Vec3i res, float dx) { return GridDesc{res, dx, Vec3f{}}; }

/// Impulse (N s) that external accelerations a represent over dt: sum_f a_f rho dx^3 dt.
std::array<double, 3> grid_impulse(const GridDesc& g, const MacVelocity& a, float dt, float rho) {
  std::array<double, 3> s{};
  for (int c = 0; c < 3; ++c) {
    double t = 0.0;
    for (size_t n = 0; n < a[c].count(); ++n) t += double(a[c].data()[n]);
    s[size_t(c)] = t * double(rho) * double(g.cell_volume()) * double(dt);
  }
  return s;
}

double norm3(const std::array<double, 3>& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

BubbleSystemSettings no_gravity_settings() {
  BubbleSystemSettings s;
  s.preset.fluid.gravity = Vec3f{};
  s.preset.buoyancy_on = false;
  return s;
}

/// A random cloud of n bubbles in the box [lo, hi] with speeds up to vmax.
void add_cloud(BubbleSystem& b, Pcg32& rng, int n, Vec3f lo, Vec3f hi, float r_lo, float r_hi, float vmax) {
  for (int i = 0; i < n; ++i) {
    const Vec3f x{rng.uniform(lo.x, hi.x), rng.uniform(lo.y, hi.y), rng.uniform(lo.z, hi.z)};
    const Vec3f v{rng.uniform(-vmax, vmax), rng.uniform(-vmax, vmax), rng.uniform(-vmax, vmax)};
    b.add_bubble(x, v, rng.uniform(r_lo, r_hi));
  }
}

// Gravity and buoyancy off, drag + pressure on, bubbles moving through still water far
// from the walls: the bubbles' momentum change plus the impulse handed to the grid is the
// sum of the non-exchanged forces (pressure pairs, antisymmetric) -> 0. Tolerance 1e-6 of
// the initial momentum: the pair forces cancel to float rounding (~1e-7 of each force).
TEST(BubbleSystem, ExchangeConservesMomentumWithStillWater) {
  const GridDesc g = make_grid({16, 16, 16}, 4e-3f);
  const SolidBoundary solid;
  const MacVelocity u(g);
  const Array3f phi;
  BubbleSystemSettings s = no_gravity_settings();
  s.sph.pressure_k = 50.0f;
  BubbleSystem b(s);
  Pcg32 rng(3);
  add_cloud(b, rng, 200, Vec3f(0.024f), Vec3f(0.040f), 4e-4f, 1e-3f, 0.1f);
  const auto p0 = b.momentum();
  std::array<double, 3> handed{};
  const float dt = 0.01f, rho = 998.0f;
  int substeps = 0;
  for (int step = 0; step < 5; ++step) {
    MacVelocity a(g);
    const BubbleStepStats st = b.advance(g, solid, u, phi, dt, a, rho);
    substeps += st.substeps;
    const auto gi = grid_impulse(g, a, dt, rho);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(gi[size_t(c)], st.impulse_to_grid[size_t(c)], 1e-6 * norm3(p0));
      handed[size_t(c)] += gi[size_t(c)];
    }
  }
  const auto p1 = b.momentum();
  std::array<double, 3> residual{};
  for (int c = 0; c < 3; ++c) residual[size_t(c)] = p1[size_t(c)] - p0[size_t(c)] + handed[size_t(c)];
  std::printf("exchange: |P0| = %.3e, |P1| = %.3e, |handed| = %.3e, residual/|P0| = %.2e (%d substeps)\n",
              norm3(p0), norm3(p1), norm3(handed), norm3(residual) / norm3(p0), substeps);
  EXPECT_GT(norm3(handed), 0.5 * norm3(p0));  // drag really moved momentum to the water
  EXPECT_LT(norm3(residual), 1e-6 * norm3(p0));
}

// One advance() with 1, 16 and 64 substeps hands the grid the same impulse up to the
// substep discretisation error (the reactions are accumulated, applied once): applied
// per substep it would be ~16x or ~64x larger.
TEST(BubbleSystem, ReactionsAppliedOncePerAdvanceWhateverTheSubstepCount) {
  const GridDesc g = make_grid({16, 16, 16}, 4e-3f);
  const SolidBoundary solid;
  const MacVelocity u(g);
  const Array3f phi;
  std::vector<double> impulse;
  for (int n : {1, 16, 64}) {
    BubbleSystemSettings s = no_gravity_settings();
    s.cfl = 1e6f;  // substeps set by min_substeps alone
    s.min_substeps = n;
    s.max_substeps = 64;
    s.sph.pressure_on = false;
    BubbleSystem b(s);
    Pcg32 rng(5);
    add_cloud(b, rng, 50, Vec3f(0.024f), Vec3f(0.040f), 8e-4f, 1e-3f, 0.2f);
    const auto p0 = b.momentum();
    MacVelocity a(g);
    const BubbleStepStats st = b.advance(g, solid, u, phi, 0.01f, a, 998.0f);
    EXPECT_EQ(st.substeps, n);
    const auto gi = grid_impulse(g, a, 0.01f, 998.0f);
    const auto p1 = b.momentum();
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(gi[size_t(c)], p0[size_t(c)] - p1[size_t(c)], 1e-6 * norm3(p0));
    impulse.push_back(norm3(gi));
    std::printf("substeps %2d: |impulse to grid| = %.6e N s (|P0| = %.6e)\n", n, norm3(gi), norm3(p0));
  }
  // First-order substepping: 16 substeps is already within a few % of 64.
  EXPECT_LT(std::abs(impulse[1] - impulse[2]), 0.05 * impulse[2]);
  EXPECT_LT(std::abs(impulse[0] - impulse[2]), 0.5 * impulse[2]);
  EXPECT_LT(std::abs(impulse[1] - impulse[2]), std::abs(impulse[0] - impulse[2]));
}

/// Rise of one bubble of radius r from rest in still water for t_end, returns v_y.
float rise_speed(float r, float dt_grid, int steps, int min_substeps, float cfl = 0.5f, int max_substeps = 64) {
  const GridDesc g = make_grid({8, 64, 8}, 5e-3f);
  const SolidBoundary solid;
  const MacVelocity u(g);
  const Array3f phi;
  BubbleSystemSettings s;
  s.cfl = cfl;
  s.min_substeps = min_substeps;
  s.max_substeps = max_substeps;
  BubbleSystem b(s);
  b.add_bubble({0.02f, 0.02f, 0.02f}, Vec3f{}, r);
  for (int i = 0; i < steps; ++i) {
    MacVelocity a(g);
    const MacVelocity u_copy = u;  // no grid feedback
    b.advance(g, solid, u_copy, phi, dt_grid, a, 998.0f);
  }
  EXPECT_LT(b.particles().y[0], 0.3f);  // still in the water column, not at the lid
  return b.particles().vy[0];
}

// A single bubble with volume buoyancy and Tomiyama drag rises at terminal_velocity(d)
// of the preset (the semi-implicit fixed point is the exact force balance); 0.5 s is
// > 50 drag relaxation times (docs/bubbles.md: 6.4 ms at 3 mm). Tolerance 2 %.
TEST(BubbleSystem, SingleBubbleApproachesTerminalVelocity) {
  for (float d : {1e-3f, 2e-3f, 4e-3f}) {
    const double ut = terminal_velocity(d, BubblePreset::physical());
    const float v = rise_speed(0.5f * d, 0.01f, 50, 1);
    std::printf("d = %.0f mm: v = %.5f m/s, terminal_velocity = %.5f m/s, rel err %.2e\n", d * 1e3, v, ut,
                std::abs(v - ut) / ut);
    EXPECT_NEAR(v, ut, 0.02 * ut);
  }
}

// Early-time rise speed (t = 4 ms, d = 3 mm, before terminal) converges as the substep
// count grows: errors against a 4096-substep reference halve per doubling (first order;
// measured ratios 1.48, 1.78, 1.90, 1.96 from 8 to 128; asserted: decreasing, and > 1.7
// from 16 on). Below 8 substeps two error terms of opposite sign (the explicit
// first substep from rest, where the linearised drag is 0, and the implicit drag) cancel
// near 4 substeps, so the asymptotic range starts at ~16.
TEST(BubbleSystem, RiseSpeedConvergesAsSubstepsIncrease) {
  const float ref = rise_speed(1.5e-3f, 4e-3f, 1, 4096, 1e6f, 4096);
  double prev = 1e30;
  for (int n : {8, 16, 32, 64, 128}) {
    const double sv = double(rise_speed(1.5e-3f, 4e-3f, 1, n, 1e6f, 4096)) - ref;
    const double err = std::abs(sv);
    std::printf("substeps %2d: v - v_ref = %.3e m/s (v_ref = %.5f)\n", n, sv, ref);
    EXPECT_LT(err, prev);
    if (n > 16) {
      EXPECT_LT(err, prev / 1.7);
    }
    prev = err;
  }
}

/// A busy scene (emitter, pressure, cohesion, vorticity, lift, disturbance, a shear flow).
std::vector<float> busy_run(uint64_t seed, int threads) {
  tbb::global_control ctl(tbb::global_control::max_allowed_parallelism, size_t(threads));
  const GridDesc g = make_grid({16, 16, 16}, 4e-3f);
  const SolidBoundary solid;
  MacVelocity u(g);
  Pcg32 rng(77);
  for (int c = 0; c < 3; ++c)
    for (size_t n = 0; n < u[c].count(); ++n) u[c].data()[n] = rng.uniform(-0.05f, 0.05f);
  const Array3f phi;
  BubbleSystemSettings s;
  s.seed = seed;
  s.sph.cohesion_on = true;
  s.sph.cohesion_k = 1e-9f;
  s.sph.vorticity_on = true;
  s.sph.vorticity_eps = 1e-8f;
  s.preset.disturbance_on = true;
  s.emitters.push_back({Vec3f(0.01f, 0.004f, 0.01f), Vec3f(0.054f, 0.01f, 0.054f), 60000.0f, 3e-4f, 1e-3f, Vec3f{}});
  BubbleSystem b(s);
  std::vector<float> out;
  for (int step = 0; step < 4; ++step) {
    MacVelocity a(g);
    b.advance(g, solid, u, phi, 5e-3f, a, 998.0f);
    for (int c = 0; c < 3; ++c) out.insert(out.end(), a[c].data(), a[c].data() + a[c].count());
  }
  const BubbleParticles& p = b.particles();
  for (const auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.radius}) out.insert(out.end(), v->begin(), v->end());
  return out;
}

bool bitwise_equal(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

TEST(BubbleSystem, SameSeedSameOutputForAnyThreadCount) {
  const auto a = busy_run(9, 2), b = busy_run(9, 2), c = busy_run(9, 1), d = busy_run(10, 2);
  EXPECT_GT(a.size(), size_t(3 * 17 * 16 * 16 * 4 + 7 * 600));  // ~1200 bubbles emitted
  EXPECT_TRUE(bitwise_equal(a, b));
  EXPECT_TRUE(bitwise_equal(a, c));
  EXPECT_FALSE(bitwise_equal(a, d));
}

// Clouds in every corner and against an obstacle block, fast, with a grid step far above
// the CFL limit (max_substeps = 2): every bubble ends inside the domain and outside the
// obstacle cells, nothing is NaN.
TEST(BubbleSystem, BubblesStayInsideDomainAndOutOfObstacles) {
  const GridDesc g = make_grid({16, 16, 16}, 1e-2f);
  SolidBoundary solid;
  solid.solid.resize(g.res, 0);
  for (int k = 6; k < 10; ++k)
    for (int j = 6; j < 10; ++j)
      for (int i = 6; i < 10; ++i) solid.solid(i, j, k) = 1;
  const MacVelocity u(g);
  const Array3f phi;
  BubbleSystemSettings s;
  s.max_substeps = 2;
  BubbleSystem b(s);
  Pcg32 rng(21);
  const float L = 0.16f;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3f c{(corner & 1) ? L - 0.01f : 0.0f, (corner & 2) ? L - 0.01f : 0.0f, (corner & 4) ? L - 0.01f : 0.0f};
    add_cloud(b, rng, 50, c, c + Vec3f(0.01f), 3e-3f, 8e-3f, 5.0f);
  }
  add_cloud(b, rng, 100, Vec3f(0.05f), Vec3f(0.06f), 3e-3f, 8e-3f, 5.0f);  // faces of the block
  b.add_bubble(Vec3f(0.08f), Vec3f{}, 5e-3f);                               // inside the block
  size_t removed = 0;
  for (int step = 0; step < 10; ++step) {
    MacVelocity a(g);
    const BubbleStepStats st = b.advance(g, solid, u, phi, 0.1f, a, 998.0f);
    removed += st.removed_in_solid;
    const BubbleParticles& p = b.particles();
    for (size_t n = 0; n < p.size(); ++n) {
      const Vec3f x = p.position(n);
      for (int c = 0; c < 3; ++c) {
        ASSERT_TRUE(x[c] >= 0.0f && x[c] <= L) << "bubble " << n << " axis " << c << " at " << x[c];
        ASSERT_TRUE(std::isfinite(p.velocity(n)[c]));
      }
      const int i = int(x.x / g.dx), j = int(x.y / g.dx), k = int(x.z / g.dx);
      ASSERT_FALSE(solid.cell_solid(std::min(i, 15), std::min(j, 15), std::min(k, 15))) << "bubble " << n;
    }
  }
  EXPECT_EQ(removed, 1u);
  EXPECT_EQ(b.particles().size(), 500u);
}

// A bubble whose centre is in air (phi > 0) pops on the first substep; with drag, lift
// and buoyancy off the water receives exactly its momentum m_eff v. A bubble in the water
// stays.
TEST(BubbleSystem, PoppingRemovesBubblesInAirAndHandsTheirMomentumToTheWater) {
  const GridDesc g = make_grid({16, 16, 16}, 4e-3f);
  const SolidBoundary solid;
  const MacVelocity u(g);
  Array3f phi(g.res, 0.0f);
  for (int k = 0; k < 16; ++k)
    for (int j = 0; j < 16; ++j)
      for (int i = 0; i < 16; ++i) phi(i, j, k) = g.cell_center(i, j, k).y - 0.032f;  // water below y = 0.032
  BubbleSystemSettings s = no_gravity_settings();
  s.preset.drag_on = false;
  s.preset.lift_on = false;
  BubbleSystem b(s);
  const Vec3f v{0.1f, 0.2f, -0.05f};
  b.add_bubble({0.03f, 0.05f, 0.03f}, v, 1e-3f);       // in air
  b.add_bubble({0.03f, 0.01f, 0.03f}, Vec3f{}, 1e-3f);  // in water, at rest
  const float m = b.effective_mass_of(0);
  MacVelocity a(g);
  const BubbleStepStats st = b.advance(g, solid, u, phi, 0.01f, a, 998.0f);
  EXPECT_EQ(st.popped, 1u);
  ASSERT_EQ(b.particles().size(), 1u);
  EXPECT_LT(b.particles().y[0], 0.032f);
  const auto gi = grid_impulse(g, a, 0.01f, 998.0f);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(gi[size_t(c)], double(m) * v[c], 1e-6 * double(m) * length(v));
}

// Cap 100, emitter asking for 50 per step over 5 steps: never more than 100 live bubbles,
// the 150 extra are refused and counted.
TEST(BubbleSystem, CapRefusesAndCountsNewBubbles) {
  const GridDesc g = make_grid({16, 16, 16}, 4e-3f);
  const SolidBoundary solid;
  const MacVelocity u(g);
  const Array3f phi;
  BubbleSystemSettings s;
  s.max_bubbles = 100;
  s.emitters.push_back({Vec3f(0.01f, 0.004f, 0.01f), Vec3f(0.054f, 0.01f, 0.054f), 3200.0f, 3e-4f, 8e-4f, Vec3f{}});
  BubbleSystem b(s);
  size_t emitted = 0, refused = 0;
  for (int step = 0; step < 5; ++step) {
    MacVelocity a(g);
    const BubbleStepStats st = b.advance(g, solid, u, phi, 0.015625f, a, 998.0f);  // 50 bubbles exactly
    EXPECT_LE(b.particles().size(), 100u);
    emitted += st.emitted;
    refused += st.refused_cap;
  }
  EXPECT_EQ(emitted, 100u);
  EXPECT_EQ(refused, 150u);
  EXPECT_EQ(b.refused_total(), 150u);
  EXPECT_FALSE(b.add_bubble(Vec3f(0.03f), Vec3f{}, 1e-3f));
}

// Escaped air particles become bubbles with their radius (volume 4/3 pi r^3 kept); water
// particles are ignored.
TEST(BubbleSystem, EscapedAirParticlesBecomeBubblesOfTheSameVolume) {
  BubbleSystem b(BubbleSystemSettings{});
  const std::vector<EscapedParticle> esc{
      {{0.01f, 0.02f, 0.03f}, 4e-4f, +1}, {{0.02f, 0.02f, 0.03f}, 5e-4f, -1}, {{0.03f, 0.02f, 0.03f}, 6e-4f, +1}};
  EXPECT_EQ(b.add_escaped(esc), 2u);
  ASSERT_EQ(b.particles().size(), 2u);
  EXPECT_EQ(b.particles().radius[0], 4e-4f);
  EXPECT_EQ(b.particles().radius[1], 6e-4f);
  EXPECT_EQ(b.particles().x[1], 0.03f);
}

}  // namespace
}  // namespace bubbles
