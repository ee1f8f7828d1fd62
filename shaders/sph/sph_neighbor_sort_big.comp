#version 450
// Neighbour grid build, step 5 for crowded cells (> BUBBLES_SPH_SMALL_CELL particles):
// workgroup g sorts the cells big[1 + g], big[1 + g + G], ... (G = BUBBLES_SPH_BIG_SORT_GROUPS)
// by a bottom-up merge sort of the cell's slot range, ping-ponging between sorted and
// scratch (same slot offsets). Each element finds its merged position by a binary search
// in the other run (particle indices are distinct), so the result is the ascending order
// whatever the schedule. O(k log^2 k) work for a cell of k particles, k / 256 per thread.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "sph/sph_neighbor_grid.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuSphCount c; };
BUBBLES_BUFFER_RO(0, uint, cell_start);
layout(std430, binding = 1) coherent buffer Buffer1 { uint sorted[]; };
layout(std430, binding = 2) coherent buffer Buffer2 { uint scratch[]; };
BUBBLES_BUFFER_RO(3, uint, big);

uint load(bool from_scratch, uint s) { return from_scratch ? scratch[s] : sorted[s]; }
void store(bool to_scratch, uint s, uint v) {
  if (to_scratch) scratch[s] = v;
  else sorted[s] = v;
}
// First position in [lo, hi) (slots of one sorted run) whose value is >= v.
uint lower_bound(bool in_scratch, uint lo, uint hi, uint v) {
  while (lo < hi) {
    const uint mid = (lo + hi) >> 1;
    if (load(in_scratch, mid) < v) lo = mid + 1u;
    else hi = mid;
  }
  return lo;
}

void main() {
  const uint t = gl_LocalInvocationID.x;
  const uint count = big[0];
  for (uint b = gl_WorkGroupID.x; b < count; b += BUBBLES_SPH_BIG_SORT_GROUPS) {
    const uint cell = big[1u + b];
    const uint first = cell_start[cell], k = cell_start[cell + 1] - first;
    bool in_scratch = false;  // where the current runs are
    for (uint w = 1u; w < k; w *= 2u) {
      for (uint p = t; p < k; p += BUBBLES_LOCAL_1D) {
        const uint base = (p / (2u * w)) * (2u * w);
        const uint a0 = base, a1 = min(base + w, k), b1 = min(base + 2u * w, k);
        const uint v = load(in_scratch, first + p);
        uint dest;
        if (p < a1) dest = base + (p - a0) + (lower_bound(in_scratch, first + a1, first + b1, v) - (first + a1));
        else dest = base + (p - a1) + (lower_bound(in_scratch, first + a0, first + a1, v) - (first + a0));
        store(!in_scratch, first + dest, v);
      }
      memoryBarrierBuffer();
      barrier();
      in_scratch = !in_scratch;
    }
    if (in_scratch) {
      for (uint p = t; p < k; p += BUBBLES_LOCAL_1D) sorted[first + p] = scratch[first + p];
    }
    memoryBarrierBuffer();
    barrier();
  }
}
