#ifndef BUBBLES_SHADERS_LAYOUT_SPH_BUBBLE_H
#define BUBBLES_SHADERS_LAYOUT_SPH_BUBBLE_H
/// Host/device layout of the per-bubble kernels of the sph family (helper SPH-BUBBLE:
/// shaders/sph/sph_bubble_*.comp, sim/vulkan/sph/sph_bubble_substep.h). Same rules as
/// shaders/layout.h (include it after layout.h). Doubles in push constants travel as two
/// uints (lo, hi word: GLSL packDouble2x32 / C++ memcpy).
#ifdef __cplusplus
namespace bubbles::gpu {
#endif

/// Floats of one bubble's scratch record (GpuBubbleScratch, a float buffer of stride 18):
/// water velocity u (m/s), feedback du (m/s), 1/M_a (1/kg), vorticity omega (1/s), own
/// impulse of this grid step (N s) and the reaction impulse of the last pass (N s).
#define BUBBLES_SCRATCH_U 0
#define BUBBLES_SCRATCH_DU 3
#define BUBBLES_SCRATCH_INV_M 6
#define BUBBLES_SCRATCH_W 9
#define BUBBLES_SCRATCH_OWN 12
#define BUBBLES_SCRATCH_J 15
#define BUBBLES_SCRATCH_FLOATS 18
struct GpuBubbleScratch {
  float u[3];
  float du[3];
  float inv_m[3];
  float w[3];
  float own[3];
  float j[3];
};
#define BUBBLES_GPU_BUBBLE_SCRATCH_BYTES 72
BUBBLES_GPU_ASSERT_SIZE(GpuBubbleScratch, BUBBLES_GPU_BUBBLE_SCRATCH_BYTES)
BUBBLES_GPU_ASSERT_OFFSET(GpuBubbleScratch, j, 60)

/// Doubles of one bubble's radius constants (a double buffer of stride 6), set on the host
/// when bubbles are added (they need libm pow / bisection): DragKEvaluator::shape_cd(r),
/// U_t(r) (m/s), drag at U_t (N; 0 when drag is off), m_eff (kg), V (m^3), 2 r (m).
#define BUBBLES_RCONST_SHAPE_CD 0
#define BUBBLES_RCONST_UT 1
#define BUBBLES_RCONST_DRAG_UT 2
#define BUBBLES_RCONST_MASS 3
#define BUBBLES_RCONST_VOLUME 4
#define BUBBLES_RCONST_DIAMETER 5
#define BUBBLES_RCONST_DOUBLES 6

/// One bubble's own-reaction trail (mirror of OwnTrail, self_induced.h): 53 words.
#define BUBBLES_TRAIL_CAP 8
struct GpuOwnTrail {
  float drift[3];
  uint count;
  uint current_from;
  float tag[3 * BUBBLES_TRAIL_CAP];
  float imp[3 * BUBBLES_TRAIL_CAP];
};
#define BUBBLES_GPU_OWN_TRAIL_BYTES 212
BUBBLES_GPU_ASSERT_SIZE(GpuOwnTrail, BUBBLES_GPU_OWN_TRAIL_BYTES)
BUBBLES_GPU_ASSERT_OFFSET(GpuOwnTrail, tag, 20)
#define BUBBLES_TRAIL_WORDS 53

/// Counters of the substep kernels (a uint buffer): slip-capped bubbles, non-finite
/// bubbles after the move, (unused slot), s_max bits.
#define BUBBLES_COUNTER_SLIP 0
#define BUBBLES_COUNTER_NONFINITE 1
#define BUBBLES_COUNTER_SMAX 3
#define BUBBLES_COUNTERS 4

/// Integrate flags (GpuBubbleIntegrate::flags).
#define BUBBLES_INT_DRAG 1
#define BUBBLES_INT_DRAG_CONSTANT 2
#define BUBBLES_INT_CLEAN 4
#define BUBBLES_INT_LIFT 8
#define BUBBLES_INT_BUOYANCY 16
#define BUBBLES_INT_TERMINAL 32
#define BUBBLES_INT_DISTURBANCE 64
#define BUBBLES_INT_FEEDBACK 128
#define BUBBLES_INT_SELF 256
#define BUBBLES_INT_SLIP_CAP 512
#define BUBBLES_INT_HAVE_OTHERS 1024

/// Per-bubble kernels over n bubbles in a grid (transfers, move, popping).
struct GpuBubblePass {
  GpuGrid grid;
  uint n;
  uint flags;       ///< sample: 1 = feedback; move: 1 = obstacles present
  float dt;         ///< s (move)
  uint pad0;
  uint d_lo, d_hi;  ///< a double: sample's 1/(rho dx^3) (1/kg)
  uint pad1, pad2;
};
#define BUBBLES_GPU_BUBBLE_PASS_BYTES 64
BUBBLES_GPU_ASSERT_SIZE(GpuBubblePass, BUBBLES_GPU_BUBBLE_PASS_BYTES)
BUBBLES_GPU_ASSERT_OFFSET(GpuBubblePass, d_lo, 48)

/// Cell-box kernels (vorticity in cells [lo, hi]).
struct GpuBubbleBox {
  GpuGrid grid;
  int lo[3];
  int pad0;
  int hi[3];
  int pad1;
};
#define BUBBLES_GPU_BUBBLE_BOX_BYTES 64
BUBBLES_GPU_ASSERT_SIZE(GpuBubbleBox, BUBBLES_GPU_BUBBLE_BOX_BYTES)

/// The substep integration (bubble_system.cpp's substep) constants.
struct GpuBubbleIntegrate {
  GpuGrid grid;
  uint n;
  uint flags;            ///< BUBBLES_INT_*
  float dt;              ///< substep (s)
  float inv_cell_mass;   ///< 1 / (rho_w dx^3) (1/kg), float
  float k_lift;          ///< C_L rho_w (kg/m^3)
  float slip_max;        ///< m/s
  float k_t;             ///< terminal relaxation rate (1/s)
  float dist_accel;      ///< disturbance amplitude (m/s^2)
  float drho;            ///< float(rho_w) - float(rho_a) (kg/m^3)
  float drag_k;          ///< constant k_drag (kg/m^3)
  float up[3];           ///< unit vector -g/|g|
  float gravity[3];      ///< m/s^2
  uint seed_lo, seed_hi;
  uint step_lo, step_hi;
  uint re_lo, re_hi;     ///< double rho_w / mu_w (s/m^2)
  uint kcd_lo, kcd_hi;   ///< double rho_w pi / 2 (kg/m^3)
};
#define BUBBLES_GPU_BUBBLE_INTEGRATE_BYTES 128
BUBBLES_GPU_ASSERT_SIZE(GpuBubbleIntegrate, BUBBLES_GPU_BUBBLE_INTEGRATE_BYTES)
BUBBLES_GPU_ASSERT_OFFSET(GpuBubbleIntegrate, up, 72)
BUBBLES_GPU_ASSERT_OFFSET(GpuBubbleIntegrate, seed_lo, 96)

/// Reaction kernels: per-bubble preparation, binning and per-face gather.
struct GpuBubbleReaction {
  GpuGrid grid;
  uint n;           ///< bubbles (prepare, bin) or faces/cells (gather, apply, sort)
  int axis;         ///< gather/apply: face axis
  uint masked;      ///< 1: blocked-face masks are bound and used
  uint stride;      ///< force record stride (floats)
  uint offset;      ///< first float of the force in a record
  float dt;         ///< impulse = force * dt (s; 1 for impulses)
  uint d_lo, d_hi;  ///< a double: apply's 1 / (rho dx^3 dt_grid)
};
#define BUBBLES_GPU_BUBBLE_REACTION_BYTES 64
BUBBLES_GPU_ASSERT_SIZE(GpuBubbleReaction, BUBBLES_GPU_BUBBLE_REACTION_BYTES)

/// Scans and compaction: n elements, stride words per record.
struct GpuBubbleScan {
  uint n;
  uint stride;
  uint chunks;
  uint pad0;
};
#define BUBBLES_GPU_BUBBLE_SCAN_BYTES 16
BUBBLES_GPU_ASSERT_SIZE(GpuBubbleScan, BUBBLES_GPU_BUBBLE_SCAN_BYTES)

#ifdef __cplusplus
}  // namespace bubbles::gpu
#endif
#endif
