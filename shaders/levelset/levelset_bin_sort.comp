#version 450
// Counting sort, pass 4 (ParticleBinning): sorts each bin's range of particle indices
// ascending (insertion sort; bins hold a few particles), so the binning is the stable
// counting sort whatever order pass 3 filled the slots in.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuBinParams p; };
BUBBLES_BUFFER_RO(0, uint, start);
BUBBLES_BUFFER(1, uint, sorted);
void main() {
  const uint c = gl_GlobalInvocationID.x;
  if (c >= p.cells) return;
  const uint a = start[c], b = start[c + 1u];
  for (uint x = a + 1u; x < b; ++x) {
    const uint v = sorted[x];
    uint y = x;
    while (y > a && sorted[y - 1u] > v) {
      sorted[y] = sorted[y - 1u];
      --y;
    }
    sorted[y] = v;
  }
}
