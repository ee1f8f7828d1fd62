#pragma once
/// Settings of the SPH bubble driver (bubble_system.h), apart so that the scene can hold
/// them without pulling in the driver: emitters, substep limits, cap, and every force
/// coefficient (SphForceParams: pair terms; BubblePreset: coupling terms).
#include <cstdint>
#include <limits>
#include <vector>
#include "sim/core/vec.h"
#include "sim/sph/bubble_forces.h"
#include "sim/sph/sph_forces.h"

namespace bubbles {

/// A box source of bubbles (e.g. seeded at the bottom of calm water, Fig. 3).
struct BubbleEmitter {
  Vec3f lo{}, hi{};        ///< box corners (world m); positions are uniform in [lo, hi)
  float rate = 0.0f;       ///< bubbles per second; fractional counts carry over between steps
  float r_min = 0.0f;      ///< smallest radius (m)
  float r_max = 0.0f;      ///< largest radius (m); radii are uniform in r on [r_min, r_max)
  Vec3f velocity{};        ///< initial velocity (m/s)
  float start = 0.0f;      ///< emits while start <= t < end (s of simulated time)
  float end = std::numeric_limits<float>::infinity();  ///< s
};

/// Everything the bubble driver needs; the physics lives in sph and preset.
struct BubbleSystemSettings {
  SphForceParams sph;                                 ///< pair terms, eqs. (3), (4), (7), (8)
  BubblePreset preset = BubblePreset::physical();     ///< coupling terms + fluid (gravity)
  float cfl = 0.5f;          ///< a bubble moves at most cfl * (smallest radius) per substep
  int max_substeps = 64;     ///< hard cap on substeps per grid step (dt_sub grows to fit)
  int min_substeps = 1;      ///< at least this many substeps per grid step (dt_sub <= dt_grid/min)
  size_t max_bubbles = 100000;  ///< cap on live bubbles; new ones are refused beyond it
  /// Cap (m/s) on a bubble's slip speed |v - u| after each substep's velocity update;
  /// <= 0 or infinite: no cap. POLICY for runaway forces (e.g. the SPH pressure of bubbles
  /// crammed into one cell): the velocity is scaled back onto the sphere |v - u| =
  /// max_slip_speed and the removed momentum goes to the water with the drag/lift
  /// reaction, so the exchange stays exact and the bubbles' kinetic energy stays below
  /// sum 1/2 m_eff (|u|_max + max_slip_speed)^2. Default 2 m/s: air bubbles in water rise
  /// at <= 0.35 m/s up to d ~ 2 cm and spherical caps at 0.71 sqrt(g d) (0.7 m/s at 10 cm;
  /// Clift, Grace & Weber 1978), so the cap is ~3-6x any steady physical slip; it does
  /// trigger for a bubble born at rest in water faster than the cap (first substep only).
  /// BubbleStepStats::slip_capped counts it.
  float max_slip_speed = 2.0f;
  /// The substeps see the water's answer to the reactions already given this grid step
  /// (reaction_feedback.h) and take drag implicitly against the water mass their own
  /// impulse moves. Off: the water is frozen for the whole grid step (the paper's literal
  /// scheme), which is unstable once a bubble outweighs its stencil's water.
  bool water_feedback = true;
  /// Drag and lift see the water without the bubble's own disturbance (self_induced.h,
  /// docs/bubbles.md §7): its recent reactions, tracked per bubble, are turned into the
  /// velocity they induce at the bubble and subtracted from the sampled u (weighted by
  /// 1 - lambda, lambda = min(1, m_eff/M) as in the water feedback). Needs water_feedback
  /// (the one-way scheme has no own disturbance within the step to remove, and a water
  /// reset by the caller none at all). Off: only the own impulse of the current grid step
  /// at the bubble's current stencil is discounted (the scheme before this switch).
  bool self_induced_correction = true;
  uint64_t seed = 1;         ///< scene seed: emitters and disturbance
  std::vector<BubbleEmitter> emitters;
};

}  // namespace bubbles
