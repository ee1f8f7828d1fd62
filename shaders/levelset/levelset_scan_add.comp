#version 450
// Second pass of the exclusive prefix scan (PrefixScan): adds the scanned block totals
// `offsets` (exclusive, offsets[blocks] = grand total) to every element of block g and
// writes out[n] = the grand total.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuScanParams p; };
BUBBLES_BUFFER(0, uint, out_values);
BUBBLES_BUFFER_RO(1, uint, offsets);
void main() {
  const uint g = gl_WorkGroupID.x;
  const uint base = g * BUBBLES_SCAN_BLOCK + 4u * gl_LocalInvocationID.x;
  const uint add = offsets[g];
  for (uint e = 0u; e < 4u; ++e)
    if (base + e < p.n) out_values[base + e] += add;
  if (gl_GlobalInvocationID.x == 0u) out_values[p.n] = offsets[(p.n + BUBBLES_SCAN_BLOCK - 1u) / BUBBLES_SCAN_BLOCK];
}
