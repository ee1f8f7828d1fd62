#version 450
// First pass of the deterministic dot product: workgroup g sums x[n] y[n] (in double) over
// its BUBBLES_REDUCE_CHUNK consecutive elements by a fixed tree, writing partial[g]. The
// order of additions depends only on n, never on scheduling, so runs reproduce bit for bit.
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuVectorOp op; };
BUBBLES_BUFFER_RO(0, float, x);
BUBBLES_BUFFER_RO(1, float, y);
BUBBLES_BUFFER_WO(2, double, partial);
shared double s[BUBBLES_LOCAL_1D];
void main() {
  const uint t = gl_LocalInvocationID.x;
  const uint base = gl_WorkGroupID.x * BUBBLES_REDUCE_CHUNK;
  double acc = 0.0;
  // Each thread sums a strided slice of the chunk in index order.
  for (uint k = t; k < BUBBLES_REDUCE_CHUNK; k += BUBBLES_LOCAL_1D) {
    const uint n = base + k;
    if (n < op.n) acc += double(x[n]) * double(y[n]);
  }
  s[t] = acc;
  barrier();
  for (uint w = BUBBLES_LOCAL_1D / 2; w > 0; w >>= 1) {
    if (t < w) s[t] += s[t + w];
    barrier();
  }
  if (t == 0) partial[gl_WorkGroupID.x] = s[0];
}
