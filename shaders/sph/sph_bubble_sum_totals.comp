#version 450
// Totals of the reaction pass (particle and dropped impulse per axis): partial[6 g + c] =
// sum over the bubbles of chunk g (BUBBLES_REDUCE_CHUNK, fixed tree, double) of
// totals[6 n + c]; with op.chunks == 1 and one workgroup the 6 partials of op.n chunks are
// summed into out (accumulated: out[c] += sum).
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
#include "layout/sph_bubble.h"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuBubbleScan op; };
BUBBLES_BUFFER_RO(0, double, values);
BUBBLES_BUFFER(1, double, out_sum);
shared double s[BUBBLES_LOCAL_1D];
void main() {
  const uint t = gl_LocalInvocationID.x;
  for (uint comp = 0; comp < 6; ++comp) {
    double acc = 0.0LF;
    if (op.chunks == 0u) {
      const uint base = gl_WorkGroupID.x * BUBBLES_REDUCE_CHUNK;
      for (uint k = t; k < BUBBLES_REDUCE_CHUNK; k += BUBBLES_LOCAL_1D)
        if (base + k < op.n) acc += values[6 * (base + k) + comp];
    } else {
      for (uint k = t; k < op.n; k += BUBBLES_LOCAL_1D) acc += values[6 * k + comp];
    }
    s[t] = acc;
    barrier();
    for (uint w = BUBBLES_LOCAL_1D / 2; w > 0; w >>= 1) {
      if (t < w) s[t] += s[t + w];
      barrier();
    }
    if (t == 0) {
      if (op.chunks == 0u) out_sum[6 * gl_WorkGroupID.x + comp] = s[0];
      else out_sum[comp] += s[0];
    }
    barrier();
  }
}
