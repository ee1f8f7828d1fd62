#version 450
// check_finite's test (Simulation::check_finite): the number of NaN or infinite values
// among the op.n floats of f, added to count[0] (zeroed by the wrapper). An integer sum
// is order-independent, so one atomic add per workgroup keeps it deterministic. The test
// looks at the exponent bits, which no fast-math setting can fold away.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuGridReduce op; };
BUBBLES_BUFFER_RO(0, float, f);
BUBBLES_BUFFER(1, uint, count);
shared uint s[BUBBLES_LOCAL_1D];
void main() {
  const uint t = gl_LocalInvocationID.x;
  const uint base = gl_WorkGroupID.x * BUBBLES_REDUCE_CHUNK;
  uint acc = 0u;
  for (uint k = t; k < BUBBLES_REDUCE_CHUNK; k += BUBBLES_LOCAL_1D) {
    const uint n = base + k;
    if (n < op.n && (floatBitsToUint(f[n]) & 0x7f800000u) == 0x7f800000u) ++acc;
  }
  s[t] = acc;
  barrier();
  for (uint w = BUBBLES_LOCAL_1D / 2; w > 0; w >>= 1) {
    if (t < w) s[t] += s[t + w];
    barrier();
  }
  if (t == 0 && s[0] != 0u) atomicAdd(count[0], s[0]);
}
