#pragma once
/// Timings of the per-bubble kernels (helper SPH-BUBBLE's part of the sph family) for
/// `bubbles bench kernels` (issue 6).
#include <vector>

#include "sim/vulkan/kernel_bench.h"

namespace bubbles::gpu {

/// Times, at 100k and (when opts.large, one timed call) 1M bubbles in a 128^3 grid of
/// dx = 1 cm (bubbles uniform in the central half of the domain, radii uniform in
/// [1, 3) mm, random velocities, a swirling water velocity):
///   bubble_interpolate_velocity  CPU interpolate_velocity | device interpolate_velocity
///                                (with the water feedback: u, du, 1/M)
///   bubble_interpolate_vorticity CPU interpolate_vorticity | device (omega precomputed)
///   bubble_compute_vorticity     whole 128^3 grid, both
///   bubble_substep_integrate     CPU add_bubble_coupling_forces (drag, lift, buoyancy:
///                                the substep's own integration loop is private to
///                                BubbleSystem) | device integrate (feedback + self-induced)
///   bubble_reaction_gather       CPU ReactionAccumulator::add_impulses | device
///                                add_reaction_impulses (prepare, binning, per-face gather)
///   bubble_pop_compact           CPU sample_cell flags + BubbleParticles::remove_if |
///                                device flag_popped + remove_flagged (includes its submit
///                                and count read-back); phi < 0 everywhere, so nothing pops
///                                and repeats see the same state (the device compacts all
///                                buffers regardless).
/// ctx == nullptr: the CPU functions, else the device kernels (record + submit per call).
/// KernelTiming::bytes: the least traffic of one call, every per-bubble array it needs
/// read or written once (grid arrays once where the call sweeps them; see the .cpp).
std::vector<KernelTiming> bench_sph_bubble_kernels(Context* ctx, const KernelBenchOptions& opts);

}  // namespace bubbles::gpu
