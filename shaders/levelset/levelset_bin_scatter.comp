#version 450
// Counting sort, pass 3 (ParticleBinning): particle q goes to a free slot of its bin's
// range [start[key], start[key+1]) of `sorted`; the slot order within a bin depends on
// scheduling and is made deterministic by levelset_bin_sort.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuBinParams p; };
BUBBLES_BUFFER_RO(0, uint, keys);
BUBBLES_BUFFER_RO(1, uint, start);
BUBBLES_BUFFER(2, uint, cursor);
BUBBLES_BUFFER_WO(3, uint, sorted);
void main() {
  const uint q = gl_GlobalInvocationID.x;
  if (q >= p.n) return;
  const uint k = keys[q];
  if (k >= p.cells) return;
  sorted[start[k] + atomicAdd(cursor[k], 1u)] = q;
}
