#pragma once
/// Timings of the grid kernel family for `bubbles bench kernels` (issue 6).
#include <vector>

#include "sim/vulkan/kernel_bench.h"

namespace bubbles::gpu {

/// Times advect_velocity (semi-Lagrangian and MacCormack with the surface fallback),
/// advect_cell_field (MacCormack with open-wall air), extrapolate_velocity (4 rings, from
/// a restored mask each call), apply_forces, max_speed and the viscosity family
/// (cell_viscosity; viscosity_apply: one operator application, its set-up included;
/// viscosity_solve_<N>_iter: a whole implicit solve from a fresh u* with water, 1e-3 Pa s,
/// free surface, N its CG iterations; ViscositySolver / DeviceViscositySolver, the latter
/// needing shaderFloat64) on a 128^3 grid and (when
/// opts.large) a 256x128x128 one (timed once), on synthetic sloshing-water inputs:
/// the CPU functions when ctx == nullptr, else the device kernels (record + submit per
/// call). KernelTiming::bytes is the least traffic of a call (each array read or written
/// once; the viscosity rows count what the device call moves; see grid_bench.cpp).
std::vector<KernelTiming> bench_grid_kernels(Context* ctx, const KernelBenchOptions& opts);

}  // namespace bubbles::gpu
