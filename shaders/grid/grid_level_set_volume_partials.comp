#version 450
// level_set_volume (sim/levelset/level_set.cpp), first pass: sum over cells of
// 1 - H_eps(phi) in double (smeared Heaviside, Sussman, Smereka & Osher 1994), cells with
// mask != 0 counting nothing when op.flags = 1; per BUBBLES_REDUCE_CHUNK cells by a fixed
// tree into partial[op.offset + w]. op.a = eps (m).
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuGridReduce op; };
BUBBLES_BUFFER_RO(0, float, phi);
BUBBLES_BUFFER_RO(1, uint, mask);
BUBBLES_BUFFER_WO(2, double, partial);
shared double s[BUBBLES_LOCAL_1D];
const float kPi = 3.14159265358979323846;
/// smeared_heaviside (level_set.cpp).
float heaviside(float x, float eps) {
  if (x < -eps) return 0.0;
  if (x > eps) return 1.0;
  precise const float t = x / eps;
  precise const float h = 0.5 * (1.0 + t + sin(kPi * t) / kPi);
  return h;
}
void main() {
  const uint t = gl_LocalInvocationID.x;
  const uint base = gl_WorkGroupID.x * BUBBLES_REDUCE_CHUNK;
  precise double acc = 0.0;
  for (uint k = t; k < BUBBLES_REDUCE_CHUNK; k += BUBBLES_LOCAL_1D) {
    const uint n = base + k;
    if (n < op.n && !(op.flags != 0u && mask[n] != 0u)) acc += 1.0 - double(heaviside(phi[n], op.a));
  }
  s[t] = acc;
  barrier();
  for (uint w = BUBBLES_LOCAL_1D / 2; w > 0; w >>= 1) {
    if (t < w) s[t] += s[t + w];
    barrier();
  }
  if (t == 0) partial[op.offset + gl_WorkGroupID.x] = s[0];
}
