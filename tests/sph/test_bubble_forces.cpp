// Per-bubble coupling forces (Hong et al. 2008, eqs. 5, 6, §4.3, §4.4): geometry of drag
// and lift, buoyancy, reproducible zero-mean disturbance, the drag law's limits (Stokes,
// Hadamard-Rybczynski, Mendelson), a one-bubble ODE rising from rest, and the terminal
// velocity against the published values of validation-data.md §5.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>
#include "sim/core/rng.h"
#include "sim/sph/bubble_forces.h"

namespace bubbles {
namespace {

constexpr double kPi = 3.14159265358979323846;

Vec3f random_vec(Pcg32& rng, float s) { return {rng.uniform(-s, s), rng.uniform(-s, s), rng.uniform(-s, s)}; }

TEST(BubbleForces, DragOpposesRelativeVelocityWithQuadraticMagnitude) {
  Pcg32 rng(7);
  for (int t = 0; t < 200; ++t) {
    const Vec3f dv = random_vec(rng, 0.5f);
    const float r = rng.uniform(1e-4f, 5e-3f), k = rng.uniform(10.0f, 2000.0f);
    const Vec3f f = drag_force(dv, r, k);
    const double dv2 = dot(dv, dv);
    const double expect = double(k) * r * r * dv2;  // k r^2 |dv|^2
    EXPECT_NEAR(length(f), expect, 1e-5 * expect);
    // Antiparallel: f . dv = -|f| |dv| up to float rounding (a few ulp).
    EXPECT_NEAR(dot(f, dv) / (length(f) * std::sqrt(dv2)), -1.0, 1e-5);
  }
  EXPECT_EQ(drag_force(Vec3f{}, 1e-3f, 100.0f), Vec3f{});
}

TEST(BubbleForces, LiftIsPerpendicularToRelativeVelocityAndVorticity) {
  Pcg32 rng(11);
  for (int t = 0; t < 200; ++t) {
    const Vec3f dv = random_vec(rng, 0.5f), w = random_vec(rng, 20.0f);
    const float V = bubble_volume(rng.uniform(1e-4f, 5e-3f)), k = 499.0f;
    const Vec3f f = lift_force(dv, w, V, k);
    const double scale = double(length(f)) * length(dv);
    EXPECT_LE(std::abs(dot(f, dv)), 1e-5 * scale + 1e-30);
    EXPECT_LE(std::abs(dot(f, w)), 1e-5 * double(length(f)) * length(w) + 1e-30);
    // |f| = k V |dv x w|, and the sign is -(dv x w).
    const Vec3f c = cross(dv, w);
    EXPECT_NEAR(length(f), double(k) * V * length(c), 1e-5 * double(k) * V * length(c));
    EXPECT_LT(dot(f, c), 0.0f);
  }
}

TEST(BubbleForces, VolumeBuoyancyEqualsDisplacedWeightMinusAirWeight) {
  const BubblePreset p = BubblePreset::physical();
  const float r = 1.5e-3f, V = bubble_volume(r);
  const Vec3f f = buoyancy_force(V, float(p.fluid.rho_w), float(p.fluid.rho_a), p.fluid.gravity);
  const double expect = (998.0 - 1.2) * 9.81 * (4.0 / 3.0) * kPi * 1.5e-3 * 1.5e-3 * 1.5e-3;
  EXPECT_NEAR(f.y, expect, 1e-6 * expect);  // y is up (gravity along -y)
  EXPECT_EQ(f.x, 0.0f);
  EXPECT_EQ(f.z, 0.0f);
}

TEST(BubbleForces, EffectiveMassIsAddedMassPlusAirMass) {
  const BubblePreset p = BubblePreset::physical();
  const float r = 1.5e-3f;
  const double V = (4.0 / 3.0) * kPi * 1.5e-3 * 1.5e-3 * 1.5e-3;
  EXPECT_NEAR(effective_mass(r, p), (1.2 + 0.5 * 998.0) * V, 1e-6 * 499.0 * V);
  // Drag relaxation time tau = m / (d|F_drag|/dU) at the terminal speed, = m U_t/(2 F_b)
  // for a constant C_D: with the air mass alone it is ~400x shorter (docs/bubbles.md §2).
  const double ut = terminal_velocity(3e-3, p), fb = (998.0 - 1.2) * 9.81 * V;
  const double tau_eff = effective_mass(r, p) * ut / (2 * fb), tau_air = 1.2 * V * ut / (2 * fb);
  std::printf("[bubble-forces] d=3mm: tau(m_eff)=%.3e s  tau(m_air)=%.3e s\n", tau_eff, tau_air);
  EXPECT_GT(tau_eff / tau_air, 400.0);
}

TEST(BubbleForces, DisturbanceIsReproducibleAndKeyed) {
  const Vec3f a = disturbance_force(42, 17, 1000, 0.5f, 1e-5f);
  EXPECT_EQ(a, disturbance_force(42, 17, 1000, 0.5f, 1e-5f));
  EXPECT_FALSE(a == disturbance_force(43, 17, 1000, 0.5f, 1e-5f));
  EXPECT_FALSE(a == disturbance_force(42, 18, 1000, 0.5f, 1e-5f));
  EXPECT_FALSE(a == disturbance_force(42, 17, 1001, 0.5f, 1e-5f));
  // Bounded by the amplitude in each component.
  for (int c = 0; c < 3; ++c) EXPECT_LE(std::abs(a[c]), 0.5f * 1e-5f);
}

TEST(BubbleForces, DisturbanceHasZeroMeanAndUniformVariance) {
  // xi uniform on [-1, 1]: mean 0, variance 1/3. Over N samples the sample mean has a
  // standard error sqrt(1/3 / N); 5 standard errors bound a false failure at ~6e-7 per
  // component (the seeds are fixed, so the outcome is deterministic anyway).
  const int n = 200000;
  double sum[3] = {0, 0, 0}, sq[3] = {0, 0, 0};
  for (int s = 0; s < n; ++s) {
    const Vec3f f = disturbance_force(1234, uint64_t(s % 1000), uint64_t(s / 1000), 1.0f, 1.0f);
    for (int c = 0; c < 3; ++c) { sum[c] += f[c]; sq[c] += double(f[c]) * f[c]; }
  }
  const double se = std::sqrt(1.0 / 3.0 / n);
  for (int c = 0; c < 3; ++c) {
    EXPECT_LT(std::abs(sum[c] / n), 5 * se) << "component " << c;
    // Variance of the sample variance of U(-1,1): (1/5 - 1/9)/N -> sd ~6.7e-4; 5 sd.
    EXPECT_NEAR(sq[c] / n, 1.0 / 3.0, 5 * std::sqrt((0.2 - 1.0 / 9.0) / n)) << "component " << c;
  }
}

TEST(BubbleForces, TinyBubblesRiseAtStokesAndHadamardRybczynskiSpeeds) {
  // d = 20 um: Re ~ 4e-3, so 0.15 Re^0.687 ~ 4e-3; the Schiller-Naumann factor is within 1 %.
  const double d = 20e-6, g = 9.81, drho = 998.0 - 1.2, mu = 1e-3;
  const double stokes = drho * g * d * d / (18 * mu);  // C_D = 24/Re
  const double hr = drho * g * d * d / (12 * mu);      // C_D = 16/Re (mobile surface)
  EXPECT_NEAR(terminal_velocity(d, BubblePreset::physical(WaterKind::kContaminated)), stokes, 0.01 * stokes);
  EXPECT_NEAR(terminal_velocity(d, BubblePreset::physical(WaterKind::kClean)), hr, 0.01 * hr);
}

TEST(BubbleForces, LargeBubblesRiseAtMendelsonSpeed) {
  // In the Eo branch C_D = 8/3 Eo/(Eo + 4), drag = buoyancy gives exactly
  // U^2 = g d Drho/(2 rho_w) + 2 sigma/(rho_w d) (docs/bubbles.md §3): Mendelson's formula
  // with Drho for rho in the first term (relative difference ~ rho_a/rho_w ~ 1e-3).
  // (Tomiyama's own shape branch: ShapeDrag::kTomiyama; the physical preset's default
  // kGrace is checked by GraceShapeBranchReproducesGraceCorrelation.)
  for (double dmm : {3.0, 5.0, 10.0}) {
    const double d = dmm * 1e-3, drho = 998.0 - 1.2;
    const double exact = std::sqrt(9.81 * d * drho / (2 * 998.0) + 2 * 0.0728 / (998.0 * d));
    for (WaterKind w : {WaterKind::kClean, WaterKind::kContaminated}) {
      BubblePreset p = BubblePreset::physical(w);
      p.shape_drag = ShapeDrag::kTomiyama;
      const double u = terminal_velocity(d, p);
      // 1e-7: FluidProps::gravity is a float (9.81f = 9.81 (1 + 4e-8)); bisection is to 1e-13.
      EXPECT_NEAR(u, exact, 1e-7 * exact) << dmm << " mm";
      EXPECT_NEAR(u, mendelson_velocity(d, FluidProps{}), 1e-3 * exact) << dmm << " mm";
    }
  }
}

TEST(BubbleForces, GraceShapeBranchReproducesGraceCorrelation) {
  // Where the Grace branch wins the max (contaminated, H > 2 and C_D,Grace above the
  // Schiller-Naumann sphere), drag = buoyancy must give exactly Grace's terminal speed
  // U = mu/(rho d) M^-0.149 (J - 0.857) (Clift, Grace & Weber eqs. 7-4..7-6), evaluated
  // here independently from the fluid constants; 1e-9: bisection 1e-13 and the float g.
  const FluidProps f;
  const double g = double(length(f.gravity)), drho = f.rho_w - f.rho_a;
  const double M = g * std::pow(f.mu_w, 4) * drho / (f.rho_w * f.rho_w * std::pow(f.sigma, 3));
  EXPECT_NEAR(bubble_morton(f), M, 1e-12 * M);
  const BubblePreset p = BubblePreset::physical(WaterKind::kContaminated);
  for (double dmm : {2.0, 3.0, 4.0, 5.0, 7.0, 8.0, 10.0, 12.0}) {
    const double d = dmm * 1e-3, eo = g * drho * d * d / f.sigma;
    const double H = 4.0 / 3.0 * eo * std::pow(M, -0.149) * std::pow(f.mu_w / 0.0009, -0.14);
    const double J = H <= 59.3 ? 0.94 * std::pow(H, 0.757) : 3.42 * std::pow(H, 0.441);
    const double grace = f.mu_w / (f.rho_w * d) * std::pow(M, -0.149) * (J - 0.857);
    EXPECT_NEAR(terminal_velocity(d, p), grace, 1e-9 * grace) << dmm << " mm";
  }
  // Spherical regime (H <= 2, d < 0.55 mm): no shape branch, the rigid sphere alone.
  EXPECT_EQ(grace_shape_drag_coefficient(bubble_eotvos(0.5e-3, f), M, f.mu_w), 0.0);
}

TEST(BubbleForces, CleanBubbleNeverRisesSlowerThanContaminatedOne) {
  // Every branch of the clean law is <= the contaminated one (16/Re <= 24/Re, and the
  // clean shape branch is capped by C_D,Grace), so U_clean >= U_contaminated for every d.
  for (double dmm = 0.3; dmm <= 12.0; dmm += 0.1) {
    const double d = dmm * 1e-3;
    EXPECT_GE(terminal_velocity(d, BubblePreset::physical(WaterKind::kClean)) * (1 + 1e-12),
              terminal_velocity(d, BubblePreset::physical(WaterKind::kContaminated)))
        << dmm << " mm";
  }
}

TEST(BubbleForces, Pow0687MatchesStdPow) {
  // Over the whole table range, both table edges and points inside every 1/16 slot.
  double worst = 0;
  for (double x = std::ldexp(1.0, -64); x < std::ldexp(1.0, 64); x *= 1.0123456789) {
    const double ref = std::pow(x, 0.687);
    worst = std::max(worst, std::fabs(pow_0687(x) / ref - 1.0));
  }
  EXPECT_LT(worst, 1e-13);
  EXPECT_EQ(pow_0687(1.0), 1.0);
  EXPECT_DOUBLE_EQ(pow_0687(1e30), std::pow(1e30, 0.687));  // outside the tables: std::pow
  EXPECT_TRUE(std::isnan(pow_0687(-1.0)));
}

// validation-data.md §5 (Clift, Grace & Weber 1978, water at 20 C).
struct TableRow {
  double dmm, contaminated, clean, mendelson;
};
constexpr TableRow kTable[] = {{2, 0.198, 0.374, 0.288}, {3, 0.253, 0.305, 0.252}, {5, 0.242, 0.249, 0.232}};

TEST(BubbleForces, TerminalVelocityMatchesContaminatedTableWithinTenPercent) {
  const BubblePreset p = BubblePreset::physical(WaterKind::kContaminated);
  for (const TableRow& row : kTable) {
    const double u = terminal_velocity(row.dmm * 1e-3, p), err = (u - row.contaminated) / row.contaminated;
    std::printf("[bubble-forces] contaminated d=%.0fmm U=%.4f ref=%.3f rel_err=%+.3f\n", row.dmm, u, row.contaminated, err);
    EXPECT_LT(std::abs(err), 0.10) << row.dmm << " mm";
  }
}

TEST(BubbleForces, TerminalVelocityCleanWaterReportedAgainstTable) {
  // Tomiyama's clean law sits on the Eo branch (Mendelson) from ~2 mm on; Clift's clean
  // curve peaks at ~0.35-0.37 m/s near 1.5-2 mm. The 2 and 3 mm errors are reported, not
  // asserted (docs/bubbles.md §5); 5 mm lies on the common shape-dominated branch.
  const BubblePreset p = BubblePreset::physical(WaterKind::kClean);
  for (const TableRow& row : kTable) {
    const double u = terminal_velocity(row.dmm * 1e-3, p), err = (u - row.clean) / row.clean;
    std::printf("[bubble-forces] clean        d=%.0fmm U=%.4f ref=%.3f rel_err=%+.3f\n", row.dmm, u, row.clean, err);
    if (row.dmm >= 5) {
      EXPECT_LT(std::abs(err), 0.10) << row.dmm << " mm";
    }
  }
}

TEST(BubbleForces, PrintsRiseCurveAgainstMendelson) {
  std::printf("[bubble-forces] d_mm  U_contaminated  U_clean  U_mendelson\n");
  for (int dmm = 1; dmm <= 10; ++dmm) {
    const double d = dmm * 1e-3;
    const double uc = terminal_velocity(d, BubblePreset::physical(WaterKind::kContaminated));
    const double ul = terminal_velocity(d, BubblePreset::physical(WaterKind::kClean));
    const double um = mendelson_velocity(d, FluidProps{});
    std::printf("[bubble-forces] %4d  %14.4f  %7.4f  %11.4f\n", dmm, uc, ul, um);
    EXPECT_GT(uc, 0.0);
    EXPECT_LE(uc, ul * (1 + 1e-12));  // an immobile surface never drags less
  }
}

// One bubble rising from rest in still water: m_eff dU/dt = F_b - k(U) r^2 U^2, semi-
// implicit (drag linearised about the old speed: U' = (U + dt F_b/m)/(1 + dt k r^2 U/m)),
// which is unconditionally stable and first order. Returns U at time t_end.
double rise_speed(double d, const BubblePreset& p, double dt, double t_end) {
  const float r = float(0.5 * d);
  const double m = effective_mass(r, p);
  const double fb = double(buoyancy_force(bubble_volume(r), float(p.fluid.rho_w), float(p.fluid.rho_a), p.fluid.gravity).y);
  double u = 0;
  const long steps = std::lround(t_end / dt);
  for (long s = 0; s < steps; ++s) {
    const double c = drag_k_for(r, u, p) * double(r) * r * u;
    u = (u + dt * fb / m) / (1 + dt * c / m);
  }
  return u;
}

TEST(BubbleForces, RiseFromRestConvergesToTerminalVelocity) {
  const BubblePreset p = BubblePreset::physical(WaterKind::kContaminated);
  for (double dmm : {1.0, 3.0, 5.0}) {
    const double d = dmm * 1e-3, ut = terminal_velocity(d, p);
    // tau ~ m U_t/(2 F_b) ~ 6 ms at 3 mm; 0.3 s is > 40 tau. Tolerance 1e-4: the float
    // radius/volume round-off (~1e-7) and the e^-40 transient are far below it.
    const double u = rise_speed(d, p, 1e-4, 0.3);
    EXPECT_NEAR(u, ut, 1e-4 * ut) << dmm << " mm";
  }
}

TEST(BubbleForces, RiseFromRestConvergesAsTimeStepShrinks) {
  // Mid-transient (t = 6.4 ms ~ 1 tau at 3 mm, a whole number of every dt), against a
  // dt = 1e-7 s reference; the
  // semi-implicit scheme is first order, so halving dt must halve the error (ratio 2,
  // accepted in [1.7, 2.3]).
  const BubblePreset p = BubblePreset::physical(WaterKind::kContaminated);
  const double d = 3e-3, t = 6.4e-3, ref = rise_speed(d, p, 1e-7, t);
  double prev = 0;
  for (double dt : {4e-4, 2e-4, 1e-4, 5e-5}) {
    const double err = std::abs(rise_speed(d, p, dt, t) - ref);
    std::printf("[bubble-forces] ODE dt=%.1e  |U(6.4ms)-U_ref|=%.3e m/s\n", dt, err);
    if (prev > 0) {
      EXPECT_GT(prev / err, 1.7);
      EXPECT_LT(prev / err, 2.3);
    }
    prev = err;
  }
}

TEST(BubbleForces, TerminalModeRelaxesToTerminalSpeedWithOrWithoutDrag) {
  BubblePreset p = BubblePreset::physical(WaterKind::kContaminated);
  p.buoyancy_mode = BuoyancyMode::kTerminal;
  p.terminal_model = TerminalModel::kLinear;
  BubbleParticles b;
  const float r = 1e-3f;
  const Vec3f up{0, 1, 0};
  for (bool drag : {true, false}) {
    p.drag_on = drag;
    p.lift_on = false;
    b.clear();
    b.add({0, 0, 0}, {0, 0, 0}, r, mass_for_radius(r, 1.2f));
    const std::vector<Vec3f> u(1, Vec3f{});
    BubbleCouplingInputs in;
    in.u = u;
    const float m = effective_mass(r, p), dt = 1e-4f;
    for (int s = 0; s < 3000; ++s) {  // 0.3 s >> 1/k_t = 6 ms
      add_bubble_coupling_forces(b, in, p, ForceWrite::kOverwrite);
      b.set_velocity(0, b.velocity(0) + b.force(0) * (dt / m));
    }
    const double ut = double(p.terminal_slope) * r;
    EXPECT_NEAR(dot(b.velocity(0), up), ut, 1e-3 * ut) << "drag " << drag;
  }
}

TEST(BubbleForces, LauncherSumsTheEnabledKernels) {
  BubblePreset p = BubblePreset::physical(WaterKind::kContaminated);
  p.disturbance_on = true;
  BubbleParticles b;
  Pcg32 rng(5);
  std::vector<Vec3f> u, w;
  std::vector<uint8_t> lone;
  std::vector<uint32_t> ids;
  for (int n = 0; n < 50; ++n) {
    const float r = rng.uniform(2e-4f, 3e-3f);
    b.add(random_vec(rng, 1.0f), random_vec(rng, 0.3f), r, mass_for_radius(r, 1.2f));
    b.set_force(size_t(n), Vec3f{1e-3f, 0, 0});
    u.push_back(random_vec(rng, 0.3f));
    w.push_back(random_vec(rng, 10.0f));
    lone.push_back(uint8_t(n % 2));
    ids.push_back(uint32_t(1000 + n));
  }
  BubbleCouplingInputs in{u, w, lone, ids, 99, 7};
  add_bubble_coupling_forces(b, in, p, ForceWrite::kAdd);
  for (size_t n = 0; n < b.size(); ++n) {
    const float r = b.radius[n], V = bubble_volume(r), m = effective_mass(r, p);
    const Vec3f dv = b.velocity(n) - u[n];
    Vec3f e = Vec3f{1e-3f, 0, 0} + drag_force(dv, r, float(drag_k_for(r, length(dv), p))) +
              lift_force(dv, w[n], V, p.lift_k()) + buoyancy_force(V, 998.0f, 1.2f, p.fluid.gravity);
    if (lone[n]) e += disturbance_force(99, ids[n], 7, p.disturbance_accel, m);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(b.force(n)[c], e[c], 1e-6f * (length(e) + 1e-3f)) << n;
  }
}

}  // namespace
}  // namespace bubbles
