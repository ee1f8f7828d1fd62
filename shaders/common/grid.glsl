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

/// Defines `float NAME(ivec3 n, vec3 c)`: the trilinear sample of the x-fastest float
/// array ARR (size n) at continuous index-space point c, clamped to the array exactly as
/// TrilinearStencil does (fmin/fmax, so a NaN coordinate clamps instead of reading out
/// of bounds). GLSL cannot pass a buffer to a function, hence the macro.
#define BUBBLES_DEFINE_TRILINEAR(NAME, ARR)                                                              \
  float NAME(ivec3 n, vec3 c) {                                                                          \
    const float fx = min(max(c.x, 0.0), float(n.x - 1)), fy = min(max(c.y, 0.0), float(n.y - 1)),       \
                fz = min(max(c.z, 0.0), float(n.z - 1));                                                 \
    const int i = min(int(fx), max(n.x - 2, 0)), j = min(int(fy), max(n.y - 2, 0)),                      \
              k = min(int(fz), max(n.z - 2, 0));                                                         \
    const int i1 = min(i + 1, n.x - 1), j1 = min(j + 1, n.y - 1), k1 = min(k + 1, n.z - 1);              \
    precise const float tx = fx - float(i), ty = fy - float(j), tz = fz - float(k);                      \
    const float v0 = ARR[array_index(n, ivec3(i, j, k))], v1 = ARR[array_index(n, ivec3(i1, j, k))];     \
    const float v2 = ARR[array_index(n, ivec3(i, j1, k))], v3 = ARR[array_index(n, ivec3(i1, j1, k))];   \
    const float v4 = ARR[array_index(n, ivec3(i, j, k1))], v5 = ARR[array_index(n, ivec3(i1, j, k1))];   \
    const float v6 = ARR[array_index(n, ivec3(i, j1, k1))], v7 = ARR[array_index(n, ivec3(i1, j1, k1))]; \
    return lerp_exact(lerp_exact(lerp_exact(v0, v1, tx), lerp_exact(v2, v3, tx), ty),                     \
                      lerp_exact(lerp_exact(v4, v5, tx), lerp_exact(v6, v7, tx), ty), tz);                \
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
