#version 450
// y = a x + b y over n floats (CG vector update; GpuVectorOp).
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuVectorOp op; };
BUBBLES_BUFFER_RO(0, float, x);
BUBBLES_BUFFER(1, float, y);
void main() {
  const uint n = gl_GlobalInvocationID.x;
  if (n >= op.n) return;
  y[n] = op.a * x[n] + op.b * y[n];
}
