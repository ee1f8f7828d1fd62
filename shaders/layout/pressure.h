#ifndef BUBBLES_SHADERS_LAYOUT_PRESSURE_H
#define BUBBLES_SHADERS_LAYOUT_PRESSURE_H
/// Host/device layout of the pressure kernels (included by shaders/layout.h; same rules).
/// Mirrors sim/grid/pressure_projection.cpp and sim/grid/multigrid.cpp. Every array is a
/// padded cell array (PaddedLayout: one ghost layer per side, x fastest) unless named a
/// face array (face_res of its axis, unpadded, like MacVelocity).
#ifdef __cplusplus
namespace bubbles::gpu {
#endif

/// Cell kinds of the projection (CellKind in pressure_projection.cpp).
#define BUBBLES_PRESSURE_WATER 0u
#define BUBBLES_PRESSURE_AIR 1u
#define BUBBLES_PRESSURE_SOLID 2u
#define BUBBLES_PRESSURE_PINNED 3u
#define BUBBLES_PRESSURE_OPEN 4u
/// Multigrid roles (PoissonCell in multigrid.h).
#define BUBBLES_POISSON_FLUID 0u
#define BUBBLES_POISSON_DIRICHLET 1u
#define BUBBLES_POISSON_NEUMANN 2u

/// Slots of the CG status buffer (doubles), the one block the host reads per iteration.
#define BUBBLES_CG_PQ 0      ///< <p, A p> of this iteration
#define BUBBLES_CG_RZ 1      ///< <z, r> of the current direction
#define BUBBLES_CG_RMAX 2    ///< ||r||_inf after the update (pinned residual included)
#define BUBBLES_CG_ALPHA 3   ///< rz / pq (0 when pq <= 0 or not finite)
#define BUBBLES_CG_BETA 4    ///< rz_new / rz
#define BUBBLES_CG_BMAX 5    ///< ||b||_inf (NaN when b holds a non-finite value)
#define BUBBLES_CG_FLAGS 6   ///< 1: coarsest Cholesky met a non-positive pivot
#define BUBBLES_CG_SLOTS 8

/// One Poisson level as its kernels see it (PoissonLevel): interior res, the colour of a
/// Gauss-Seidel pass, which axes halve to the next level, `off` = 4^-level, the per-axis
/// (dx/H_a)^2, the walls that are open (Dirichlet ghosts).
struct GpuPoissonLevel {
  int nx, ny, nz;
  int colour;         ///< Gauss-Seidel: 0 red, 1 black; 2 = first red pass from zero
  int cx, cy, cz;     ///< 1 when the axis is coarsened towards the next level
  int slab;           ///< fine level: 1 when res.z == 1 (z walls closed)
  float off;          ///< off-diagonal magnitude
  float ax, ay, az;   ///< axis coefficients (dx/H_a)^2
  int open[6];        ///< open walls -x,+x,-y,+y,-z,+z
  int mode;           ///< kernel-specific mode flag
  int pad0;
};
#define BUBBLES_GPU_POISSON_LEVEL_BYTES 80
BUBBLES_GPU_ASSERT_SIZE(GpuPoissonLevel, BUBBLES_GPU_POISSON_LEVEL_BYTES)
BUBBLES_GPU_ASSERT_OFFSET(GpuPoissonLevel, off, 32)
BUBBLES_GPU_ASSERT_OFFSET(GpuPoissonLevel, open, 48)

/// A fine/coarse level pair for the transfers and the coarse-level build.
struct GpuPoissonTransfer {
  int fnx, fny, fnz;  ///< fine interior res
  int cnx, cny, cnz;  ///< coarse interior res
  int cx, cy, cz;     ///< axes coarsened from fine to coarse
  float ax, ay, az;   ///< coarse axis coefficients (dx/H_a)^2
  int open[6];        ///< open walls (Dirichlet coarse ghosts)
};
#define BUBBLES_GPU_POISSON_TRANSFER_BYTES 72
BUBBLES_GPU_ASSERT_SIZE(GpuPoissonTransfer, BUBBLES_GPU_POISSON_TRANSFER_BYTES)
BUBBLES_GPU_ASSERT_OFFSET(GpuPoissonTransfer, ax, 36)

/// Element-wise / reduction kernels of the CG over the interior cells of the fine level.
struct GpuCgOp {
  int nx, ny, nz;
  int mode;      ///< kernel-specific: x_set for the update, copy p = z for the first <z,r>
  uint count;    ///< partials to combine (final reductions)
  float scale;   ///< pressure: rho dx / dt (Pa per m/s of scaled pressure)
  int slot;      ///< status slot a final reduction writes
  int pad0;
};
#define BUBBLES_GPU_CG_OP_BYTES 32
BUBBLES_GPU_ASSERT_SIZE(GpuCgOp, BUBBLES_GPU_CG_OP_BYTES)

/// Classification / assembly / curvature / velocity update of the projection.
struct GpuProjectionSetup {
  int nx, ny, nz;
  int axis;       ///< face kernels: the axis
  int walls[6];   ///< WallType per wall
  int slab;       ///< res.z == 1
  int has_solid;  ///< the obstacle mask holds a 1 somewhere (else it is not read)
  /// Surface tension: the double sigma dt / (rho_water dx) (m, kappa in 1/m -> scaled
  /// pressure in m/s) as its low and high 32 bits (packDouble2x32); both 0 = off.
  uint sigma_lo, sigma_hi;
  float dx;       ///< cell width (m), the curvature kernel
  int pad0;
};
#define BUBBLES_GPU_PROJECTION_SETUP_BYTES 64
BUBBLES_GPU_ASSERT_SIZE(GpuProjectionSetup, BUBBLES_GPU_PROJECTION_SETUP_BYTES)
BUBBLES_GPU_ASSERT_OFFSET(GpuProjectionSetup, sigma_lo, 48)

/// Coarsest level solve: n fluid cells, dense factor of n x n doubles.
struct GpuCoarsest {
  int nx, ny, nz;
  int variable;   ///< 0 (constant coefficients only on the device)
  float off;
  uint capacity;  ///< most cells the factor buffers hold
  int pad0, pad1;
};
#define BUBBLES_GPU_COARSEST_BYTES 32
BUBBLES_GPU_ASSERT_SIZE(GpuCoarsest, BUBBLES_GPU_COARSEST_BYTES)


/// Two-phase (variable-coefficient) kernels, pressure_tp_*.comp: a fine/coarse level pair
/// and the face axis a coarse coefficient kernel works on; the densities of the face
/// coefficients w_f = rho_water / rho_f (eqs. P3, TP1).
struct GpuTwoPhaseOp {
  int fnx, fny, fnz;  ///< fine interior res (the fine grid itself for fine-level kernels)
  int cnx, cny, cnz;  ///< coarse interior res (coarse kernels only)
  int cx, cy, cz;     ///< axes coarsened from fine to coarse
  int axis;           ///< face axis of the kernel
  float rho_water;    ///< kg/m^3
  float rho_air;      ///< kg/m^3
  int colour;         ///< smoother: 0 red, 1 black, 2 first red pass from zero
  int pad0, pad1, pad2;
};
#define BUBBLES_GPU_TWO_PHASE_OP_BYTES 64
BUBBLES_GPU_ASSERT_SIZE(GpuTwoPhaseOp, BUBBLES_GPU_TWO_PHASE_OP_BYTES)
BUBBLES_GPU_ASSERT_OFFSET(GpuTwoPhaseOp, rho_water, 40)

#ifdef __cplusplus
}  // namespace bubbles::gpu
#endif
#endif
