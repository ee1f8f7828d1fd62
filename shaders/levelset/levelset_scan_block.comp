#version 450
// First pass of the exclusive prefix scan of uint32 (PrefixScan): workgroup g scans its
// BUBBLES_SCAN_BLOCK consecutive elements of `in` (4 per thread, then a Hillis-Steele
// scan of the thread sums in shared memory), writes the block-local exclusive prefix to
// `out` and the block total to sums[g]; with write_total (one block) also out[n] = total.
// Integer sums are exact, so the result does not depend on scheduling.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuScanParams p; };
BUBBLES_BUFFER_RO(0, uint, in_values);
BUBBLES_BUFFER(1, uint, out_values);
BUBBLES_BUFFER_WO(2, uint, sums);
shared uint s[2][BUBBLES_LOCAL_1D];
void main() {
  const uint t = gl_LocalInvocationID.x;
  const uint base = gl_WorkGroupID.x * BUBBLES_SCAN_BLOCK + 4u * t;
  uint v[4];
  uint acc = 0u;
  for (uint e = 0u; e < 4u; ++e) {
    v[e] = base + e < p.n ? in_values[base + e] : 0u;
    acc += v[e];
  }
  s[0][t] = acc;
  barrier();
  uint src = 0u;
  for (uint w = 1u; w < BUBBLES_LOCAL_1D; w <<= 1) {
    const uint x = s[src][t] + (t >= w ? s[src][t - w] : 0u);
    s[1u - src][t] = x;
    src = 1u - src;
    barrier();
  }
  // s[src][t] is the inclusive prefix of the thread sums.
  uint run = s[src][t] - acc;
  for (uint e = 0u; e < 4u; ++e) {
    if (base + e < p.n) out_values[base + e] = run;
    run += v[e];
  }
  if (t == BUBBLES_LOCAL_1D - 1u) {
    sums[gl_WorkGroupID.x] = s[src][t];
    if (p.write_total != 0u) out_values[p.n] = s[src][t];
  }
}
