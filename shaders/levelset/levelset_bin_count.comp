#version 450
// Counting sort, pass 1 (ParticleBinning): counts[key[q]] += 1 for every key that is not
// BUBBLES_BIN_NONE. Integer atomics: the counts do not depend on the order.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuBinParams p; };
BUBBLES_BUFFER_RO(0, uint, keys);
BUBBLES_BUFFER(1, uint, counts);
void main() {
  const uint q = gl_GlobalInvocationID.x;
  if (q >= p.n) return;
  const uint k = keys[q];
  if (k < p.cells) atomicAdd(counts[k], 1u);
}
