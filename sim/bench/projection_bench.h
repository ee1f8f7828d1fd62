#pragma once
/// `bubbles bench projection`: timing of one pressure projection (free surface and two-phase) at a few
/// resolutions, set against the machine's memory bandwidth measured in the same run
/// (STREAM triad), with a stated traffic model (docs/performance.md).
#include <cstddef>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include "sim/core/vec.h"

namespace bubbles {

/// STREAM triad a[n] = b[n] + s * c[n] over three arrays of doubles far larger than the
/// caches (triad_elements() each), parallel with TBB (each thread first touches the pages
/// it later streams); best of 10 passes, in GB/s (1e9 B/s), counting 24 B per element
/// (two reads, one write; write-allocate traffic not counted, as in STREAM).
double measure_triad_bandwidth_gbs();
/// Elements per triad array: 4x the reported last-level cache, clamped to [2^24, 2^27].
size_t triad_elements();
/// Same with a chosen element count per array and number of timed passes.
double measure_triad_bandwidth_gbs(size_t elements, int passes);

/// The sizes: 64^3, 128^3, 256x128x128 (cells).
std::vector<Vec3i> default_projection_bench_sizes();

/// CPU model name from /proc/cpuinfo ("unknown" when it cannot be read).
std::string cpu_model_name();

/// Times `repeats` projections (after one untimed warm-up) per size on a tank about half
/// full, with a wavy surface, a sphere obstacle and an open top; the velocity is one
/// gravity step (1/60 s) plus a fixed-seed random perturbation of +-0.1 m/s. Each size runs
/// the free-surface model and the two-phase model at density ratios 10 and 1000. Returns
/// {cpu_model, threads, l3_cache_mib, triad_array_mib, triad_gbs, bytes_model, settings, sizes: [{res, model,
/// density_ratio (null for the free surface), cells, water_cells, unknowns,
/// seconds: {best, median, repeats}, iterations, residual, converged, levels,
/// bytes_moved, achieved_gbs, fraction_of_triad}, ...]}; achieved_gbs = bytes_moved over
/// the best time (GB/s), fraction_of_triad = achieved_gbs / triad_gbs.
nlohmann::json run_projection_bench(const std::vector<Vec3i>& sizes, int repeats);

}  // namespace bubbles
