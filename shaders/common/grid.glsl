// Grid helpers shared by the compute shaders (include after layout.h). They mirror
// sim/grid/mac_grid.h operation for operation, so the device computes what the CPU path
// computes: `precise` keeps the compiler from fusing a multiply and an add into one FMA
// (the CPU build rounds both), which keeps interpolations bitwise-comparable on lavapipe.
#ifndef BUBBLES_SHADERS_GRID_GLSL
#define BUBBLES_SHADERS_GRID_GLSL

/// Element index of (i,j,k) in an x-fastest array of size n (Array3::index).
uint array_index(ivec3 n, ivec3 c) { return uint(c.x) + uint(n.x) * (uint(c.y) + uint(n.y) * uint(c.z)); }
/// The (i,j,k) of element index e of an x-fastest array of size n.
ivec3 array_coord(ivec3 n, uint e) {
  return ivec3(int(e % uint(n.x)), int((e / uint(n.x)) % uint(n.y)), int(e / (uint(n.x) * uint(n.y))));
}
ivec3 grid_res(GpuGrid g) { return ivec3(g.nx, g.ny, g.nz); }
vec3 grid_origin(GpuGrid g) { return vec3(g.ox, g.oy, g.oz); }
/// Size of the face array of axis a (res + 1 along a; GridDesc::face_res).
ivec3 face_res(GpuGrid g, int a) { ivec3 r = grid_res(g); r[a] += 1; return r; }
/// World centre of cell c (GridDesc::cell_center).
vec3 cell_center(GpuGrid g, ivec3 c) {
  precise vec3 p = grid_origin(g) + (vec3(c) + 0.5) * g.dx;
  return p;
}
/// World centre of face c of axis a (GridDesc::face_center).
vec3 face_center(GpuGrid g, int a, ivec3 c) {
  vec3 p = cell_center(g, c);
  precise float q = p[a] - 0.5 * g.dx;
  p[a] = q;
  return p;
}
/// Continuous cell-space coordinates of world point p (GridDesc::to_cell_space).
vec3 to_cell_space(GpuGrid g, vec3 p) {
  precise vec3 c = (p - grid_origin(g)) / g.dx - vec3(0.5);
  return c;
}
float lerp_exact(float a, float b, float t) {
  precise float r = a + (b - a) * t;
  return r;
}

/// The corners and weights of a trilinear stencil at continuous index-space point c of an
/// array of size n, clamped exactly as TrilinearStencil does (fmin/fmax, so a NaN
/// coordinate clamps instead of reading out of bounds): lower corner lo, upper corner hi
/// (lo + 1 except on a 1-wide axis), weights t of the upper corner.
void trilinear_corners(ivec3 n, vec3 c, out ivec3 lo, out ivec3 hi, out vec3 t) {
  const float fx = min(max(c.x, 0.0), float(n.x - 1)), fy = min(max(c.y, 0.0), float(n.y - 1)),
              fz = min(max(c.z, 0.0), float(n.z - 1));
  lo = ivec3(min(int(fx), max(n.x - 2, 0)), min(int(fy), max(n.y - 2, 0)), min(int(fz), max(n.z - 2, 0)));
  hi = min(lo + 1, n - 1);
  precise vec3 tt = vec3(fx, fy, fz) - vec3(lo);
  t = tt;
}

/// Defines `void NAME(ivec3 n, ivec3 lo, ivec3 hi, out float v[8])`: the 8 stencil values
/// of ARR at the corners trilinear_corners gave, x fastest (TrilinearStencil::v order).
#define BUBBLES_DEFINE_STENCIL_VALUES(NAME, ARR)                                                          \
  void NAME(ivec3 n, ivec3 lo, ivec3 hi, out float v[8]) {                                                \
    v[0] = ARR[array_index(n, ivec3(lo.x, lo.y, lo.z))], v[1] = ARR[array_index(n, ivec3(hi.x, lo.y, lo.z))]; \
    v[2] = ARR[array_index(n, ivec3(lo.x, hi.y, lo.z))], v[3] = ARR[array_index(n, ivec3(hi.x, hi.y, lo.z))]; \
    v[4] = ARR[array_index(n, ivec3(lo.x, lo.y, hi.z))], v[5] = ARR[array_index(n, ivec3(hi.x, lo.y, hi.z))]; \
    v[6] = ARR[array_index(n, ivec3(lo.x, hi.y, hi.z))], v[7] = ARR[array_index(n, ivec3(hi.x, hi.y, hi.z))]; \
  }

/// The trilinear interpolation of stencil values v with weights t: along x, then y, then z
/// (TrilinearStencil::value).
float trilinear_value(float v[8], vec3 t) {
  return lerp_exact(lerp_exact(lerp_exact(v[0], v[1], t.x), lerp_exact(v[2], v[3], t.x), t.y),
                    lerp_exact(lerp_exact(v[4], v[5], t.x), lerp_exact(v[6], v[7], t.x), t.y), t.z);
}

/// Defines `float NAME(ivec3 n, vec3 c)`: the trilinear sample of the x-fastest float
/// array ARR (size n) at continuous index-space point c (sample_cell_space), plus
/// NAME_values, its stencil reader. GLSL cannot pass a buffer to a function, hence the macro.
#define BUBBLES_DEFINE_TRILINEAR(NAME, ARR)         \
  BUBBLES_DEFINE_STENCIL_VALUES(NAME##_values, ARR) \
  float NAME(ivec3 n, vec3 c) {                     \
    ivec3 lo, hi;                                   \
    vec3 t;                                         \
    trilinear_corners(n, c, lo, hi, t);             \
    float v[8];                                     \
    NAME##_values(n, lo, hi, v);                    \
    return trilinear_value(v, t);                   \
  }

/// Defines `float NAME(GpuGrid g, vec3 p)`: velocity component A (0,1,2) at world point p
/// from the face array ARR (sample_face: faces of axis A sit half a cell lower along A),
/// using the trilinear sampler TRI defined with BUBBLES_DEFINE_TRILINEAR over ARR.
#define BUBBLES_DEFINE_FACE_SAMPLER(NAME, TRI, A)   \
  float NAME(GpuGrid g, vec3 p) {                    \
    vec3 c = to_cell_space(g, p);                    \
    precise float q = c[A] + 0.5;                    \
    c[A] = q;                                        \
    return TRI(face_res(g, A), c);                   \
  }

#endif
