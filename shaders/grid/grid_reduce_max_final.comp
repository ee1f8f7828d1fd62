#version 450
// Second pass of the grid family's max reductions: one workgroup takes the max of the
// op.n floats partial[op.offset ...] (and 0) and writes it as a double to result[op.slot].
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuGridReduce op; };
BUBBLES_BUFFER_RO(0, float, partial);
BUBBLES_BUFFER(1, double, result);
shared float s[BUBBLES_LOCAL_1D];
void main() {
  const uint t = gl_LocalInvocationID.x;
  float acc = 0.0;
  for (uint k = t; k < op.n; k += BUBBLES_LOCAL_1D) {
    const float v = partial[op.offset + k];
    acc = acc > v ? acc : v;
  }
  s[t] = acc;
  barrier();
  for (uint w = BUBBLES_LOCAL_1D / 2; w > 0; w >>= 1) {
    if (t < w) s[t] = s[t] > s[t + w] ? s[t] : s[t + w];
    barrier();
  }
  if (t == 0) result[op.slot] = double(s[0]);
}
