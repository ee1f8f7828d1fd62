#pragma once
/// `bubbles bench sph`: timing of SPH bubble substeps (issue 4, "Performance") at a few
/// bubble counts, phase by phase, through BubbleSystem::advance on a realistic state
/// (docs/performance.md, SPH section):
///   - a 128^3 grid (dx = 1 cm, as scenes/rising_bubbles_small.toml), water everywhere
///     below y = 0.9 L (phi = y - 0.9 L), closed
///     walls, no obstacle; an ABC (Arnold-Beltrami-Childress) velocity field of amplitude
///     0.1 m/s on the MAC faces (divergence-free analytically; its curl is nonzero, so lift
///     and vorticity confinement act), normal faces on the walls zeroed;
///   - N bubbles with radii uniform in [0.3, 0.8) dx (the scene default), uniform in a
///     centred box of N / per_cell cells (a dense plume; 1.5 bubbles per cell by default)
///     sitting 4 cells above the floor, each starting at the water velocity there;
///   - every term on: pressure (k = 1), cohesion (k = 1e-10), vorticity confinement
///     (eps = 1e-6), drag (Tomiyama), lift, volume buoyancy, disturbance (cohesion and
///     eps are 10x below the small scene's: at 1.5 bubbles per cell those make the
///     cloud collapse/spin up to m/s within a few steps, which is no state to time);
///   - each grid step forced to `substeps` substeps (min = max substeps, CFL off).
/// One untimed warm-up advance(), then `repeats` timed advance() calls; phases from
/// BubbleSystem::set_phase_times, averaged per substep (sub_*) or per grid step (step_*).
#include <cstddef>
#include <vector>
#include <nlohmann/json.hpp>
#include "sim/sph/bubble_particles.h"

namespace bubbles {

/// Knobs of run_sph_bench.
struct SphBenchOptions {
  std::vector<size_t> counts{10000, 100000, 1000000};  ///< bubble counts to time
  int repeats = 3;          ///< timed grid steps (advance calls) per count
  int substeps = 10;        ///< substeps per grid step (forced)
  int grid = 128;           ///< cells per axis of the cubic grid
  float per_cell = 1.5f;    ///< bubbles per cell in the occupied box
  float dt_grid = 1.0f / 60.0f;  ///< grid step (s)
  bool self_induced = true;      ///< BubbleSystemSettings::self_induced_correction
};

/// Runs the benchmark. Returns {cpu_model, threads, settings{...}, counts: [{bubbles,
/// bubbles_end, box_cells, substeps, grid_steps, neighbors_mean, density_neighbors_mean,
/// mean_speed_m_s (after the run), neighbor_capped, slip_capped, substep_ms (mean of the
/// sub_* phases per substep), ns_per_bubble (substep_ms per bubble), step_overhead_ms (the
/// step_* phases per grid step), advance_best_ms (best wall time of one advance),
/// cpu_ms_per_advance (process CPU time of all threads per timed advance), phases_ms:
/// {name: ms per substep or per grid step}}, ...]}.
nlohmann::json run_sph_bench(const SphBenchOptions& options);

/// The benchmark's bubble plume: `count` bubbles uniformly at random (fixed seed) in a box
/// of count / per_cell cells of edge dx (m), centred in x and z of a res^3 domain at the
/// origin, 4 cells above its floor; radii uniform in [0.3, 0.8] dx, air mass, at rest.
/// The CPU bench above and the Vulkan SPH benches use the same plume.
BubbleParticles sph_bench_plume(size_t count, int res, float dx, float per_cell);

}  // namespace bubbles
