#version 450
// Neighbour grid build, step 6: positions (world m) in sorted-slot order, so queries read
// a cell row's particles contiguously (NeighborGrid::sorted_x/y/z).
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "sph/sph_neighbor_grid.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuSphCount c; };
BUBBLES_BUFFER_RO(0, uint, sorted);
BUBBLES_BUFFER_RO(1, float, px);
BUBBLES_BUFFER_RO(2, float, py);
BUBBLES_BUFFER_RO(3, float, pz);
BUBBLES_BUFFER_WO(4, float, sx);
BUBBLES_BUFFER_WO(5, float, sy);
BUBBLES_BUFFER_WO(6, float, sz);
void main() {
  const uint s = dispatch_thread_index();
  if (s >= c.n) return;
  const uint i = sorted[s];
  sx[s] = px[i];
  sy[s] = py[i];
  sz[s] = pz[i];
}
