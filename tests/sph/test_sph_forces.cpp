// SPH density and pair forces (Hong et al. 2008, eqs. 4, 7, 8): analytic sums, momentum
// balance of the pair terms, the pressure/cohesion equilibrium, vorticity geometry,
// switches, thread-count determinism and equality with a brute-force double oracle.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>
#include "sim/core/rng.h"
#include "sim/sph/sph_forces.h"

namespace bubbles {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr float kRhoAir = 1.2f;  // kg/m^3
constexpr float kDx = 0.01f;     // grid spacing (m); radii 0.3..0.8 dx as in the paper's §5

// ---- double-precision oracle, written from the equations (independent of sph_forces.h) --

double poly6_d(double r2, double h) {
  const double t = 1.0 - r2 / (h * h);
  return t > 0 ? 315.0 / (64.0 * kPi * h * h * h) * t * t * t : 0.0;
}
// |d/dr spiky| = 45/(pi h^6) (h - r)^2, for 0 < r < h.
double spiky_slope_d(double r, double h) {
  const double t = h - r;
  return (r > 0 && t > 0) ? 45.0 / (kPi * h * h * h * h * h * h) * t * t : 0.0;
}

struct D3 {
  double x = 0, y = 0, z = 0;
};
D3 operator+(D3 a, D3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
D3 operator*(D3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
D3 cross_d(D3 a, D3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double norm_d(D3 a) { return std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z); }
D3 to_d(Vec3f v) { return {v.x, v.y, v.z}; }

struct Oracle {
  std::vector<double> rho;
  std::vector<D3> f;
  std::vector<double> scale;  // sum over pairs of |f_ij| on each particle (error scale)
};

// O(N^2) oracle. Pair membership is decided on the float distance the grid computes (the
// same float expression x_i - x_j), so supports are cut identically; values are double.
Oracle brute_force(const BubbleParticles& p, std::span<const Vec3f> omega, const SphForceParams& prm) {
  const size_t n = p.size();
  Oracle o;
  o.rho.assign(n, 0.0);
  o.f.assign(n, D3{});
  o.scale.assign(n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    const double h_i = double(prm.support_scale * p.radius[i]);
    for (size_t j = 0; j < n; ++j) {
      const Vec3f rv{p.x[i] - p.x[j], p.y[i] - p.y[j], p.z[i] - p.z[j]};
      const float d2 = dot(rv, rv);
      if (d2 < prm.support_scale * p.radius[i] * (prm.support_scale * p.radius[i]))
        o.rho[i] += double(p.mass[j]) * poly6_d(d2, h_i);
    }
  }
  for (size_t i = 0; i < n; ++i) {
    const double P_i = double(prm.pressure_k) * o.rho[i], V_i = p.mass[i] / o.rho[i];
    const float hf_i = prm.support_scale * p.radius[i];
    for (size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const Vec3f rv{p.x[i] - p.x[j], p.y[i] - p.y[j], p.z[i] - p.z[j]};
      const float d2 = dot(rv, rv);
      if (!(d2 > 0.0f)) continue;
      const double r = std::sqrt(double(d2));
      const D3 to_j = to_d(rv) * (-1.0 / r);  // unit vector from i towards j
      const float hf_j = prm.support_scale * p.radius[j];
      D3 fij{};
      if (prm.pressure_on) {
        // Eq. (4): -V_i V_j (P_i + P_j) (grad_i + grad_j)/2; grad W = slope * (towards j).
        const double P_j = double(prm.pressure_k) * o.rho[j], V_j = p.mass[j] / o.rho[j];
        const double slope = (d2 < hf_i * hf_i ? spiky_slope_d(r, hf_i) : 0.0) +
                             (d2 < hf_j * hf_j ? spiky_slope_d(r, hf_j) : 0.0);
        fij = fij + to_j * (-V_i * V_j * (P_i + P_j) * slope / 2.0);
      }
      const float hc = p.radius[i] + p.radius[j];
      if (prm.cohesion_on && d2 < hc * hc) {
        // Eq. (8) with the symmetric density factor and the direction towards j.
        const double w = 3.0 / (4.0 * kPi * double(hc) * hc * hc);
        fij = fij + to_j * (double(prm.cohesion_k) * w * (o.rho[i] + o.rho[j]) / 2.0);
      }
      const float hv = std::max(hf_i, hf_j);
      if (prm.vorticity_on && d2 < hv * hv) {
        // Eq. (7): omega at p+ (mass-weighted), normalised; N towards the mass centre.
        const double mi = p.mass[i], mj = p.mass[j];
        const D3 om = (to_d(omega[i]) * mi + to_d(omega[j]) * mj) * (1.0 / (mi + mj));
        const double len = norm_d(om);
        if (len > prm.vorticity_omega_min)
          fij = fij + cross_d(to_j, om * (1.0 / len)) * (double(prm.vorticity_eps) * o.rho[i]);
      }
      o.f[i] = o.f[i] + fij;
      o.scale[i] += norm_d(fij);
    }
  }
  return o;
}

// ---- fixtures ---------------------------------------------------------------------------

BubbleParticles random_cloud(int n, float box, uint64_t seed) {
  BubbleParticles p;
  Pcg32 rng(seed);
  for (int k = 0; k < n; ++k) {
    const Vec3f x{rng.uniform(0, box), rng.uniform(0, box), rng.uniform(0, box)};
    const float r = rng.uniform(0.3f, 0.8f) * kDx;
    p.add(x, {}, r, mass_for_radius(r, kRhoAir));
  }
  return p;
}

std::vector<Vec3f> random_omega(size_t n, uint64_t seed) {
  Pcg32 rng(seed);
  std::vector<Vec3f> w(n);
  for (Vec3f& v : w) v = {rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(-50, 50)};
  return w;
}

void build_grid(NeighborGrid& g, const BubbleParticles& p, float cell, float box) {
  g.build(p, {0, 0, 0}, cell, neighbor_grid_dims_for_box({0, 0, 0}, {box, box, box}, cell));
}

// All three terms on, with coefficients of comparable magnitude for 1 cm-scale bubbles.
SphForceParams all_on() {
  SphForceParams prm;
  prm.pressure_k = 1.0f;
  prm.cohesion_on = true;
  const float r = 0.5f * kDx;
  prm.cohesion_k = float(cohesion_k_for_balance(r, mass_for_radius(r, kRhoAir), 1.5 * r, prm));
  prm.vorticity_on = true;
  prm.vorticity_eps = 1e-4f;
  return prm;
}

// Two particles of radius r on the x axis at distance d, particle 0 at the origin.
BubbleParticles pair_at(float r, float d) {
  BubbleParticles p;
  const float m = mass_for_radius(r, kRhoAir);
  p.add({0, 0, 0}, {}, r, m);
  p.add({d, 0, 0}, {}, r, m);
  return p;
}

// Net x force on particle 0 of pair_at(r, d) (> 0: attraction towards particle 1).
float pair_force_x(float r, float d, const SphForceParams& prm) {
  BubbleParticles p = pair_at(r, d);
  NeighborGrid g;
  g.build(p, {-0.1f, -0.1f, -0.1f}, 0.05f, {4, 4, 4});
  compute_sph_forces(p, g, {}, prm);
  return p.fx[0];
}

// ---- density ----------------------------------------------------------------------------

TEST(SphDensity, IsolatedParticleIsItsSelfTerm) {
  BubbleParticles p;
  const float r = 0.5f * kDx, m = mass_for_radius(r, kRhoAir);
  p.add({0.02f, 0.03f, 0.04f}, {}, r, m);
  NeighborGrid g;
  build_grid(g, p, 0.02f, 0.1f);
  SphForceParams prm;
  prm.pressure_k = 3.5f;
  compute_sph_density(p, g, prm);
  // Analytic: rho = m W6(0, h) = m 315/(64 pi h^3), h = 2r; float kernel -> rel 1e-6.
  const double h = 2.0 * r, rho = m * 315.0 / (64.0 * kPi * h * h * h);
  EXPECT_NEAR(p.density[0], rho, 1e-6 * rho);
  EXPECT_NEAR(p.pressure[0], 3.5 * rho, 1e-6 * 3.5 * rho);
}

TEST(SphDensity, UniformLatticeMatchesAnalyticSum) {
  // 13^3 lattice of spacing a = 0.35 r: interior particles (>= h = 2r from the edge)
  // see the full lattice ball. Oracle: sum over integer offsets of m W6(|o| a, h) in double.
  const float r = 0.6f * kDx, a = 0.35f * r, m = mass_for_radius(r, kRhoAir);
  const int n = 13;
  BubbleParticles p;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) p.add({i * a, j * a, k * a}, {}, r, m);
  NeighborGrid g;
  build_grid(g, p, 2.0f * r, n * a);
  SphForceParams prm;
  compute_sph_density(p, g, prm);
  const double h = 2.0 * r;
  const int reach = int(std::ceil(h / a));
  double rho = 0.0;
  int terms = 0;
  for (int k = -reach; k <= reach; ++k)
    for (int j = -reach; j <= reach; ++j)
      for (int i = -reach; i <= reach; ++i) {
        const double r2 = (double(i) * i + double(j) * j + double(k) * k) * double(a) * a;
        if (r2 < h * h) { rho += m * poly6_d(r2, h); ++terms; }
      }
  EXPECT_GT(terms, 100);  // a genuinely multi-neighbour sum
  int checked = 0;
  for (size_t q = 0; q < p.size(); ++q) {
    const Vec3f x = p.position(q);
    const float lo = std::min({x.x, x.y, x.z}), hi = std::max({x.x, x.y, x.z});
    if (lo < h || hi > (n - 1) * a - h) continue;
    // float kernel terms and float positions (a*i rounded): rel 1e-5 is ~100 ulp.
    EXPECT_NEAR(p.density[q], rho, 1e-5 * rho) << q;
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

// ---- pair kernels -------------------------------------------------------------------------

TEST(SphPairKernels, PressureAndCohesionAreBitwiseAntisymmetric) {
  Pcg32 rng(7);
  for (int t = 0; t < 10000; ++t) {
    const Vec3f rv{rng.uniform(-0.01f, 0.01f), rng.uniform(-0.01f, 0.01f), rng.uniform(-0.01f, 0.01f)};
    const float ri = rng.uniform(0.003f, 0.008f), rj = rng.uniform(0.003f, 0.008f);
    const float Vi = rng.uniform(1e-7f, 1e-6f), Vj = rng.uniform(1e-7f, 1e-6f);
    const float Pi = rng.uniform(0.5f, 2.0f), Pj = rng.uniform(0.5f, 2.0f);
    const Vec3f fp = pressure_pair_force(rv, 2 * ri, 2 * rj, Vi, Vj, Pi, Pj);
    EXPECT_EQ(fp, -pressure_pair_force(-rv, 2 * rj, 2 * ri, Vj, Vi, Pj, Pi));
    const Vec3f fc = cohesion_pair_force(rv, ri, rj, Pi, Pj, 3.0f);
    EXPECT_EQ(fc, -cohesion_pair_force(-rv, rj, ri, Pj, Pi, 3.0f));
  }
}

TEST(SphPairKernels, CoincidentParticlesGiveZeroNotNaN) {
  const Vec3f z{};
  EXPECT_EQ(pressure_pair_force(z, 0.01f, 0.01f, 1e-6f, 1e-6f, 1, 1), z);
  EXPECT_EQ(cohesion_pair_force(z, 0.005f, 0.005f, 1, 1, 1), z);
  EXPECT_EQ(vorticity_pair_force(z, 1, 1, {0, 0, 1}, {0, 0, 1}, 1, 1, 1e-6f), z);
}

// ---- pressure and cohesion --------------------------------------------------------------

TEST(SphForces, PressureAndCohesionPairForcesSumToZero) {
  const float box = 0.08f;
  BubbleParticles p = random_cloud(2000, box, 11);
  SphForceParams prm = all_on();
  prm.vorticity_on = false;
  NeighborGrid g;
  build_grid(g, p, sph_interaction_radius(p, prm), box);
  compute_sph_forces(p, g, {}, prm);
  double sx = 0, sy = 0, sz = 0, mag = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    sx += p.fx[i]; sy += p.fy[i]; sz += p.fz[i];
    mag += norm_d(to_d(p.force(i)));
  }
  const double rel = std::sqrt(sx * sx + sy * sy + sz * sz) / mag;
  std::printf("[ measured ] |sum f| / sum |f| = %.3e over %zu particles, sum |f| = %.4e N\n", rel, p.size(), mag);
  EXPECT_GT(mag, 0.0);
  // Pairs cancel bitwise; only the float rounding of each particle's total (~6e-8 of
  // its magnitude) remains, so 1e-5 is a loose bound.
  EXPECT_LT(rel, 1e-5);
}

TEST(SphForces, PressurePushesApartCohesionPullsTogether) {
  const float r = 0.5f * kDx, d = 1.2f * r, m = mass_for_radius(r, kRhoAir);
  SphForceParams pressure_only;  // default: pressure on, others off
  SphForceParams cohesion_only;
  cohesion_only.pressure_on = false;
  cohesion_only.cohesion_on = true;
  cohesion_only.cohesion_k = 2.0f;
  const float fp = pair_force_x(r, d, pressure_only), fc = pair_force_x(r, d, cohesion_only);
  EXPECT_LT(fp, 0.0f);  // particle 0 pushed to -x, away from particle 1
  EXPECT_GT(fc, 0.0f);  // pulled to +x, towards particle 1
  // Analytic magnitudes (double): rho = m (W6(0) + W6(d)), |f_p| = 2 k m^2/rho |W'|,
  // |f_c| = k_c 3/(4 pi (2r)^3) rho. Float evaluation -> rel 1e-5.
  const double h = 2.0 * r, rho = m * (poly6_d(0, h) + poly6_d(double(d) * d, h));
  const double fp_exact = 2.0 * 1.0 * double(m) * m / rho * spiky_slope_d(d, h);
  const double fc_exact = 2.0 * 3.0 / (4.0 * kPi * 8.0 * double(r) * r * r) * rho;
  EXPECT_NEAR(-fp, fp_exact, 1e-5 * fp_exact);
  EXPECT_NEAR(fc, fc_exact, 1e-5 * fc_exact);
}

TEST(SphForces, CohesionBalancesPressureAtTheAnalyticRoot) {
  // For two touching equal particles, choose k_c so that the analytic forces balance at
  // d* = 1.5 r; then find the root of the launcher's net force by bisection.
  const float r = 0.5f * kDx, m = mass_for_radius(r, kRhoAir);
  SphForceParams prm;
  prm.pressure_k = 1.0f;
  prm.cohesion_on = true;
  const double d_star = 1.5 * r;
  prm.cohesion_k = float(cohesion_k_for_balance(r, m, d_star, prm));
  // Stable equilibrium: repulsion inside, attraction outside.
  EXPECT_LT(pair_force_x(r, float(0.9 * d_star), prm), 0.0f);
  EXPECT_GT(pair_force_x(r, float(1.1 * d_star), prm), 0.0f);
  double lo = 0.9 * d_star, hi = 1.1 * d_star;
  for (int it = 0; it < 40; ++it) {
    const double mid = 0.5 * (lo + hi);
    (pair_force_x(r, float(mid), prm) < 0.0f ? lo : hi) = mid;
  }
  const double root = 0.5 * (lo + hi);
  std::printf("[ measured ] k_c = %.6e N m^6/kg, balance at d = %.7f r (analytic 1.5 r)\n", double(prm.cohesion_k),
              root / r);
  // Float forces of relative error ~1e-6 against a slope ~ |f|/r: root error ~1e-6 r.
  EXPECT_NEAR(root, d_star, 1e-4 * r);
}

// ---- vorticity confinement ------------------------------------------------------------------

TEST(SphVorticity, ForceIsPerpendicularToOmegaAndEtaWithMagnitudeEpsRho) {
  Pcg32 rng(3);
  const float eps = 0.25f;
  for (int t = 0; t < 1000; ++t) {
    const Vec3f rv{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    const float mi = rng.uniform(0.5f, 2.0f), mj = rng.uniform(0.5f, 2.0f), rho = rng.uniform(0.5f, 2.0f);
    const Vec3f wi{rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5)};
    const Vec3f wj{rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5)};
    const Vec3f f = vorticity_pair_force(rv, mi, mj, wi, wj, rho, eps, 1e-6f);
    const Vec3f w = normalize((wi * mi + wj * mj) / (mi + mj)), eta = normalize(-rv);
    // Oracle: f = eps rho (N x w_hat): perpendicular to both, |f| = eps rho sin(angle).
    const double mag = double(eps) * rho * norm_d(to_d(cross(eta, w)));
    EXPECT_NEAR(dot(f, w), 0.0, 1e-5 * eps * rho);
    EXPECT_NEAR(dot(f, eta), 0.0, 1e-5 * eps * rho);
    EXPECT_NEAR(length(f), mag, 1e-5 * eps * rho);
  }
  // omega perpendicular to the pair axis: magnitude exactly eps rho_i (here 0.25 * 2).
  const Vec3f f = vorticity_pair_force({1, 0, 0}, 1, 3, {0, 0, 2}, {0, 0, 7}, 2.0f, eps, 1e-6f);
  EXPECT_NEAR(length(f), 0.5, 1e-6);
  // Particle i sits at +x of j, N = -x, N x z = +y: the pair is spun in the sense of omega.
  EXPECT_NEAR(f.y, 0.5, 1e-6);
}

TEST(SphVorticity, ZeroWhenOmegaIsZero) {
  BubbleParticles p = random_cloud(300, 0.04f, 5);
  SphForceParams prm;
  prm.pressure_on = false;
  prm.vorticity_on = true;
  prm.vorticity_eps = 1.0f;
  NeighborGrid g;
  build_grid(g, p, sph_interaction_radius(p, prm), 0.04f);
  const std::vector<Vec3f> omega(p.size(), Vec3f{});
  compute_sph_forces(p, g, omega, prm);
  for (size_t i = 0; i < p.size(); ++i) EXPECT_EQ(p.force(i), Vec3f{}) << i;
}

TEST(SphVorticity, SpinsAnEqualPairWithoutNetForce) {
  // Equal particles: rho_i = rho_j, so f_ij = -f_ji and the pair gets a torque along omega.
  const float r = 0.5f * kDx;
  BubbleParticles p = pair_at(r, 1.3f * r);
  SphForceParams prm;
  prm.pressure_on = false;
  prm.vorticity_on = true;
  prm.vorticity_eps = 1e-3f;
  NeighborGrid g;
  g.build(p, {-0.1f, -0.1f, -0.1f}, 0.05f, {4, 4, 4});
  const std::vector<Vec3f> omega{{0, 0, 10}, {0, 0, 10}};
  compute_sph_forces(p, g, omega, prm);
  EXPECT_EQ(p.force(0), -p.force(1));
  EXPECT_FLOAT_EQ(length(p.force(0)), 1e-3f * p.density[0]);
  // Torque about the mass centre: (x_0 - c) x f_0 + (x_1 - c) x f_1, along +z.
  const Vec3f c = (p.position(0) + p.position(1)) * 0.5f;
  const Vec3f torque = cross(p.position(0) - c, p.force(0)) + cross(p.position(1) - c, p.force(1));
  EXPECT_GT(torque.z, 0.0f);
}

// ---- switches, write mode, determinism, brute force --------------------------------------------

void expect_matches_oracle(const BubbleParticles& p, const Oracle& o, const char* what) {
  for (size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(p.density[i], o.rho[i], 1e-5 * o.rho[i]) << what << " rho " << i;
    // float pair terms (rel ~1e-6 each) and float supports: 1e-5 of the sum of the pair
    // magnitudes, plus a floor of 1e-12 of a typical force for particles with none.
    const double tol = 1e-5 * o.scale[i] + 1e-12;
    EXPECT_NEAR(p.fx[i], o.f[i].x, tol) << what << " fx " << i;
    EXPECT_NEAR(p.fy[i], o.f[i].y, tol) << what << " fy " << i;
    EXPECT_NEAR(p.fz[i], o.f[i].z, tol) << what << " fz " << i;
  }
}

TEST(SphForces, GridVersionEqualsBruteForce) {
  // Cell sizes below, at and above the interaction radius; 5 % of particles outside the box.
  const float box = 0.06f;
  BubbleParticles p = random_cloud(1200, box, 21);
  for (size_t i = 0; i < p.size(); i += 20) p.x[i] += 0.07f;
  const std::vector<Vec3f> omega = random_omega(p.size(), 22);
  const SphForceParams prm = all_on();
  const Oracle o = brute_force(p, omega, prm);
  const float R = sph_interaction_radius(p, prm);
  for (float cell : {0.5f * R, R, 2.5f * R}) {
    BubbleParticles q = p;
    NeighborGrid g;
    build_grid(g, q, cell, box);
    compute_sph_forces(q, g, omega, prm);
    expect_matches_oracle(q, o, "all terms");
  }
}

TEST(SphForces, EachSwitchTurnsOnlyItsTermOn) {
  const float box = 0.05f;
  const BubbleParticles p = random_cloud(800, box, 31);
  const std::vector<Vec3f> omega = random_omega(p.size(), 32);
  const SphForceParams base = all_on();
  NeighborGrid g;
  build_grid(g, p, sph_interaction_radius(p, base), box);
  for (int mask = 0; mask < 8; ++mask) {
    SphForceParams prm = base;
    prm.pressure_on = mask & 1;
    prm.cohesion_on = mask & 2;
    prm.vorticity_on = mask & 4;
    BubbleParticles q = p;
    compute_sph_forces(q, g, omega, prm);
    expect_matches_oracle(q, brute_force(p, omega, prm), ("mask " + std::to_string(mask)).c_str());
    if (mask == 0) {
      for (size_t i = 0; i < q.size(); ++i) EXPECT_EQ(q.force(i), Vec3f{});
    }
  }
}

TEST(SphForces, AddModeAddsToTheExistingForce) {
  const BubbleParticles p = random_cloud(400, 0.04f, 41);
  const std::vector<Vec3f> omega = random_omega(p.size(), 42);
  const SphForceParams prm = all_on();
  NeighborGrid g;
  build_grid(g, p, sph_interaction_radius(p, prm), 0.04f);
  BubbleParticles a = p, b = p;
  compute_sph_forces(a, g, omega, prm, ForceWrite::kOverwrite);
  for (size_t i = 0; i < b.size(); ++i) b.set_force(i, {1e-3f, -2e-3f, 3e-3f});
  compute_sph_forces(b, g, omega, prm, ForceWrite::kAdd);
  for (size_t i = 0; i < b.size(); ++i) {
    // b = preset + a up to one float rounding of the sum (rel 1e-6 of the larger term).
    const float tol = 1e-6f * (std::fabs(a.fx[i]) + 3e-3f);
    EXPECT_NEAR(b.fx[i], a.fx[i] + 1e-3f, tol);
    EXPECT_NEAR(b.fy[i], a.fy[i] - 2e-3f, tol);
    EXPECT_NEAR(b.fz[i], a.fz[i] + 3e-3f, tol);
  }
}

TEST(SphForces, ResultsAreIdenticalForOneAndDefaultThreads) {
  const float box = 0.1f;
  const BubbleParticles p = random_cloud(6000, box, 51);  // several 1024-particle chunks
  const std::vector<Vec3f> omega = random_omega(p.size(), 52);
  const SphForceParams prm = all_on();
  NeighborGrid g;
  build_grid(g, p, sph_interaction_radius(p, prm), box);
  BubbleParticles one = p, many = p;
  {
    tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
    compute_sph_forces(one, g, omega, prm);
  }
  compute_sph_forces(many, g, omega, prm);
  EXPECT_EQ(one.density, many.density);
  EXPECT_EQ(one.pressure, many.pressure);
  EXPECT_EQ(one.fx, many.fx);
  EXPECT_EQ(one.fy, many.fy);
  EXPECT_EQ(one.fz, many.fz);
}


// ---- compute_sph_forces_sorted (the driver's launcher) -----------------------------------

// Densities of the sorted launcher against the reference launcher's: the same terms
// (poly6 factors hoisted with the same expressions) summed in double in another fixed
// order (four lanes), so the float results may differ by the rounding of the double sum:
// at most 1 ulp (relative 2^-23, with margin 1.2e-7 of the value).
void expect_within_ulp(const std::vector<float>& got, const std::vector<float>& ref, const char* what) {
  ASSERT_EQ(got.size(), ref.size()) << what;
  for (size_t i = 0; i < got.size(); ++i)
    ASSERT_LE(std::fabs(got[i] - ref[i]), 1.2e-7f * std::fabs(ref[i])) << what << " particle " << i;
}

// The sorted-slot launcher against the same double oracle, for cell sizes below, at and
// above the interaction radius, 5 % of particles outside the grid box, every switch
// combination, both write modes; densities equal the reference launcher's to 1 ulp (see
// expect_within_ulp), forces within the oracle tolerance (per-pair divisions hoisted,
// rsqrt/rcp with a Newton step: a few ulp per term). others[n] equals the brute-force
// count of other particles within the interaction radius.
TEST(SphForcesSorted, EqualsBruteForceAndTheReferenceLauncher) {
  const float box = 0.06f;
  BubbleParticles p = random_cloud(1200, box, 61);
  for (size_t i = 0; i < p.size(); i += 20) p.x[i] += 0.07f;
  const std::vector<Vec3f> omega = random_omega(p.size(), 62);
  const SphForceParams base = all_on();
  const float R = sph_interaction_radius(p, base);
  for (int mask = 0; mask < 8; ++mask) {
    SphForceParams prm = base;
    prm.pressure_on = mask & 1;
    prm.cohesion_on = mask & 2;
    prm.vorticity_on = mask & 4;
    const Oracle o = brute_force(p, omega, prm);
    const float Rm = sph_interaction_radius(p, prm);
    for (float cell : {0.5f * R, R, 2.5f * R}) {
      BubbleParticles ref = p, q = p;
      NeighborGrid g;
      build_grid(g, p, cell, box);
      compute_sph_forces(ref, g, omega, prm);
      SphSortedWork w;
      std::vector<uint32_t> others(p.size());
      EXPECT_EQ(compute_sph_forces_sorted(q, g, omega, prm, ForceWrite::kOverwrite, w, 0.0f, others), 0u);
      const std::string what = "mask " + std::to_string(mask) + " cell " + std::to_string(cell / R);
      expect_matches_oracle(q, o, what.c_str());
      expect_within_ulp(q.density, ref.density, what.c_str());
      expect_within_ulp(q.pressure, ref.pressure, what.c_str());
      for (size_t i = 0; i < p.size(); i += 7) {
        uint32_t count = 0;
        for (size_t j = 0; j < p.size(); ++j) {
          const Vec3f rv{p.x[i] - p.x[j], p.y[i] - p.y[j], p.z[i] - p.z[j]};
          count += (j != i && dot(rv, rv) < Rm * Rm) ? 1u : 0u;
        }
        ASSERT_EQ(others[i], count) << what << " particle " << i;
      }
      // kAdd adds to the existing force (one float rounding of the sum).
      BubbleParticles a = p;
      for (size_t i = 0; i < a.size(); ++i) a.set_force(i, {1e-3f, -2e-3f, 3e-3f});
      compute_sph_forces_sorted(a, g, omega, prm, ForceWrite::kAdd, w);
      for (size_t i = 0; i < a.size(); i += 11) {
        const float tol = 1e-6f * (std::fabs(q.fx[i]) + 3e-3f);
        ASSERT_NEAR(a.fx[i], q.fx[i] + 1e-3f, tol) << what;
        ASSERT_NEAR(a.fy[i], q.fy[i] - 2e-3f, tol) << what;
        ASSERT_NEAR(a.fz[i], q.fz[i] + 3e-3f, tol) << what;
      }
    }
  }
}

// The 4-wide pair and density sums: coincident particles (exact duplicates: counted as
// neighbours, no pair force between them, finite) and lists of every length mod 4
// (sparse cloud: 0-10 neighbours) against the brute-force oracle.
TEST(SphForcesSorted, CoincidentParticlesAndShortListsMatchTheOracle) {
  const float box = 0.12f;
  BubbleParticles p = random_cloud(400, box, 91);
  for (size_t i = 0; i < 40; i += 4) p.add(p.position(i), Vec3f{}, p.radius[i], p.mass[i]);  // duplicates
  const std::vector<Vec3f> omega = random_omega(p.size(), 92);
  const SphForceParams prm = all_on();
  const Oracle o = brute_force(p, omega, prm);
  const float R = sph_interaction_radius(p, prm);
  NeighborGrid g;
  build_grid(g, p, R, box);
  BubbleParticles q = p;
  SphSortedWork w;
  std::vector<uint32_t> others(p.size());
  compute_sph_forces_sorted(q, g, omega, prm, ForceWrite::kOverwrite, w, 0.0f, others);
  expect_matches_oracle(q, o, "duplicates");
  std::vector<int> lengths_mod4(4, 0);
  for (size_t i = 0; i < p.size(); ++i) {
    ASSERT_TRUE(std::isfinite(q.fx[i]) && std::isfinite(q.fy[i]) && std::isfinite(q.fz[i])) << i;
    lengths_mod4[others[i] % 4] += 1;
  }
  for (size_t i = 0; i < 40; i += 4) EXPECT_GE(others[i], 1u) << i;  // sees its duplicate
  for (int m = 0; m < 4; ++m) EXPECT_GT(lengths_mod4[size_t(m)], 0) << m;  // every tail length ran
}

TEST(SphForcesSorted, ResultsAreIdenticalForOneAndDefaultThreads) {
  const float box = 0.1f;
  const BubbleParticles p = random_cloud(6000, box, 71);  // several 512-slot list blocks
  const std::vector<Vec3f> omega = random_omega(p.size(), 72);
  const SphForceParams prm = all_on();
  NeighborGrid g;
  build_grid(g, p, sph_interaction_radius(p, prm), box);
  BubbleParticles one = p, many = p;
  SphSortedWork w1, w2;
  {
    tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
    compute_sph_forces_sorted(one, g, omega, prm, ForceWrite::kOverwrite, w1);
  }
  compute_sph_forces_sorted(many, g, omega, prm, ForceWrite::kOverwrite, w2);
  EXPECT_EQ(one.density, many.density);
  EXPECT_EQ(one.fx, many.fx);
  EXPECT_EQ(one.fy, many.fy);
  EXPECT_EQ(one.fz, many.fz);
}

// The AVX2 sweeps (eight neighbours at a time) equal the baseline SSE2 ones bitwise:
// same float operations per lane, lane sums added in the same order. Every switch
// combination, lists of every length mod 8 (a sparse and a dense cloud, coincident
// duplicates), the neighbour cap, both write modes.
TEST(SphForcesSorted, Avx2PathEqualsTheBaselineBitwise) {
  if (sph_simd_available() != SphSimd::kAvx2) GTEST_SKIP() << "no AVX2 path on this build or CPU";
  struct Restore {
    ~Restore() { set_sph_simd(std::nullopt); }
  } restore;
  std::vector<int> len_mod8(8, 0);  // list lengths seen, over all runs
  for (const float box : {0.12f, 0.05f}) {
    BubbleParticles p = random_cloud(1500, box, 101);
    for (size_t i = 0; i < 60; i += 6) p.add(p.position(i), Vec3f{}, p.radius[i], p.mass[i]);
    const std::vector<Vec3f> omega = random_omega(p.size(), 102);
    for (int mask = 0; mask < 16; ++mask) {
      SphForceParams prm = all_on();
      prm.pressure_on = mask & 1;
      prm.cohesion_on = mask & 2;
      prm.vorticity_on = mask & 4;
      if (mask & 8) prm.max_neighbors = 13;
      NeighborGrid g;
      build_grid(g, p, sph_interaction_radius(p, prm), box);
      BubbleParticles a = p, b = p;
      for (size_t i = 0; i < p.size(); ++i) a.set_force(i, {1e-3f, -2e-3f, 3e-3f}), b.set_force(i, {1e-3f, -2e-3f, 3e-3f});
      SphSortedWork wa, wb;
      std::vector<uint32_t> oa(p.size()), ob(p.size());
      const ForceWrite mode = (mask & 1) ? ForceWrite::kAdd : ForceWrite::kOverwrite;
      set_sph_simd(SphSimd::kBaseline);
      ASSERT_EQ(sph_simd_in_use(), SphSimd::kBaseline);
      const size_t ca = compute_sph_forces_sorted(a, g, omega, prm, mode, wa, 0.0f, oa);
      set_sph_simd(SphSimd::kAvx2);
      ASSERT_EQ(sph_simd_in_use(), SphSimd::kAvx2);
      const size_t cb = compute_sph_forces_sorted(b, g, omega, prm, mode, wb, 0.0f, ob);
      const std::string what = "box " + std::to_string(box) + " mask " + std::to_string(mask);
      EXPECT_EQ(ca, cb) << what;
      EXPECT_EQ(oa, ob) << what;
      for (uint32_t o : oa) len_mod8[o % 8] += 1;
      EXPECT_EQ(0, std::memcmp(a.density.data(), b.density.data(), 4 * p.size())) << what;
      EXPECT_EQ(0, std::memcmp(a.pressure.data(), b.pressure.data(), 4 * p.size())) << what;
      EXPECT_EQ(0, std::memcmp(a.fx.data(), b.fx.data(), 4 * p.size())) << what;
      EXPECT_EQ(0, std::memcmp(a.fy.data(), b.fy.data(), 4 * p.size())) << what;
      EXPECT_EQ(0, std::memcmp(a.fz.data(), b.fz.data(), 4 * p.size())) << what;
    }
  }
  for (int m = 0; m < 8; ++m) EXPECT_GT(len_mod8[size_t(m)], 0) << "lists of length " << m << " mod 8";
}

// The neighbour cap: 600 particles in a 2 mm cube (each sees all 599 others) with
// max_neighbors = 32 -> every particle is reported capped, sees exactly 32 others, and its
// density is exactly the self term plus the first 32 others in visit order (brute force
// over that prefix of the reference visit order); a cap above 599 changes nothing.
TEST(SphForcesSorted, NeighborCapKeepsTheFirstNeighborsInVisitOrder) {
  const float box = 0.002f;
  BubbleParticles p = random_cloud(600, box, 81);
  const std::vector<Vec3f> omega = random_omega(p.size(), 82);
  SphForceParams prm = all_on();
  const float R = sph_interaction_radius(p, prm);
  NeighborGrid g;
  build_grid(g, p, R, box);
  prm.max_neighbors = 32;
  BubbleParticles q = p;
  SphSortedWork w;
  std::vector<uint32_t> others(p.size());
  EXPECT_EQ(compute_sph_forces_sorted(q, g, omega, prm, ForceWrite::kOverwrite, w, 0.0f, others), p.size());
  for (size_t i = 0; i < p.size(); ++i) {
    ASSERT_EQ(others[i], 32u);
    ASSERT_TRUE(std::isfinite(q.fx[i]) && std::isfinite(q.fy[i]) && std::isfinite(q.fz[i]));
  }
  for (size_t i = 0; i < p.size(); i += 37) {
    const float h = prm.support_scale * p.radius[i];
    double rho = 0.0;
    uint32_t seen = 0;
    bool self = false;
    g.for_each_neighbor(p.position(i), R, [&](uint32_t j, Vec3f, float d2) {
      if (j != i && seen == 32) return;
      if (j == i) self = true;
      else ++seen;
      if (d2 < h * h) rho += double(p.mass[j]) * double(poly6_w_r2(d2, h));
    });
    if (!self) rho += double(p.mass[i]) * double(poly6_w_r2(0.0f, h));
    EXPECT_NEAR(q.density[i], rho, 1e-6 * rho) << i;  // order differs only if self came late
  }
  prm.max_neighbors = 1000;
  BubbleParticles full = p, ref = p;
  EXPECT_EQ(compute_sph_forces_sorted(full, g, omega, prm, ForceWrite::kOverwrite, w), 0u);
  compute_sph_forces(ref, g, omega, prm);
  expect_within_ulp(full.density, ref.density, "cap 1000");
}

}  // namespace
}  // namespace bubbles
