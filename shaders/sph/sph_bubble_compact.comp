#version 450
// Stable compaction of one per-bubble buffer of op.stride words per record: record i with
// keep[i] != 0 goes to dst record offset[i] (the exclusive scan of keep).
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "layout/sph_bubble.h"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuBubbleScan op; };
BUBBLES_BUFFER_RO(0, uint, keep);
BUBBLES_BUFFER_RO(1, uint, offset);
BUBBLES_BUFFER_RO(2, uint, src);
BUBBLES_BUFFER_WO(3, uint, dst);
void main() {
  const uint i = gl_GlobalInvocationID.x;
  if (i >= op.n || keep[i] == 0u) return;
  const uint d = offset[i] * op.stride, s = i * op.stride;
  for (uint w = 0; w < op.stride; ++w) dst[d + w] = src[s + w];
}
