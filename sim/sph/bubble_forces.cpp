// Per-bubble coupling forces (Hong et al. 2008, eqs. 5, 6, §4.3, §4.4) and the physical
// preset; derivation of every coefficient in docs/bubbles.md.
#include "sim/sph/bubble_forces.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include "sim/core/error.h"
#include "sim/core/parallel.h"
#include "sim/core/rng.h"

namespace bubbles {
namespace {

constexpr double kPi = 3.14159265358979323846;

double gravity_norm(const FluidProps& f) { return double(length(f.gravity)); }

// SplitMix64 finaliser (Steele et al. 2014): a bijective 64-bit mixer.
uint64_t mix64(uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Symmetric uniform variate on {(k + 1/2) 2^-23 - 1 : k in [0, 2^24)}: mean exactly 0.
float symmetric_uniform(Pcg32& rng) {
  const uint32_t k = rng.next_u32() >> 8;
  return float((double(k) + 0.5) * (1.0 / 8388608.0) - 1.0);
}

}  // namespace

BubblePreset BubblePreset::physical(WaterKind water) {
  BubblePreset p;
  p.water = water;
  p.drag_on = true;
  p.drag_law = DragLaw::kTomiyama;
  p.lift_on = true;
  p.lift_cl = 0.5f;        // Auton 1987, inviscid sphere in weak shear
  p.added_mass_cm = 0.5f;  // potential flow round a sphere (Lamb)
  p.buoyancy_on = true;
  p.buoyancy_mode = BuoyancyMode::kVolume;
  p.terminal_model = TerminalModel::kDragLaw;
  // k_t = 2 (Delta rho/rho_eff) |g| / U_t: the linearised drag rate at the 3 mm terminal
  // speed (docs/bubbles.md §4); U_t(3 mm) ~ 0.252 m/s, rho_eff ~ rho_w/2 -> 155 1/s.
  p.terminal_rate = 155.0f;
  p.terminal_slope = 168.0f;  // U_t(3 mm)/1.5 mm, for TerminalModel::kLinear
  p.disturbance_on = false;   // heuristic (§4.3): no physical value; scenes switch it on
  p.disturbance_accel = 0.5f;
  return p;
}

double bubble_reynolds(double speed, double d, const FluidProps& f) { return f.rho_w * speed * d / f.mu_w; }

double bubble_eotvos(double d, const FluidProps& f) { return (f.rho_w - f.rho_a) * gravity_norm(f) * d * d / f.sigma; }

double pow_0687(double x) {
  // (1 + j/16)^0.687 and 1 / (1 + j/16), j = 0..15.
  static constexpr double kC16[16] = {1, 1.0425286071106916, 1.0842808384196432, 1.1253128957134617,
                                      1.1656741856369319, 1.205408438396623, 1.2445545979762738, 1.2831475387678677,
                                      1.3212186485205633, 1.3587963070603246, 1.3959062828280611, 1.432572063953544,
                                      1.4688151366899751, 1.5046552211543558, 1.5401104721625354, 1.5751976513152075};
  static constexpr double kInv16[16] = {1, 0.94117647058823528, 0.88888888888888884, 0.84210526315789469,
                                        0.80000000000000004, 0.76190476190476186, 0.72727272727272729,
                                        0.69565217391304346, 0.66666666666666663, 0.64000000000000001,
                                        0.61538461538461542, 0.59259259259259256, 0.5714285714285714,
                                        0.55172413793103448, 0.53333333333333333, 0.5161290322580645};
  // 2^(0.687 l), l = 0..7, and 2^(0.687 * 8 h), h = -8..7: 2^(0.687 e) for e = 8h + l.
  static constexpr double kLo8[8] = {1, 1.6099322752422436, 2.5918819308666672, 4.1727543741194326,
                                     6.7178519435531223, 10.815286664225006, 17.411879066732858, 28.031946082148025};
  static constexpr double kHi8[16] = {5.8118333220700284e-14, 2.6228533378529842e-12, 1.1836815081675959e-10,
                                      5.3418995738619093e-09, 2.4107744237215618e-07, 1.0879712809479834e-05,
                                      0.00049099637714768954, 0.022158438057491542, 1, 45.129534735500464,
                                      2036.674905442743, 91914.190890100406, 4148044.6704602065, 187199326.03994146,
                                      8448218486.9818153, 381264169661.34302};
  // Binomial coefficients C(0.687, n), n = 1..9.
  static constexpr double kB[9] = {0.68700000000000006, -0.1075155, 0.047055950499999999, -0.027210103376625001,
                                   0.018029414497351726, -0.012960144121179665, 0.0098367493879753659,
                                   -0.0077624248607860609, 0.0063074014452142732};
  const uint64_t bits = std::bit_cast<uint64_t>(x);
  const int e = int((bits >> 52) & 0x7ff) - 1023;  // x > 0 normal: x = 2^e m, m in [1, 2)
  if ((bits >> 63) != 0 || e < -64 || e > 63) return std::pow(x, 0.687);
  const int j = int((bits >> 48) & 0xf);  // m in [1 + j/16, 1 + (j+1)/16)
  const double m = std::bit_cast<double>((bits & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL);
  const double t = (m - (1.0 + double(j) * 0.0625)) * kInv16[j];  // exact difference (Sterbenz), t < 1/16
  double s = kB[8];
  for (int n = 7; n >= 0; --n) s = kB[n] + t * s;
  const int eb = e + 64;  // 0..127 = 8 h' + l, h' = h + 8
  return (1.0 + t * s) * kC16[j] * kLo8[eb & 7] * kHi8[eb >> 3];
}

double tomiyama_drag_coefficient(double re, double eo, WaterKind water) {
  if (!(re > 0.0)) return std::numeric_limits<double>::infinity();
  const double schiller = 1.0 + 0.15 * pow_0687(re);
  const double shape = 8.0 / 3.0 * eo / (eo + 4.0);
  if (water == WaterKind::kClean) return std::max(std::min(16.0 / re * schiller, 48.0 / re), shape);
  return std::max(24.0 / re * schiller, shape);
}

double bubble_morton(const FluidProps& f) {
  const double mu2 = f.mu_w * f.mu_w;
  return gravity_norm(f) * mu2 * mu2 * (f.rho_w - f.rho_a) / (f.rho_w * f.rho_w * f.sigma * f.sigma * f.sigma);
}

double grace_shape_drag_coefficient(double eo, double m, double mu_w) {
  const double m149 = std::pow(m, -0.149);
  const double h = 4.0 / 3.0 * eo * m149 * std::pow(mu_w / 0.0009, -0.14);
  if (!(h > 2.0)) return 0.0;
  const double j = h <= 59.3 ? 0.94 * std::pow(h, 0.757) : 3.42 * std::pow(h, 0.441);
  const double re_t = m149 * (j - 0.857);
  return 4.0 / 3.0 * eo * std::sqrt(eo / m) / (re_t * re_t);
}

DragKEvaluator::DragKEvaluator(const BubblePreset& p)
    : constant_(p.drag_law == DragLaw::kConstant),
      grace_(p.shape_drag == ShapeDrag::kGrace),
      morton_(bubble_morton(p.fluid)),
      mu_w_(p.fluid.mu_w),
      drag_k_(double(p.drag_k)),
      re_per_speed_d_(p.fluid.rho_w / p.fluid.mu_w),
      eo_per_d2_((p.fluid.rho_w - p.fluid.rho_a) * gravity_norm(p.fluid) / p.fluid.sigma),
      k_per_cd_(0.5 * p.fluid.rho_w * kPi),
      water_(p.water) {}

double drag_k_for(double r, double speed, const BubblePreset& p) { return DragKEvaluator(p)(r, speed); }

float effective_mass(float r, const BubblePreset& p) {
  return float((p.fluid.rho_a + double(p.added_mass_cm) * p.fluid.rho_w) * double(bubble_volume(r)));
}

Vec3f disturbance_force(uint64_t seed, uint64_t bubble_id, uint64_t step, float accel, float m_eff) {
  const uint64_t key = mix64(mix64(mix64(seed) ^ bubble_id) ^ step);
  Pcg32 rng(key, bubble_id);
  const float a = accel * m_eff;
  const float x = symmetric_uniform(rng);
  const float y = symmetric_uniform(rng);
  const float z = symmetric_uniform(rng);
  return Vec3f{x, y, z} * a;
}

double terminal_speed_for_radius(double r, const BubblePreset& p) {
  if (p.terminal_model == TerminalModel::kLinear) return double(p.terminal_slope) * r;
  return terminal_velocity(2.0 * r, p);
}

double terminal_velocity(double d, const BubblePreset& p) {
  BUBBLES_CHECK_GT(d, 0.0);
  const double r = 0.5 * d;
  const double f_b = (p.fluid.rho_w - p.fluid.rho_a) * gravity_norm(p.fluid) * kPi * d * d * d / 6.0;
  // excess(U) = drag(U) - buoyancy, monotonically increasing in U (docs/bubbles.md §3).
  auto excess = [&](double u) { return drag_k_for(r, u, p) * r * r * u * u - f_b; };
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 60 && excess(hi) < 0.0; ++i) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-13 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (excess(mid) < 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double mendelson_velocity(double d, const FluidProps& f) {
  return std::sqrt(2.0 * f.sigma / (f.rho_w * d) + gravity_norm(f) * d / 2.0);
}

void add_bubble_coupling_forces(BubbleParticles& p, const BubbleCouplingInputs& in, const BubblePreset& preset,
                                ForceWrite mode) {
  const size_t n = p.size();
  BUBBLES_CHECK_EQ(in.u.size(), n);
  BUBBLES_CHECK(!preset.lift_on || in.omega.size() == n);
  BUBBLES_CHECK(in.lone.empty() || in.lone.size() == n);
  BUBBLES_CHECK(in.ids.empty() || in.ids.size() == n);
  const BubbleCouplingForce force(preset);
  parallel_for(int64_t(n), [&](int64_t i) {
    const size_t k = size_t(i);
    const bool lone = in.lone.empty() || in.lone[k] != 0;
    const uint64_t id = in.ids.empty() ? uint64_t(k) : uint64_t(in.ids[k]);
    Vec3f f = force(p.radius[k], p.velocity(k), in.u[k], preset.lift_on ? in.omega[k] : Vec3f{}, lone, id, in.seed,
                    in.step);
    if (mode == ForceWrite::kAdd) f += p.force(k);
    p.set_force(k, f);
  });
}

}  // namespace bubbles
