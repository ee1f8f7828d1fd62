#ifndef BUBBLES_SHADERS_LAYOUT_GRID_H
#define BUBBLES_SHADERS_LAYOUT_GRID_H
/// Host/device layout of the grid kernels (included by shaders/layout.h; same rules).
/// Doubles cross the boundary as two uints (lo, hi words; GLSL packDouble2x32), since
/// push constants hold 4-byte scalars only.
#ifdef __cplusplus
namespace bubbles::gpu {
#endif

/// Advection of one field (grid_advect_semi_lagrangian, grid_advect_maccormack;
/// sim/grid/advection.cpp advect_field).
struct GpuAdvect {
  GpuGrid grid;          ///< the cell grid
  GpuWalls outside_walls;///< OpenBoundaryValue::walls (used when use_outside != 0)
  int axis;              ///< -1: cell-centred field; 0..2: face component of that axis
  float dt;              ///< time step (s)
  int use_outside;       ///< 1: departure points beyond an open wall take outside_value
  float outside_value;   ///< the field's value beyond an open wall
  int use_liquid_phi;    ///< 1: MacCormack reverts to semi-Lagrangian near the surface
  float surface_band;    ///< kMacCormackSurfaceBand (cells)
};
#define BUBBLES_GPU_ADVECT_BYTES 80
BUBBLES_GPU_ASSERT_SIZE(GpuAdvect, BUBBLES_GPU_ADVECT_BYTES)
BUBBLES_GPU_ASSERT_OFFSET(GpuAdvect, outside_walls, 32)
BUBBLES_GPU_ASSERT_OFFSET(GpuAdvect, axis, 56)
BUBBLES_GPU_ASSERT_OFFSET(GpuAdvect, surface_band, 76)

/// Solid-face velocity (grid_enforce_solid_velocity; SolidBoundary::face_blocked).
struct GpuEnforceSolid {
  GpuGrid grid;    ///< the cell grid
  GpuWalls walls;  ///< domain walls
  int axis;        ///< face component 0..2
  int pad0;
};
#define BUBBLES_GPU_ENFORCE_SOLID_BYTES 64
BUBBLES_GPU_ASSERT_SIZE(GpuEnforceSolid, BUBBLES_GPU_ENFORCE_SOLID_BYTES)
BUBBLES_GPU_ASSERT_OFFSET(GpuEnforceSolid, axis, 56)

/// One breadth-first ring of extend_by_rings (grid_extend_ring) over an nx*ny*nz array.
#define BUBBLES_GRID_RING_EXTEND 1u          ///< extend into unknown samples next to known ones
#define BUBBLES_GRID_RING_ZERO_UNREACHED 2u  ///< set samples still unknown after this ring to 0
struct GpuExtendRing {
  int nx, ny, nz;  ///< array size (samples)
  uint mode;       ///< BUBBLES_GRID_RING_* bits
};
#define BUBBLES_GPU_EXTEND_RING_BYTES 16
BUBBLES_GPU_ASSERT_SIZE(GpuExtendRing, BUBBLES_GPU_EXTEND_RING_BYTES)

/// Reductions over n elements: a partial per BUBBLES_REDUCE_CHUNK elements, written at
/// partial[offset + group]; the final pass writes result[slot] (times scale for sums).
struct GpuGridReduce {
  uint n;         ///< elements (partials pass) or partials (final pass)
  uint offset;    ///< first partial of this reduction in the partials buffer
  uint slot;      ///< element of the result buffer written by the final pass
  uint scale_lo;  ///< double factor of the final sum (low word)
  uint scale_hi;  ///< (high word)
  float a;        ///< kernel parameter: dt (forces), eps (volume), near (max speed)
  float b;        ///< kernel parameter: gravity component (forces)
  uint flags;     ///< 1: mask bound and used (volume); 2: smeared-delta area; 4: CPU order
};
#define BUBBLES_GPU_GRID_REDUCE_BYTES 32
BUBBLES_GPU_ASSERT_SIZE(GpuGridReduce, BUBBLES_GPU_GRID_REDUCE_BYTES)
BUBBLES_GPU_ASSERT_OFFSET(GpuGridReduce, a, 20)

/// The force phase (grid_apply_forces_partials; sim/solver/face_forces.h): the impulse
/// reduction (n faces, a = dt (s), b = gravity component (m/s^2), scale = face mass (kg))
/// plus the cap on each face's reaction acceleration (bubbles.max_reaction_accel).
struct GpuApplyForces {
  GpuGridReduce red;  ///< as above
  float max_accel;    ///< m/s^2 (> 0): ext is clamped to [-max_accel, max_accel]
  uint pad0, pad1, pad2;
};
#define BUBBLES_GPU_APPLY_FORCES_BYTES 48
BUBBLES_GPU_ASSERT_SIZE(GpuApplyForces, BUBBLES_GPU_APPLY_FORCES_BYTES)
BUBBLES_GPU_ASSERT_OFFSET(GpuApplyForces, max_accel, 32)

/// Max cell speed partials (grid_max_speed_partials): the grid plus the reduction.
struct GpuMaxSpeed {
  GpuGrid grid;        ///< the cell grid
  GpuGridReduce red;   ///< n = cells, a = near (m): cells with phi >= near count 0
};
#define BUBBLES_GPU_MAX_SPEED_BYTES 64
BUBBLES_GPU_ASSERT_SIZE(GpuMaxSpeed, BUBBLES_GPU_MAX_SPEED_BYTES)
BUBBLES_GPU_ASSERT_OFFSET(GpuMaxSpeed, red, 32)

/// One source region stamped into one field (grid_apply_source): kind is Shape::Kind
/// (BUBBLES_SHAPE_*), a/b/radius as Shape, axis -1 for the level set (min with the SDF) or
/// the velocity component (faces inside take `value`).
struct GpuSource {
  GpuGrid grid;
  int kind;
  int axis;
  float ax, ay, az;
  float bx, by, bz;
  float radius;
  float value;
  uint pad0, pad1;
};
#define BUBBLES_GPU_SOURCE_BYTES 80
BUBBLES_GPU_ASSERT_SIZE(GpuSource, BUBBLES_GPU_SOURCE_BYTES)
BUBBLES_GPU_ASSERT_OFFSET(GpuSource, kind, 32)
BUBBLES_GPU_ASSERT_OFFSET(GpuSource, value, 68)
#define BUBBLES_SHAPE_BOX 0
#define BUBBLES_SHAPE_SPHERE 1
#define BUBBLES_SHAPE_CAPSULE 2

#ifdef __cplusplus
}  // namespace bubbles::gpu
#endif
#endif
