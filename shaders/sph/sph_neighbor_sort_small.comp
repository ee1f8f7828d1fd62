#version 450
// Neighbour grid build, step 5 (segmented sort), one thread per cell: insertion sort of
// the cell's slot range ascending, as the CPU does for cells of <= BUBBLES_SPH_SMALL_CELL
// particles. Larger cells are appended to big (big[0] = how many, cells at big[1..]) for
// sph_neighbor_sort_big; the list's order does not matter (each cell is sorted alone).
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "sph/sph_neighbor_grid.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuSphCount c; };
BUBBLES_BUFFER_RO(0, uint, cell_start);
BUBBLES_BUFFER(1, uint, sorted);
BUBBLES_BUFFER(2, uint, big);
void main() {
  const uint cell = dispatch_thread_index();
  if (cell >= c.n) return;
  const uint first = cell_start[cell], last = cell_start[cell + 1];
  if (last - first <= 1u) return;
  if (last - first > BUBBLES_SPH_SMALL_CELL) {
    big[1u + atomicAdd(big[0], 1u)] = cell;
    return;
  }
  for (uint a = first + 1u; a < last; ++a) {
    const uint v = sorted[a];
    uint b = a;
    for (; b > first && sorted[b - 1u] > v; --b) sorted[b] = sorted[b - 1u];
    sorted[b] = v;
  }
}
