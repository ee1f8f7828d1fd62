#version 450
// Reseeding, pass 6 (ParticleLevelSet::sort_by_cell): dst[m] = src[sorted[m]] for the
// start[cells] binned particles, sorted = the stable counting sort by holding cell.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/dispatch.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuPlsReseedParams p; };
BUBBLES_BUFFER_RO(0, uint, start);
BUBBLES_BUFFER_RO(1, uint, sorted);
BUBBLES_BUFFER_RO(2, float, sx);
BUBBLES_BUFFER_RO(3, float, sy);
BUBBLES_BUFFER_RO(4, float, sz);
BUBBLES_BUFFER_RO(5, float, sr);
BUBBLES_BUFFER_RO(6, int, ss);
BUBBLES_BUFFER_WO(7, float, dx_);
BUBBLES_BUFFER_WO(8, float, dy_);
BUBBLES_BUFFER_WO(9, float, dz_);
BUBBLES_BUFFER_WO(10, float, dr_);
BUBBLES_BUFFER_WO(11, int, ds_);
void main() {
  const uint m = dispatch_thread_index();
  if (m >= p.n || m >= start[p.cells]) return;
  const uint q = sorted[m];
  dx_[m] = sx[q]; dy_[m] = sy[q]; dz_[m] = sz[q]; dr_[m] = sr[q]; ds_[m] = ss[q];
}
