#version 450
// Second pass of a deterministic reduction: one workgroup sums the op.n doubles of
// `partial` (fixed strided order, fixed tree) into result[0].
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuVectorOp op; };
BUBBLES_BUFFER_RO(0, double, partial);
BUBBLES_BUFFER_WO(1, double, result);
shared double s[BUBBLES_LOCAL_1D];
void main() {
  const uint t = gl_LocalInvocationID.x;
  double acc = 0.0;
  for (uint k = t; k < op.n; k += BUBBLES_LOCAL_1D) acc += partial[k];
  s[t] = acc;
  barrier();
  for (uint w = BUBBLES_LOCAL_1D / 2; w > 0; w >>= 1) {
    if (t < w) s[t] += s[t + w];
    barrier();
  }
  if (t == 0) result[0] = s[0];
}
