#version 450
// Neighbour grid build, steps 1-2 (NeighborGrid::build): the clamped cell of every
// particle, and per-cell counts by integer atomics (exact in any order).
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "sph/sph_neighbor_grid.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuSphGrid g; };
BUBBLES_BUFFER_RO(0, float, px);
BUBBLES_BUFFER_RO(1, float, py);
BUBBLES_BUFFER_RO(2, float, pz);
BUBBLES_BUFFER_WO(3, uint, particle_cell);
BUBBLES_BUFFER(4, uint, counts);
void main() {
  const uint i = dispatch_thread_index();
  if (i >= g.n) return;
  const uint c = sph_cell_index(g, sph_cell_coord(g, vec3(px[i], py[i], pz[i])));
  particle_cell[i] = c;
  atomicAdd(counts[c], 1u);
}
