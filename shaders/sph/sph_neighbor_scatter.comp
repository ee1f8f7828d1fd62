#version 450
// Neighbour grid build, step 4: each particle takes a slot of its cell's range through
// the cell's atomic cursor (the order inside a cell is fixed afterwards by the sort).
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "sph/sph_neighbor_grid.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuSphCount c; };
BUBBLES_BUFFER_RO(0, uint, particle_cell);
BUBBLES_BUFFER(1, uint, cursor);
BUBBLES_BUFFER_WO(2, uint, sorted);
void main() {
  const uint i = dispatch_thread_index();
  if (i >= c.n) return;
  sorted[atomicAdd(cursor[particle_cell[i]], 1u)] = i;
}
