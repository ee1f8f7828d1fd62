#version 450
// x[n] += op.a over op.n floats: the level-set shift of Simulation::correct_volume.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuVectorOp op; };
BUBBLES_BUFFER(0, float, x);
void main() {
  const uint n = gl_GlobalInvocationID.x;
  if (n < op.n) x[n] += op.a;
}
