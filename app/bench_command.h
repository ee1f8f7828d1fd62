#pragma once
/// `bubbles bench projection`: timing of one pressure projection per grid size.
/// `bubbles bench sph`: timing of SPH bubble substeps per bubble count, phase by phase.
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include "sim/core/vec.h"

namespace bubbles {

/// Grid sizes `bench projection` measures when --sizes is not given (issue 2).
inline const char* kDefaultBenchSizes = "64x64x64,128x128x128,256x128x128";

/// Runs the projection benchmark (sim/bench) for `sizes` (cells), `repeats` times each.
nlohmann::json run_projection_benchmark(const std::vector<Vec3i>& sizes, int repeats);

/// The benchmark's JSON as text: its scalar fields as "key: value" lines, then one table
/// row per size (res, cells, iterations, best and median seconds, GB/s, % of triad).
std::string projection_bench_text(const nlohmann::json& result);

/// Bubble counts `bench sph` measures when --counts is not given (issue 4).
inline const char* kDefaultSphBenchCounts = "10000,100000,1000000";

/// Parses "N,N,..." (positive bubble counts; InputError otherwise).
std::vector<size_t> parse_bubble_counts(const std::string& text);

/// Runs the SPH substep benchmark (sim/bench/sph_bench.h) for `counts` bubbles, `repeats`
/// timed grid steps of `substeps` substeps each, `per_cell` bubbles per cell in the
/// occupied box.
nlohmann::json run_sph_benchmark(const std::vector<size_t>& counts, int repeats, int substeps, float per_cell);

/// The SPH benchmark's JSON as text: scalar fields as "key: value" lines, then one row per
/// bubble count (substep ms, ns per bubble, neighbours, the per-phase ms per substep) and
/// the once-per-grid-step phases.
std::string sph_bench_text(const nlohmann::json& result);

}  // namespace bubbles

namespace bubbles {

/// `bubbles bench kernels`: per-kernel time and achieved bandwidth of every Vulkan kernel
/// family built (sim/vulkan/<family>/), on `device` ("cpu": the CPU functions the kernels
/// mirror; "vulkan": the device kernels, lavapipe accepted), for the families named in
/// `families` (empty: all built). `large` adds the 256x128x128 grid and 1M bubbles.
nlohmann::json run_kernel_benchmark(const std::string& device, const std::vector<std::string>& families, int repeats,
                                    bool large);

/// The kernel benchmark's JSON as a table: family, kernel, size, ms per call, GB/s.
std::string kernel_bench_text(const nlohmann::json& result);

}  // namespace bubbles

namespace bubbles {

/// `bubbles bench step`: wall seconds per whole grid step (bubbles, advection, forces,
/// projection, extrapolation, level set, reinitialisation) of `scene_path` on `device`
/// ("cpu" or "vulkan"), with `bubbles` bubbles emitted in the first step (uniform in the
/// lower half of the domain, the scene's radii), then `steps` timed steps. Issue 6's GPU
/// goal is this on scenes/rising_bubbles.toml (128 x 256 x 128) with 100 000 bubbles.
/// `cells` > 0 replaces the scene's domain.cells (cells along x; the same box, dx =
/// extent.x / cells), so one scene measures how the step grows with the grid. The JSON
/// has each timed step's seconds and their median, and the median seconds per phase.
nlohmann::json run_step_benchmark(const std::string& scene_path, const std::string& device, int64_t bubbles,
                                  int steps, int cells = 0);

/// The step benchmark's JSON as "key: value" lines.
std::string step_bench_text(const nlohmann::json& result);

}  // namespace bubbles
