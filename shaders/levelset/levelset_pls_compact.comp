#version 450
// Stable stream compaction of the particle SoA by flag[q] and its exclusive scan:
// flag = 0 (ParticleLevelSet::compact after advect, p.flag == 0): flagged particles are
// kept, at scan[q]; flag = 1 (take_escaped, p.flag == 1): flagged particles go to the
// escaped list at scan[q], the others stay, at q - scan[q]. Storage order is kept.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuPlsParams p; };
BUBBLES_BUFFER_RO(0, float, sx);
BUBBLES_BUFFER_RO(1, float, sy);
BUBBLES_BUFFER_RO(2, float, sz);
BUBBLES_BUFFER_RO(3, float, sr);
BUBBLES_BUFFER_RO(4, int, ss);
BUBBLES_BUFFER_WO(5, float, dx_);
BUBBLES_BUFFER_WO(6, float, dy_);
BUBBLES_BUFFER_WO(7, float, dz_);
BUBBLES_BUFFER_WO(8, float, dr_);
BUBBLES_BUFFER_WO(9, int, ds_);
BUBBLES_BUFFER_RO(10, uint, flag);
BUBBLES_BUFFER_RO(11, uint, scan);
BUBBLES_BUFFER_WO(12, GpuEscapedParticle, escaped);
void main() {
  const uint q = gl_GlobalInvocationID.x;
  if (q >= p.n) return;
  const bool f = flag[q] != 0u;
  if (p.flag == 0) {
    if (!f) return;
    const uint w = scan[q];
    dx_[w] = sx[q]; dy_[w] = sy[q]; dz_[w] = sz[q]; dr_[w] = sr[q]; ds_[w] = ss[q];
  } else if (f) {
    GpuEscapedParticle e;
    e.x = sx[q]; e.y = sy[q]; e.z = sz[q]; e.radius = sr[q]; e.sign = ss[q];
    escaped[scan[q]] = e;
  } else {
    const uint w = q - scan[q];
    dx_[w] = sx[q]; dy_[w] = sy[q]; dz_[w] = sz[q]; dr_[w] = sr[q]; ds_[w] = ss[q];
  }
}
