#ifndef BUBBLES_SHADERS_LAYOUT_SPH_H
#define BUBBLES_SHADERS_LAYOUT_SPH_H
/// Host/device layout of the sph kernels (included by shaders/layout.h; same rules).
#ifdef __cplusplus
namespace bubbles::gpu {
#endif

/// Cells of at most this many particles are sorted by one thread (insertion sort, as the
/// CPU's NeighborGrid); larger ones by a workgroup (merge sort) in sph_neighbor_sort_big.
#define BUBBLES_SPH_SMALL_CELL 32
/// Workgroups of sph_neighbor_sort_big; each loops over the crowded cells g, g + this, ...
#define BUBBLES_SPH_BIG_SORT_GROUPS 64

/// The neighbour grid as its kernels see it (mirror of NeighborGrid's state): lower
/// corner of cell (0,0,0) (world m), 1 / cell size (1/m) computed on the host as the CPU
/// does, cells per axis, particle count n.
struct GpuSphGrid {
  float ox, oy, oz;
  float inv_cell;
  int nx, ny, nz;
  uint n;
};
#define BUBBLES_GPU_SPH_GRID_BYTES 32
BUBBLES_GPU_ASSERT_SIZE(GpuSphGrid, BUBBLES_GPU_SPH_GRID_BYTES)
BUBBLES_GPU_ASSERT_OFFSET(GpuSphGrid, inv_cell, 12)
BUBBLES_GPU_ASSERT_OFFSET(GpuSphGrid, n, 28)

/// A 1-D pass over n elements (scan, scatter, sort, gather).
struct GpuSphCount {
  uint n;
  uint pad0, pad1, pad2;
};
#define BUBBLES_GPU_SPH_COUNT_BYTES 16
BUBBLES_GPU_ASSERT_SIZE(GpuSphCount, BUBBLES_GPU_SPH_COUNT_BYTES)

/// Density pass (compute_sph_density / the density of compute_sph_forces_sorted).
/// cap = 0xffffffff: uncapped, each particle queries radius h_i (as compute_sph_density);
/// else the neighbour list is the particles within `radius` (m), at most cap others in
/// visit order, and the density sums the list entries within h_i. c_poly6 = 315/(64 pi).
struct GpuSphDensity {
  GpuSphGrid grid;
  float support_scale;  ///< h_i = support_scale r_i
  float pressure_k;     ///< P = k rho (m^2/s^2)
  float radius;         ///< pair query radius (m), used when capped
  float c_poly6;        ///< 315/(64 pi), rounded on the host as the CPU's constant
  uint cap;             ///< max others per list, 0xffffffff = none
  uint pad0, pad1, pad2;
};
#define BUBBLES_GPU_SPH_DENSITY_BYTES 64
BUBBLES_GPU_ASSERT_SIZE(GpuSphDensity, BUBBLES_GPU_SPH_DENSITY_BYTES)
BUBBLES_GPU_ASSERT_OFFSET(GpuSphDensity, support_scale, 32)
BUBBLES_GPU_ASSERT_OFFSET(GpuSphDensity, cap, 48)

/// Flags of GpuSphPair::flags.
#define BUBBLES_SPH_PRESSURE 1u
#define BUBBLES_SPH_COHESION 2u
#define BUBBLES_SPH_VORTICITY 4u
#define BUBBLES_SPH_ADD 8u      ///< ForceWrite::kAdd (else overwrite)
#define BUBBLES_SPH_OTHERS 16u  ///< write others[n]

/// Pair-force pass (compute_sph_pair_forces / compute_sph_forces_sorted).
struct GpuSphPair {
  GpuSphGrid grid;
  float support_scale;  ///< h = support_scale r
  float radius;         ///< pair query radius (m)
  float cohesion_k;     ///< eq. (8) k (N m^6/kg)
  float vorticity_eps;  ///< eq. (7) epsilon (N m^3/kg)
  float omega_min;      ///< |omega| threshold (1/s)
  float c_spiky;        ///< 45/pi
  float c_coh;          ///< 3/(4 pi)
  uint cap;             ///< max others per list, 0xffffffff = none
  uint flags;           ///< BUBBLES_SPH_* bits
  uint pad0, pad1, pad2;
};
#define BUBBLES_GPU_SPH_PAIR_BYTES 80
BUBBLES_GPU_ASSERT_SIZE(GpuSphPair, BUBBLES_GPU_SPH_PAIR_BYTES)
BUBBLES_GPU_ASSERT_OFFSET(GpuSphPair, support_scale, 32)
BUBBLES_GPU_ASSERT_OFFSET(GpuSphPair, cap, 60)
BUBBLES_GPU_ASSERT_OFFSET(GpuSphPair, flags, 64)

#ifdef __cplusplus
}  // namespace bubbles::gpu
#endif
#endif
