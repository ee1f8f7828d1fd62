#version 450
// Reorder of one per-bubble buffer of op.stride words per record (BubbleParticles::reorder):
// dst record i = src record order[i] (order a permutation of [0, op.n)).
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "layout/sph_bubble.h"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuBubbleScan op; };
BUBBLES_BUFFER_RO(0, uint, order);
BUBBLES_BUFFER_RO(1, uint, src);
BUBBLES_BUFFER_WO(2, uint, dst);
void main() {
  const uint i = gl_GlobalInvocationID.x;
  if (i >= op.n) return;
  const uint d = i * op.stride, s = order[i] * op.stride;
  for (uint w = 0; w < op.stride; ++w) dst[d + w] = src[s + w];
}
