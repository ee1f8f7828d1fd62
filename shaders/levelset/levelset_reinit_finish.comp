#version 450
// Reinitialisation, step 3 (reinitialize.cpp): phi = -d where phi < 0, else d.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuBinParams p; };
BUBBLES_BUFFER(0, float, phi);
BUBBLES_BUFFER_RO(1, float, d);
void main() {
  const uint e = gl_GlobalInvocationID.x;
  if (e >= p.n) return;
  phi[e] = phi[e] < 0.0 ? -d[e] : d[e];
}
