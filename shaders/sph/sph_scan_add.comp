#version 450
// Exclusive prefix scan, pass 2: adds the scanned block totals (sums, exclusive) to every
// element of the blocks (element i belongs to block i / BUBBLES_SPH_SCAN_BLOCK).
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "sph/sph_neighbor_grid.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuSphCount c; };
BUBBLES_BUFFER(0, uint, data);
BUBBLES_BUFFER_RO(1, uint, sums);
void main() {
  const uint i = sph_thread_index();
  if (i >= c.n) return;
  data[i] += sums[i / BUBBLES_SPH_SCAN_BLOCK];
}
