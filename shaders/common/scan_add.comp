#version 450
// Exclusive prefix scan, pass 2: adds the scanned block totals (sums, exclusive) to every
// element of the blocks (element i belongs to block i / BUBBLES_SCAN_BLOCK).
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/dispatch.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuScanOp c; };
BUBBLES_BUFFER(0, uint, data);
BUBBLES_BUFFER_RO(1, uint, sums);
void main() {
  const uint i = dispatch_thread_index();
  if (i >= c.n) return;
  data[i] += sums[i / BUBBLES_SCAN_BLOCK];
}
