// Helpers of the grid kernel family (include after layout.h and common/grid.glsl). They
// mirror sim/grid/advection.cpp and sim/grid/mac_grid.h operation for operation; `precise`
// keeps multiplies and adds separately rounded, as the CPU build does.
#ifndef BUBBLES_SHADERS_GRID_COMMON_GLSL
#define BUBBLES_SHADERS_GRID_COMMON_GLSL

/// clampv (sim/core/vec.h): v < lo ? lo : (v > hi ? hi : v).
float grid_clampv(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }
/// std::max(a, b): (a < b) ? b : a.
float grid_std_max(float a, float b) { return a < b ? b : a; }

/// Array size of a field staggered along `axis` (-1: cell-centred, else face_res(axis)).
ivec3 grid_field_res(GpuGrid g, int axis) { return axis < 0 ? grid_res(g) : face_res(g, axis); }
/// World position of sample c of a field staggered along `axis` (advection.cpp sample_position).
vec3 grid_sample_position(GpuGrid g, int axis, ivec3 c) { return axis < 0 ? cell_center(g, c) : face_center(g, axis, c); }
/// Cell-space point of world p in the index space of a field staggered along `axis`
/// (to_cell_space(p) + stagger(axis)).
vec3 grid_staggered_cell_space(GpuGrid g, int axis, vec3 p) {
  vec3 c = to_cell_space(g, p);
  if (axis >= 0) {
    precise float q = c[axis] + 0.5;
    c[axis] = q;
  }
  return c;
}
/// beyond_open_wall (advection.cpp): p lies beyond one of the open walls of `w`.
bool grid_beyond_open_wall(GpuGrid g, GpuWalls w, vec3 p) {
  precise vec3 hi = grid_origin(g) + vec3(grid_res(g)) * g.dx;
  const vec3 lo = grid_origin(g);
  for (int a = 0; a < 3; ++a) {
    if (p[a] < lo[a] && w.type[2 * a] == BUBBLES_WALL_OPEN) return true;
    if (p[a] > hi[a] && w.type[2 * a + 1] == BUBBLES_WALL_OPEN) return true;
  }
  return false;
}

/// Defines `vec2 NAME(ivec3 n, vec3 c)`: (min, max) of the 8 values of the trilinear
/// stencil of ARR at cell-space point c (sample_with_bounds, Selle et al. 2008 §3),
/// with the same clamping as BUBBLES_DEFINE_TRILINEAR.
#define BUBBLES_GRID_DEFINE_STENCIL_BOUNDS(NAME, ARR) \
  BUBBLES_DEFINE_STENCIL_VALUES(NAME##_values, ARR)   \
  vec2 NAME(ivec3 n, vec3 c) {                        \
    ivec3 i0, i1;                                     \
    vec3 t;                                           \
    trilinear_corners(n, c, i0, i1, t);               \
    float v[8];                                       \
    NAME##_values(n, i0, i1, v);                      \
    float lo = v[0], hi = v[0];                       \
    for (int q = 1; q < 8; ++q) {                     \
      if (v[q] < lo) lo = v[q];                       \
      if (hi < v[q]) hi = v[q];                       \
    }                                                 \
    return vec2(lo, hi);                              \
  }

/// Defines the velocity sampler and the RK2 back-trace over face buffers U0, U1, U2:
/// `vec3 grid_sample_velocity(GpuGrid g, vec3 p)` (sample_velocity) and
/// `vec3 grid_trace_back(GpuGrid g, vec3 p, float dt)` (advection.cpp trace_back).
#define BUBBLES_GRID_DEFINE_TRACE_BACK(U0, U1, U2)                                  \
  BUBBLES_DEFINE_TRILINEAR(grid_tri_u0, U0)                                         \
  BUBBLES_DEFINE_TRILINEAR(grid_tri_u1, U1)                                         \
  BUBBLES_DEFINE_TRILINEAR(grid_tri_u2, U2)                                         \
  BUBBLES_DEFINE_FACE_SAMPLER(grid_sample_u0, grid_tri_u0, 0)                       \
  BUBBLES_DEFINE_FACE_SAMPLER(grid_sample_u1, grid_tri_u1, 1)                       \
  BUBBLES_DEFINE_FACE_SAMPLER(grid_sample_u2, grid_tri_u2, 2)                       \
  vec3 grid_sample_velocity(GpuGrid g, vec3 p) {                                    \
    return vec3(grid_sample_u0(g, p), grid_sample_u1(g, p), grid_sample_u2(g, p));  \
  }                                                                                 \
  vec3 grid_trace_back(GpuGrid g, vec3 p, float dt) {                               \
    const vec3 v1 = grid_sample_velocity(g, p);                                     \
    precise const float h = 0.5 * dt;                                               \
    precise const vec3 mid = p - v1 * h;                                            \
    const vec3 v2 = grid_sample_velocity(g, mid);                                   \
    precise const vec3 r = p - v2 * dt;                                             \
    return r;                                                                       \
  }

#endif
