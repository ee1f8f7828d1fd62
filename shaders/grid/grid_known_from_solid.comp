#version 450
// extrapolate_into_solids' start (extrapolation.cpp): known = 1 in fluid cells, 0 in
// obstacle cells, over op.n cells.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuGridReduce op; };
BUBBLES_BUFFER_RO(0, uint, solid);
BUBBLES_BUFFER_WO(1, uint, known);
void main() {
  const uint n = gl_GlobalInvocationID.x;
  if (n < op.n) known[n] = solid[n] != 0u ? 0u : 1u;
}
