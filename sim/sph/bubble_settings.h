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
  uint64_t seed = 1;         ///< scene seed: emitters and disturbance
  std::vector<BubbleEmitter> emitters;
};

}  // namespace bubbles
