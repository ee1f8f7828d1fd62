#ifndef BUBBLES_SHADERS_LAYOUT_LEVELSET_H
#define BUBBLES_SHADERS_LAYOUT_LEVELSET_H
/// Host/device layout of the levelset kernels (included by shaders/layout.h; same rules).
/// Wrappers: sim/vulkan/levelset/ (reinitializer.h, device_particle_level_set.h,
/// particle_binning.h; the scan is sim/vulkan/scan.h).
#ifdef __cplusplus
namespace bubbles::gpu {
#endif

/// Elements one workgroup of the prefix scan covers (4 per thread of BUBBLES_LOCAL_1D).
/// Key of a particle that takes no part in a binning (ParticleBinning).
#define BUBBLES_BIN_NONE 0xffffffffu
/// Local size of the plane kernels of the fast sweeping (x: along j', y: along k').
#define BUBBLES_PLANE_LOCAL_X 32
#define BUBBLES_PLANE_LOCAL_Y 8

/// Binning passes: n keys, cells bins (count / scatter / sort over bins).
struct GpuBinParams {
  uint n;
  uint cells;
  uint pad0, pad1;
};
#define BUBBLES_GPU_BIN_PARAMS_BYTES 16
BUBBLES_GPU_ASSERT_SIZE(GpuBinParams, BUBBLES_GPU_BIN_PARAMS_BYTES)

/// Reinitialisation (sim/levelset/reinitialize.cpp). One hyperplane of one sweep:
/// cells with i' + j' + k' == plane, where i' = i for dir_x > 0 else nx-1-i (same for
/// j', k'); threads cover j' in [j0, j0+nj), k' in [k0, k0+nk). far = band_cells dx (m),
/// h = dx (m), min_step = h / sqrt(D) (m), limit = min(far, 4 dx) (m, second order),
/// round: the first-order round (0..3), -1 for the second-order round; a first-order
/// round runs for a sign only where the previous round of that sign changed something
/// (flags[8]: sign (0 neg, 1 pos) * 4 + round).
struct GpuReinitParams {
  GpuGrid grid;
  int plane;
  int dir_x, dir_y, dir_z;
  int j0, k0, nj, nk;
  int round;
  int active_x, active_y, active_z;
  float far;
  float h;
  float min_step;
  float limit;
};
#define BUBBLES_GPU_REINIT_PARAMS_BYTES 96
BUBBLES_GPU_ASSERT_SIZE(GpuReinitParams, BUBBLES_GPU_REINIT_PARAMS_BYTES)
BUBBLES_GPU_ASSERT_OFFSET(GpuReinitParams, plane, 32)
BUBBLES_GPU_ASSERT_OFFSET(GpuReinitParams, round, 64)
BUBBLES_GPU_ASSERT_OFFSET(GpuReinitParams, far, 80)

/// Particle level set kernels (sim/levelset/particle_level_set.cpp): n particles;
/// keep_* = 1 on active axes, 0 on inactive ones (advection); dt (s); r_min, r_max (m);
/// factor: escape threshold in radii; sign: 0 both signs, else only that sign (+-1);
/// flag: air_particles_correct (correct) / drop_particles_leaving_domain (advect).
struct GpuPlsParams {
  GpuGrid grid;
  uint n;
  int active_x, active_y, active_z;
  float keep_x, keep_y, keep_z;
  float dt;
  float r_min, r_max;
  float factor;
  int sign;
  int flag;
  uint pad0, pad1, pad2;
};
#define BUBBLES_GPU_PLS_PARAMS_BYTES 96
BUBBLES_GPU_ASSERT_SIZE(GpuPlsParams, BUBBLES_GPU_PLS_PARAMS_BYTES)
BUBBLES_GPU_ASSERT_OFFSET(GpuPlsParams, n, 32)
BUBBLES_GPU_ASSERT_OFFSET(GpuPlsParams, dt, 60)
BUBBLES_GPU_ASSERT_OFFSET(GpuPlsParams, flag, 80)

/// Reseeding (ParticleLevelSet::reseed) on the device: n threads (particles, buckets or
/// candidate slots, as the kernel says); cells = nx ny nz; ppc particles per cell and sign;
/// iterations = attraction tries; kept = particles kept (offset of the new ones);
/// total = candidate slots; seed_lo/hi = the 64-bit Pcg32 seed mix64(seed ^
/// mix64(generation)) (pls_rng_seed); far = band + half a cell diagonal (m), half_diag (m),
/// b_min, b_max = the attraction goal's range (m), r_min, r_max (m).
struct GpuPlsReseedParams {
  GpuGrid grid;
  uint n;
  uint cells;
  int active_x, active_y, active_z;
  int ppc;
  int iterations;
  uint kept;
  uint total;
  uint seed_lo, seed_hi;
  float far;
  float half_diag;
  float b_min, b_max;
  float r_min, r_max;
  uint pad0, pad1, pad2;
};
#define BUBBLES_GPU_PLS_RESEED_PARAMS_BYTES 112
BUBBLES_GPU_ASSERT_SIZE(GpuPlsReseedParams, BUBBLES_GPU_PLS_RESEED_PARAMS_BYTES)
BUBBLES_GPU_ASSERT_OFFSET(GpuPlsReseedParams, n, 32)
BUBBLES_GPU_ASSERT_OFFSET(GpuPlsReseedParams, seed_lo, 68)
BUBBLES_GPU_ASSERT_OFFSET(GpuPlsReseedParams, far, 76)
BUBBLES_GPU_ASSERT_OFFSET(GpuPlsReseedParams, r_max, 96)

/// One escaped particle as take_escaped returns it: world position (m), radius (m),
/// sign (+-1).
struct GpuEscapedParticle {
  float x, y, z;
  float radius;
  int sign;
};
#define BUBBLES_GPU_ESCAPED_PARTICLE_BYTES 20
BUBBLES_GPU_ASSERT_SIZE(GpuEscapedParticle, BUBBLES_GPU_ESCAPED_PARTICLE_BYTES)

#ifdef __cplusplus
}  // namespace bubbles::gpu
#endif
#endif
