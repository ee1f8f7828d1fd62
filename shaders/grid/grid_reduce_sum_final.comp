#version 450
// Second pass of the grid family's deterministic sums: one workgroup adds the op.n
// doubles partial[op.offset ...] (fixed strided order, fixed tree) and writes
// sum * scale to result[op.slot] (op.flags & 4: added one after another, the CPU's order).
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuGridReduce op; };
BUBBLES_BUFFER_RO(0, double, partial);
BUBBLES_BUFFER(1, double, result);
shared double s[BUBBLES_LOCAL_1D];
void main() {
  const uint t = gl_LocalInvocationID.x;
  if ((op.flags & 4u) != 0u) {
    // The CPU's order: the partials added one after another (parallel_reduce).
    if (t != 0u) return;
    precise double seq = 0.0;
    for (uint k = 0u; k < op.n; ++k) seq += partial[op.offset + k];
    precise const double r = seq * packDouble2x32(uvec2(op.scale_lo, op.scale_hi));
    result[op.slot] = r;
    return;
  }
  precise double acc = 0.0;
  for (uint k = t; k < op.n; k += BUBBLES_LOCAL_1D) acc += partial[op.offset + k];
  s[t] = acc;
  barrier();
  for (uint w = BUBBLES_LOCAL_1D / 2; w > 0; w >>= 1) {
    if (t < w) s[t] += s[t + w];
    barrier();
  }
  if (t == 0) {
    precise const double r = s[0] * packDouble2x32(uvec2(op.scale_lo, op.scale_hi));
    result[op.slot] = r;
  }
}
