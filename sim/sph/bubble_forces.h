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
/// Tomiyama et al. 1998 single-bubble drag coefficient C_D (dimensionless):
///   clean:        max(min(16/Re (1 + 0.15 Re^0.687), 48/Re), 8/3 Eo/(Eo + 4))
///   contaminated: max(24/Re (1 + 0.15 Re^0.687), 8/3 Eo/(Eo + 4))
/// Re > 0 required (returns +inf at Re <= 0).
double tomiyama_drag_coefficient(double re, double eo, WaterKind water);
/// k_drag of eq. (5) (kg/m^3) for a bubble of radius r (m) moving at |v_rel| (m/s):
/// drag_k for DragLaw::kConstant, else C_D(Re, Eo) rho_w pi / 2. Then
/// |f_drag| = k_drag r^2 |v_rel|^2 = C_D (rho_w/2) |v_rel|^2 pi r^2 (the standard drag).
/// At |v_rel| = 0 the drag is zero whatever k is; returns the value at a 1e-9 m/s floor.
double drag_k_for(double r, double speed, const BubblePreset& p);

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

/// Per-bubble coupling force of every particle: drag + lift + buoyancy (volume or
/// terminal) + disturbance, each per its switch in preset. Writes p.fx, fy, fz (replace
/// or add). Writes only particle n's own outputs; thread-count independent.
/// The water reaction of drag and lift is -(f_drag + f_lift) (the caller spreads it).
void add_bubble_coupling_forces(BubbleParticles& p, const BubbleCouplingInputs& in, const BubblePreset& preset,
                                ForceWrite mode = ForceWrite::kAdd);

}  // namespace bubbles
