#pragma once
/// Per-bubble coupling forces between a bubble particle and the water it sits in (Hong et
/// al. 2008, "Bubbles Alive": §3.3 drag eq. (5) and lift eq. (6), §4.3 random disturbance
/// of lone bubbles, §4.4 buoyancy and its terminal-velocity alternative), plus a
/// physically calibrated preset (derivation: docs/bubbles.md).
///
/// Index space: one bubble at a time (pure per-element kernels, STYLE 4); the launcher
/// add_bubble_coupling_forces runs them over particle n in [0, p.size()).
/// Units SI: m, s, kg, N. v_rel = v - u is the bubble velocity v (m/s) minus the water
/// velocity u (m/s) interpolated at the bubble; omega = curl u (1/s).
///
/// Force convention (as sph_forces.h): every function returns a force in newtons; the
/// integrator uses a = F / m_eff with m_eff = effective_mass(r, preset) (air mass plus
/// the added mass of the displaced water, see effective_mass). Buoyancy here is the NET
/// vertical force (displaced water weight minus the air's own weight), so the integrator
/// must NOT add gravity to bubbles separately.
#include <algorithm>
#include <cstdint>
#include <span>
#include "sim/core/vec.h"
#include "sim/sph/bubble_particles.h"
#include "sim/sph/sph_forces.h"

namespace bubbles {

/// Water quality for the drag law: surfactants immobilise the bubble surface
/// (contaminated, e.g. tap water: solid-sphere drag) or leave it mobile (clean, pure water).
enum class WaterKind { kClean, kContaminated };

/// How the rise is driven (§4.4).
enum class BuoyancyMode {
  kVolume,    ///< f = (rho_w - rho_a) V (-g): the physical one (paper's default).
  kTerminal,  ///< relaxation towards a terminal rise speed U_t(r) (paper's alternative).
};

/// How U_t(r) is obtained in BuoyancyMode::kTerminal.
enum class TerminalModel {
  kLinear,   ///< U_t = terminal_slope * r ("approximately proportional to r", §4.4).
  kDragLaw,  ///< U_t = terminal_velocity(2 r, preset): the drag law's own steady rise.
};

/// The deformed-bubble (shape) branch of the drag law (DragLaw::kTomiyama), docs/bubbles.md §3.1.
enum class ShapeDrag {
  kTomiyama,  ///< 8/3 Eo/(Eo + 4) in both waters (Tomiyama et al. 1998; = Mendelson's wave analogy at terminal speed).
  kGrace,     ///< contaminated: C_D,Grace (grace_shape_drag_coefficient); clean: min(8/3 Eo/(Eo + 4), C_D,Grace) where H > 2.
};

/// How k_drag of eq. (5) is obtained.
enum class DragLaw {
  kConstant,  ///< k_drag = drag_k (the paper's constant control parameter).
  kTomiyama,  ///< k_drag = C_D rho_w pi / 2 with C_D(Re, Eo) of Tomiyama et al. 1998.
};

/// Material constants of water and air (SI; water at 20 C).
struct FluidProps {
  double rho_w = 998.0;     ///< water density (kg/m^3)
  double rho_a = 1.2;       ///< air density (kg/m^3)
  double mu_w = 1.0e-3;     ///< water dynamic viscosity (Pa s)
  double sigma = 0.0728;    ///< air-water surface tension (N/m)
  Vec3f gravity{0.0f, -9.81f, 0.0f};  ///< gravitational acceleration (m/s^2), y up as in scenes; "up" is -gravity
};

/// Every coefficient of the per-bubble coupling forces. Each term has its own switch.
struct BubblePreset {
  FluidProps fluid;
  WaterKind water = WaterKind::kContaminated;

  bool drag_on = true;                 ///< drag, eq. (5)
  DragLaw drag_law = DragLaw::kTomiyama;
  float drag_k = 0.0f;                 ///< constant k_drag (kg/m^3) for DragLaw::kConstant
  /// Shape branch of DragLaw::kTomiyama. Default kGrace: the contaminated-system
  /// ellipsoidal-regime correlation recast as a drag coefficient, and a clean bubble never
  /// dragged more than a contaminated one (docs/bubbles.md §3.1). No scene key yet.
  ShapeDrag shape_drag = ShapeDrag::kGrace;

  bool lift_on = true;                 ///< lift, eq. (6)
  float lift_cl = 0.5f;                ///< C_L (dimensionless); k_lift = C_L rho_w (kg/m^3)

  float added_mass_cm = 0.5f;          ///< added-mass coefficient C_m of a sphere (dimensionless)

  bool buoyancy_on = true;             ///< buoyancy, §4.4
  BuoyancyMode buoyancy_mode = BuoyancyMode::kVolume;
  TerminalModel terminal_model = TerminalModel::kDragLaw;
  float terminal_slope = 168.0f;       ///< U_t / r (1/s) for TerminalModel::kLinear
  float terminal_rate = 155.0f;        ///< k_t (1/s): relaxation rate towards U_t

  bool disturbance_on = false;         ///< random disturbance of lone bubbles, §4.3
  float disturbance_accel = 0.5f;      ///< amplitude (m/s^2): each component of a/m_eff in [-A, A]

  /// The physically calibrated preset (docs/bubbles.md): Tomiyama drag for the given
  /// water, C_L = 0.5 (Auton 1987), C_m = 0.5, volume buoyancy, disturbance off.
  static BubblePreset physical(WaterKind water = WaterKind::kContaminated);

  /// k_lift of eq. (6) (kg/m^3): C_L rho_w.
  float lift_k() const { return float(double(lift_cl) * fluid.rho_w); }
};

// ---- drag law (double; Tomiyama, Kataoka, Zun & Sakaguchi 1998, JSME Int. J. B 41:472) --

/// Bubble Reynolds number rho_w |v_rel| d / mu_w (dimensionless); |v_rel| in m/s, d in m.
double bubble_reynolds(double speed, double d, const FluidProps& f);
/// Eotvos number (rho_w - rho_a) |g| d^2 / sigma (dimensionless), d in m.
double bubble_eotvos(double d, const FluidProps& f);
/// x^0.687 (the Schiller-Naumann exponent) without libm: x = 2^e m, m in [1, 2) split at
/// 1 + j/16, (1 + j/16)^0.687 and 2^(0.687 e) from tables, the rest by the binomial
/// series of (1 + t)^0.687, 0 <= t < 1/16, to degree 9 (truncation < 6e-15 relative).
/// Within 1e-13 relative of std::pow for x in [2^-64, 2^64) (test Pow0687MatchesStdPow);
/// std::pow outside that range (and for x <= 0, NaN, inf).
double pow_0687(double x);
/// Tomiyama et al. 1998 single-bubble drag coefficient C_D (dimensionless):
///   clean:        max(min(16/Re (1 + 0.15 Re^0.687), 48/Re), 8/3 Eo/(Eo + 4))
///   contaminated: max(24/Re (1 + 0.15 Re^0.687), 8/3 Eo/(Eo + 4))
/// Re > 0 required (returns +inf at Re <= 0).
double tomiyama_drag_coefficient(double re, double eo, WaterKind water);
/// Morton number g mu_w^4 (rho_w - rho_a) / (rho_w^2 sigma^3) (dimensionless).
double bubble_morton(const FluidProps& f);
/// Drag coefficient of a deformed bubble in contaminated water from Grace, Wairegi &
/// Nguyen 1976 (Clift, Grace & Weber 1978, eqs. 7-4..7-6): with H = 4/3 Eo M^-0.149
/// (mu_w / 0.0009 Pa s)^-0.14, J = 0.94 H^0.757 (2 < H <= 59.3) or 3.42 H^0.441 (H > 59.3)
/// and the terminal Reynolds number Re_T = M^-0.149 (J - 0.857), the drag that balances
/// buoyancy at Re_T: C_D = 4/3 Eo^(3/2) M^(-1/2) / Re_T^2 (= 4/3 Delta rho g d/(rho_w U^2)).
/// A function of Eo (the bubble size) only, as Tomiyama's shape branch. 0 for H <= 2
/// (spherical regime of the correlation: the rigid-sphere branch alone applies).
/// eo: Eotvos number; m: Morton number; mu_w: Pa s.
double grace_shape_drag_coefficient(double eo, double m, double mu_w);
/// k_drag of eq. (5) (kg/m^3) for a bubble of radius r (m) moving at |v_rel| (m/s):
/// drag_k for DragLaw::kConstant, else C_D(Re, Eo) rho_w pi / 2, C_D that of
/// tomiyama_drag_coefficient with, for ShapeDrag::kGrace, the shape branch replaced by
/// C_D,Grace (contaminated: max(24/Re (1 + 0.15 Re^0.687), C_D,Grace)) or by
/// min(8/3 Eo/(Eo + 4), C_D,Grace) (clean). Then
/// |f_drag| = k_drag r^2 |v_rel|^2 = C_D (rho_w/2) |v_rel|^2 pi r^2 (the standard drag).
/// At |v_rel| = 0 the drag is zero whatever k is; returns the value at a 1e-9 m/s floor.
double drag_k_for(double r, double speed, const BubblePreset& p);

/// drag_k_for with the preset's constants (Re and Eo per metre, k per C_D) taken once:
/// for the per-bubble loops. operator()(r, speed) == drag_k_for(r, speed, preset) bitwise
/// (drag_k_for is implemented through it).
class DragKEvaluator {
 public:
  /// Takes the constants of p (copied; p may go away).
  explicit DragKEvaluator(const BubblePreset& p);
  /// k_drag (kg/m^3) for radius r (m) and slip speed (m/s); see drag_k_for.
  double operator()(double r, double speed) const { return with_shape(r, speed, shape_cd(r)); }
  /// The shape-branch C_D (dimensionless) of a bubble of radius r (m): a function of r
  /// only, so loops may hoist it out of the speed-dependent part.
  double shape_cd(double r) const {
    const double d = 2.0 * r, eo = eo_per_d2_ * d * d;
    const double tomiyama = 8.0 / 3.0 * eo / (eo + 4.0);
    if (!grace_) return tomiyama;
    const double grace = grace_shape_drag_coefficient(eo, morton_, mu_w_);
    if (water_ == WaterKind::kContaminated) return grace;
    return grace > 0.0 ? std::min(tomiyama, grace) : tomiyama;  // no cap in the correlation's spherical regime
  }
  /// k_drag (kg/m^3) at radius r (m) and speed (m/s) given shape = shape_cd(r).
  double with_shape(double r, double speed, double shape) const {
    if (constant_) return drag_k_;
    const double re = re_per_speed_d_ * std::max(speed, 1e-9) * (2.0 * r);
    const double schiller = 1.0 + 0.15 * pow_0687(re);
    const double sphere = water_ == WaterKind::kClean ? std::min(16.0 / re * schiller, 48.0 / re) : 24.0 / re * schiller;
    return k_per_cd_ * std::max(sphere, shape);
  }

 private:
  bool constant_;
  bool grace_;             // ShapeDrag::kGrace
  double morton_, mu_w_;
  double drag_k_;          // DragLaw::kConstant value (kg/m^3)
  double re_per_speed_d_;  // rho_w / mu_w (s/m^2)
  double eo_per_d2_;       // (rho_w - rho_a) |g| / sigma (1/m^2)
  double k_per_cd_;        // rho_w pi / 2 (kg/m^3)
  WaterKind water_;
};

// ---- pure per-bubble kernels (float; GLSL twins later) ---------------------------------

/// Bubble volume 4/3 pi r^3 (m^3), r in m.
inline float bubble_volume(float r) { return float((4.0 / 3.0) * 3.14159265358979323846 * double(r) * r * r); }

/// Effective inertia (kg) of a bubble of radius r (m): m_eff = (rho_a + C_m rho_w) V.
/// The air mass alone is ~1/400 of the added mass of the water that must be accelerated
/// with the bubble (docs/bubbles.md §2); using it would make the drag relaxation time
/// ~1e-5 s and the equations absurdly stiff.
float effective_mass(float r, const BubblePreset& p);

/// Drag, eq. (5), in N: f = -k_drag r^2 |v_rel| v_rel, k_drag in kg/m^3, r in m.
inline Vec3f drag_force(Vec3f v_rel, float r, float k_drag) {
  return v_rel * (-k_drag * r * r * length(v_rel));
}

/// Lift, eq. (6), in N: f = -k_lift V (v_rel x omega), k_lift in kg/m^3, V in m^3,
/// omega in 1/s. With k_lift = C_L rho_w this is the Auton (1987) lift
/// C_L rho_w V (u - v) x omega. Perpendicular to both v_rel and omega.
inline Vec3f lift_force(Vec3f v_rel, Vec3f omega, float V, float k_lift) {
  return cross(v_rel, omega) * (-k_lift * V);
}

/// Volume buoyancy (net of the air's weight), §4.4, in N: (rho_w - rho_a) V (-g).
inline Vec3f buoyancy_force(float V, float rho_w, float rho_a, Vec3f gravity) {
  return gravity * (-(rho_w - rho_a) * V);
}

/// Terminal-velocity buoyancy, §4.4 alternative, in N, along the unit vector up:
///   f = [ F_drag(U_t) + k_t m_eff (U_t - v_up) ] up,
/// v_up = v_rel . up (m/s), U_t (m/s), k_t (1/s), m_eff (kg), drag_at_ut (N) the drag
/// magnitude at speed U_t when drag is on (0 when off). The F_drag(U_t) term makes
/// v_up = U_t the steady rise in still water whether drag is on or off.
inline Vec3f terminal_force(float v_up, float u_t, float k_t, float m_eff, float drag_at_ut, Vec3f up) {
  return up * (drag_at_ut + k_t * m_eff * (u_t - v_up));
}

/// Zero-mean random disturbance force (N), §4.3, reproducible: a function of (seed,
/// bubble id, step) only (Pcg32 keyed by a hash of the three). Each component is
/// m_eff * accel * xi, xi uniform on the symmetric set {(k + 1/2) 2^-23 - 1, k < 2^24}
/// (mean exactly 0, variance ~1/3). accel in m/s^2, m_eff in kg.
Vec3f disturbance_force(uint64_t seed, uint64_t bubble_id, uint64_t step, float accel, float m_eff);

/// U_t(r) (m/s) for BuoyancyMode::kTerminal (see TerminalModel).
double terminal_speed_for_radius(double r, const BubblePreset& p);

/// Steady rise speed (m/s) of a single bubble of diameter d (m) in still water, from
/// drag = volume buoyancy: k_drag(U) (d/2)^2 U^2 = (rho_w - rho_a) |g| pi d^3 / 6, solved
/// by bisection in double (the left side rises monotonically in U for every DragLaw).
double terminal_velocity(double d, const BubblePreset& p);

/// Mendelson 1967 wave-analogy rise speed (m/s): sqrt(2 sigma/(rho_w d) + |g| d/2), d in m.
double mendelson_velocity(double d, const FluidProps& f);

// ---- launcher --------------------------------------------------------------------------

/// Inputs of add_bubble_coupling_forces, all indexed by particle n in [0, p.size()).
struct BubbleCouplingInputs {
  std::span<const Vec3f> u;        ///< water velocity at each bubble (m/s); required
  std::span<const Vec3f> omega;    ///< water vorticity at each bubble (1/s); may be empty if lift is off
  std::span<const uint8_t> lone;   ///< 1 = lone bubble (gets the disturbance); empty = all lone
  std::span<const uint32_t> ids;   ///< stable bubble ids for the disturbance key; empty = index n
  uint64_t seed = 0;               ///< scene seed
  uint64_t step = 0;               ///< substep counter (disturbance key)
};

/// One bubble's coupling force (N): drag + lift + buoyancy (volume or terminal) +
/// disturbance, each per its switch in the preset, summed in that order. The preset's
/// per-run constants are taken once (construction); operator() is the per-bubble body of
/// add_bubble_coupling_forces, so a caller that fuses it into another per-bubble pass
/// (BubbleSystem's integration) gets the launcher's result bitwise.
class BubbleCouplingForce {
 public:
  explicit BubbleCouplingForce(const BubblePreset& preset)
      : pr_(preset),
        rho_w_(float(preset.fluid.rho_w)),
        rho_a_(float(preset.fluid.rho_a)),
        up_(normalize(-preset.fluid.gravity)),
        k_lift_(preset.lift_k()) {}

  /// Force on a bubble of radius r (m), velocity v (m/s), in water moving at u (m/s) with
  /// vorticity omega (1/s, read only with lift on); `lone` gives it the disturbance (§4.3),
  /// keyed by (seed, id, step).
  Vec3f operator()(float r, Vec3f v, Vec3f u, Vec3f omega, bool lone, uint64_t id, uint64_t seed,
                   uint64_t step) const {
    const float V = bubble_volume(r);
    const float m_eff = effective_mass(r, pr_);
    const Vec3f v_rel = v - u;
    Vec3f f{};
    if (pr_.drag_on) f += drag_force(v_rel, r, float(drag_k_for(r, double(length(v_rel)), pr_)));
    if (pr_.lift_on) f += lift_force(v_rel, omega, V, k_lift_);
    if (pr_.buoyancy_on) {
      if (pr_.buoyancy_mode == BuoyancyMode::kVolume) {
        f += buoyancy_force(V, rho_w_, rho_a_, pr_.fluid.gravity);
      } else {
        const double u_t = terminal_speed_for_radius(r, pr_);
        const float drag_ut = pr_.drag_on ? float(drag_k_for(r, u_t, pr_) * double(r) * r * u_t * u_t) : 0.0f;
        f += terminal_force(dot(v_rel, up_), float(u_t), pr_.terminal_rate, m_eff, drag_ut, up_);
      }
    }
    if (pr_.disturbance_on && lone) f += disturbance_force(seed, id, step, pr_.disturbance_accel, m_eff);
    return f;
  }

 private:
  const BubblePreset& pr_;
  float rho_w_, rho_a_;
  Vec3f up_;
  float k_lift_;
};

/// Per-bubble coupling force of every particle: drag + lift + buoyancy (volume or
/// terminal) + disturbance, each per its switch in preset (BubbleCouplingForce). Writes p.fx, fy, fz (replace
/// or add). Writes only particle n's own outputs; thread-count independent.
/// The water reaction of drag and lift is -(f_drag + f_lift) (the caller spreads it).
void add_bubble_coupling_forces(BubbleParticles& p, const BubbleCouplingInputs& in, const BubblePreset& preset,
                                ForceWrite mode = ForceWrite::kAdd);

}  // namespace bubbles
