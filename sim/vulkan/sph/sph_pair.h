#pragma once
/// SPH density and pair forces of the bubbles on the device (Hong et al. 2008 §3.2
/// eqs. (3)-(4), §4.1 eq. (7), §4.2 eq. (8)), mirroring sim/sph/sph_forces.h:
/// compute_sph_density, compute_sph_pair_forces and compute_sph_forces_sorted. GATHERS:
/// one thread per sorted slot sums its particle's neighbours in the visit order of
/// NeighborGrid::for_each_neighbor (ascending cell, ascending particle index), in double,
/// and writes only that particle's outputs; no float atomics, so results are identical
/// run to run. The per-pair formulas are the CPU reference kernels' (pressure_pair_scalar,
/// cohesion_pair_scalar, vorticity_pair_force_u) in the same operation order, without
/// fused multiply-adds. Every launcher records into the Stream and does not submit.
///
/// Index space: particle n in [0, b.count); the grid must have been built from b's
/// current positions. Units SI (m, kg, kg/m^3, Pa, N, 1/s).
#include <cstdint>

#include "sim/sph/sph_forces.h"
#include "sim/vulkan/device_bubbles.h"
#include "sim/vulkan/sph/sph_neighbor_grid.h"
#include "sim/vulkan/vulkan_context.h"

namespace bubbles::gpu {

/// compute_sph_density on the device: rho_i = sum_j m_j W_poly6(|x_i - x_j|, h_i), self
/// term included, h_i = support_scale r_i, uncapped; P_i = pressure_k rho_i. Writes
/// b[Density], b[Pressure].
void sph_density(Stream& s, DeviceBubbles& b, const DeviceNeighborGrid& grid, const SphForceParams& prm);

/// The density of compute_sph_forces_sorted: each particle's neighbour list is the
/// particles within radius (m, > 0: the pair query radius) in visit order, with at most
/// prm.max_neighbors others (the first ones; <= 0: no cap); the density sums the list's
/// entries within h_i and always the self term. Equals sph_density when no list is capped.
void sph_density_capped(Stream& s, DeviceBubbles& b, const DeviceNeighborGrid& grid, const SphForceParams& prm,
                        float radius);

/// Pair forces: for every particle i the enabled terms over its neighbours j != i within
/// radius (m, > 0, >= sph_interaction_radius_for(r_max, prm)): pressure (eq. 4),
/// cohesion (eq. 8), vorticity confinement (eq. 7, pairs |x_ij| < max(h_i, h_j), omega
/// measured at the pair's mass centre, normalised); coincident particles exert none.
/// Needs b[Density], b[Pressure] (sph_density or sph_density_capped). omega_xyz: 3 floats
/// (1/s) per particle (x, y, z of particle n at 3n..3n+2), may be nullptr when vorticity
/// is off. The neighbour list is capped as in compute_sph_forces_sorted when
/// prm.max_neighbors > 0 (the (cap+1)-th other and everything after it are ignored);
/// <= 0 gives compute_sph_pair_forces. Writes b[FX], b[FY], b[FZ] (replaced or added per
/// mode: float(double(f) + sum)). others (uint per particle, or nullptr): others[n] =
/// OTHER particles in n's list (coincident included, up to the cap). capped_count (one
/// uint): set to the number of particles whose list the cap truncated (the stream fills
/// it with 0 first).
void sph_pair_forces(Stream& s, DeviceBubbles& b, const DeviceNeighborGrid& grid, const Buffer* omega_xyz,
                     const SphForceParams& prm, ForceWrite mode, float radius, Buffer* others, Buffer& capped_count);

/// compute_sph_forces_sorted on the device: sph_density_capped then sph_pair_forces with
/// the same radius, others and capped_count.
void sph_forces_sorted(Stream& s, DeviceBubbles& b, const DeviceNeighborGrid& grid, const Buffer* omega_xyz,
                       const SphForceParams& prm, ForceWrite mode, float radius, Buffer* others,
                       Buffer& capped_count);

}  // namespace bubbles::gpu
