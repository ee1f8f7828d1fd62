#pragma once
/// Kernel bench of the pressure family (issue 6): the multigrid stages (smoother colour
/// pass, restriction, prolongation, whole V-cycle), the CG matrix product and dot
/// product, the level set curvature (level_set_curvature / DeviceCurvature), and the whole
/// free-surface projection without (project) and with surface tension (sigma 0.0728 N/m,
/// project_surface_tension), on a half-full tank with a sloshing
/// velocity at 128^3 and 256x128x128 (the latter only when opts.large).
#include <vector>

#include "sim/vulkan/kernel_bench.h"

namespace bubbles::gpu {

/// ctx == nullptr: the CPU functions (MultigridPreconditioner stages, PressureProjection);
/// else the device kernels, each call recorded and submitted. bytes: the traffic model of
/// docs/performance.md (each array a kernel touches counted once per pass).
std::vector<KernelTiming> bench_pressure_kernels(Context* ctx, const KernelBenchOptions& opts);

}  // namespace bubbles::gpu
