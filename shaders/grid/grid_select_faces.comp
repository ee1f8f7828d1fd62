#version 450
// out[e] = src[e] where keep[e] != 0 (one phase's advected faces into the result), and
// with op.b != 0 the negation out = -src everywhere instead (the air phase's own level set).
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuVectorOp op; };
BUBBLES_BUFFER_RO(0, float, src);
BUBBLES_BUFFER_RO(1, uint, keep);
BUBBLES_BUFFER(2, float, dst);
void main() {
  const uint e = gl_GlobalInvocationID.x;
  if (e >= op.n) return;
  if (op.b != 0.0) dst[e] = -src[e];
  else if (keep[e] != 0u) dst[e] = src[e];
}
