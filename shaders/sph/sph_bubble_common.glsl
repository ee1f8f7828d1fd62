// Helpers of the per-bubble kernels (include after layout.h, layout/sph_bubble.h and
// common/grid.glsl). Each mirrors a CPU function operation for operation (`precise`
// keeps multiply-adds unfused, as the CPU build rounds them).
#ifndef BUBBLES_SHADERS_SPH_BUBBLE_COMMON_GLSL
#define BUBBLES_SHADERS_SPH_BUBBLE_COMMON_GLSL

/// corner_stencil (sim/sph/corner_stencil.h): lower corner lo, upper hi, fraction f of
/// index-space point c in an array of n elements per axis.
void corner_stencil(ivec3 n, vec3 c, out ivec3 lo, out ivec3 hi, out vec3 f) {
  for (int d = 0; d < 3; ++d) {
    const float top = float(n[d] - 1);
    float t = c[d] > 0.0 ? c[d] : 0.0;
    t = t < top ? t : top;
    lo[d] = min(int(t), max(n[d] - 2, 0));
    hi[d] = min(lo[d] + 1, n[d] - 1);
    precise float fr = t - float(lo[d]);
    f[d] = fr;
  }
}
/// Flat index of corner k (x fastest bit 0, y bit 1, z bit 2).
uint corner_index(ivec3 n, ivec3 lo, ivec3 hi, int k) {
  return array_index(n, ivec3((k & 1) != 0 ? hi.x : lo.x, (k & 2) != 0 ? hi.y : lo.y, (k & 4) != 0 ? hi.z : lo.z));
}

/// length() of vec3 as Vec3f's: sqrt(x x + y y + z z), left to right, unfused.
float length3(vec3 a) {
  precise float d = a.x * a.x + a.y * a.y + a.z * a.z;
  return sqrt(d);
}

#endif
