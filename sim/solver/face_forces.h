#pragma once
/// The force phase's per-face kernel (eq. 1, f term; Simulation::phase_forces): gravity
/// plus the external hook (the bubbles' drag/lift reactions, paper §3.3), the reaction
/// capped at a physical bound. GLSL twin: shaders/grid/grid_apply_forces_partials.comp.
#include <array>
#include <cstdint>
#include "sim/grid/mac_grid.h"

namespace bubbles {

/// One face's reaction acceleration e (m/s^2) clamped to [-a_max, a_max] (a_max > 0,
/// m/s^2: bubbles.max_reaction_accel, BubbleScene; in the dilute model a cell's water
/// receives about its bubbles' buoyancy rho_w g V_air, g V_air / dx^3 per unit mass, and
/// the model means nothing past an air fraction of 1); a NaN passes through (the step's finiteness check reports it). The same
/// comparisons, in the same order, as the shader.
inline float cap_reaction(float e, float a_max) {
  if (e > a_max) return a_max;
  if (e < -a_max) return -a_max;
  return e;
}

/// What apply_face_forces did.
struct FaceForcesResult {
  /// Momentum (N s, per axis) given to the water: sum over faces of face_mass dt e_capped.
  std::array<double, 3> impulse{};
  /// Faces whose |e| exceeded a_max and were clamped (an exact, order-independent count).
  int64_t capped = 0;
};

/// u_a += dt (g_a + cap_reaction(ext_a, max_accel)) on every face of component a, then
/// ext_a = 0. u, ext: face velocities (m/s) and accelerations (m/s^2), same grid;
/// gravity (m/s^2), dt (s), face_mass (kg: rho_water dx^3), max_accel (m/s^2, > 0).
/// Below the cap a face ends bitwise as u + dt (g + e) would leave it.
FaceForcesResult apply_face_forces(MacVelocity& u, MacVelocity& ext, const Vec3f& gravity, float dt,
                                   double face_mass, float max_accel);

}  // namespace bubbles
