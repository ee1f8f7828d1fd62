#version 450
// Exclusive prefix scan, pass 1 (sim/vulkan/scan.h): workgroup g scans its
// BUBBLES_SCAN_BLOCK consecutive uints in place (each thread 4 in sequence, then a
// Hillis-Steele scan of the 256 thread totals in shared memory) and writes the block's
// total to sums[g]. Integer sums: exact, so the result is independent of the schedule.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/dispatch.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuScanOp c; };
BUBBLES_BUFFER(0, uint, data);
BUBBLES_BUFFER_WO(1, uint, sums);
shared uint s[BUBBLES_LOCAL_1D];
void main() {
  const uint g = dispatch_group_index();
  const uint t = gl_LocalInvocationID.x;
  const uint base = g * BUBBLES_SCAN_BLOCK + t * BUBBLES_SCAN_PER_THREAD;
  if (g * BUBBLES_SCAN_BLOCK >= c.n) return;  // whole group past the end
  uint v[BUBBLES_SCAN_PER_THREAD];
  uint total = 0u;
  for (uint k = 0u; k < BUBBLES_SCAN_PER_THREAD; ++k) {
    const uint x = base + k < c.n ? data[base + k] : 0u;
    v[k] = total;  // exclusive within the thread
    total += x;
  }
  s[t] = total;
  barrier();
  for (uint off = 1u; off < BUBBLES_LOCAL_1D; off <<= 1) {
    const uint add = t >= off ? s[t - off] : 0u;
    barrier();
    s[t] += add;
    barrier();
  }
  const uint before = s[t] - total;  // exclusive prefix of this thread's total
  for (uint k = 0u; k < BUBBLES_SCAN_PER_THREAD; ++k)
    if (base + k < c.n) data[base + k] = before + v[k];
  if (t == BUBBLES_LOCAL_1D - 1u) sums[g] = s[t];
}
