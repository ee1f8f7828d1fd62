#pragma once
/// Timings of the level set kernels for `bubbles bench kernels` (issue 6).
#include <vector>

#include "sim/vulkan/kernel_bench.h"

namespace bubbles::gpu {

/// Times reinitialize (band 6 cells), ParticleLevelSet::advect, ::correct and ::reseed
/// (alternately against the interface and a copy shifted by a 0.6 dx wave) on a water
/// scene (a pool filling the lower 35 % plus a drop of radius 0.15 of the height; phi
/// scaled by 1.3 before reinitialising so the sweeps have work; 8 particles per cell and
/// sign; a swirl velocity) at 128^3 and, when opts.large, 256x128x128. ctx == nullptr
/// times the CPU functions, else the device wrappers (record + submit per call).
std::vector<KernelTiming> bench_levelset_kernels(Context* ctx, const KernelBenchOptions& opts);

}  // namespace bubbles::gpu
