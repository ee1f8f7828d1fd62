#version 450
// s_max of the substep CFL (BubbleSystem::advance): counters[BUBBLES_COUNTER_SMAX] =
// max over bubbles of max(|v|, |u|) as float bits (atomicMax on the bits of a
// non-negative float orders as the floats: the result does not depend on the order).
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "layout/sph_bubble.h"
#include "common/grid.glsl"
#include "sph/sph_bubble_common.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuBubbleScan op; };
BUBBLES_BUFFER_RO(0, float, pvx);
BUBBLES_BUFFER_RO(1, float, pvy);
BUBBLES_BUFFER_RO(2, float, pvz);
BUBBLES_BUFFER_RO(3, float, scratch);
BUBBLES_BUFFER(4, uint, counters);
void main() {
  const uint n = gl_GlobalInvocationID.x;
  if (n >= op.n) return;
  const uint s = n * BUBBLES_SCRATCH_FLOATS + BUBBLES_SCRATCH_U;
  const float sv = length3(vec3(pvx[n], pvy[n], pvz[n]));
  const float su = length3(vec3(scratch[s], scratch[s + 1], scratch[s + 2]));
  atomicMax(counters[BUBBLES_COUNTER_SMAX], floatBitsToUint(max(sv, su)));
}
