#pragma once
/// Timings of the SPH neighbour-grid and pair kernels (helper SPH-PAIR's part of the sph
/// family) for `bubbles bench kernels` (issue 6).
#include <vector>

#include "sim/vulkan/kernel_bench.h"

namespace bubbles::gpu {

/// Times the neighbour grid build, the density (uncapped, compute_sph_density), the pair
/// forces (uncapped, compute_sph_pair_forces) and the driver's capped launcher
/// (compute_sph_forces_sorted: density + forces, default cap 128) at 100k and (when
/// opts.large, once) 1M bubbles, on the plume of `bubbles bench sph` (sim/bench/
/// sph_bench.h): a 128^3 domain of dx = 1 cm, bubbles with radii uniform in [0.3, 0.8) dx
/// uniform in a centred box of N / 1.5 cells 4 cells above the floor, every SPH term on
/// (pressure k = 1, cohesion k = 1e-10, vorticity eps = 1e-6, an ABC-like vorticity per
/// bubble); neighbour cells of the interaction radius. ctx == nullptr: the CPU functions,
/// else the device kernels (record + submit per call). KernelTiming::bytes: the least
/// traffic of one call, every per-particle array read or written once (see the .cpp).
std::vector<KernelTiming> bench_sph_pair_kernels(Context* ctx, const KernelBenchOptions& opts);

}  // namespace bubbles::gpu
