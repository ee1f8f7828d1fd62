#version 450
// Bounding box and radius range of the live bubbles (BubbleSystem::build_neighbors' box,
// refresh_radius_range): bounds[0..3] = min of x, y, z, r and bounds[4..7] = max, as
// order-preserving keys of the float bits (sign set for non-negative floats, all bits
// flipped for negative ones), so integer atomicMin / atomicMax give the exact float
// extremes whatever the order. The host fills min slots with 0xffffffff, max slots with 0.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "layout/sph_bubble.h"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuBubbleScan op; };
BUBBLES_BUFFER_RO(0, float, px);
BUBBLES_BUFFER_RO(1, float, py);
BUBBLES_BUFFER_RO(2, float, pz);
BUBBLES_BUFFER_RO(3, float, radius);
BUBBLES_BUFFER(4, uint, bounds);

uint order_key(float f) {
  const uint u = floatBitsToUint(f);
  return (u & 0x80000000u) != 0u ? ~u : (u | 0x80000000u);
}

void main() {
  const uint n = gl_GlobalInvocationID.x;
  if (n >= op.n) return;
  const float v[4] = float[4](px[n], py[n], pz[n], radius[n]);
  for (int c = 0; c < 4; ++c) {
    const uint k = order_key(v[c]);
    atomicMin(bounds[c], k);
    atomicMax(bounds[4 + c], k);
  }
}
