#version 450
// Gathers (x, y, z, m) of every sorted slot t (particle sorted[t]) into one 16-byte
// record, so the density sweep reads a cell row's neighbours contiguously (as the CPU's
// SphSortedWork::xyzm). Plain copies: the density terms see bit-identical values.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "sph/sph_neighbor_grid.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuSphDensity d; };
BUBBLES_BUFFER_RO(0, uint, sorted);
BUBBLES_BUFFER_RO(1, float, sx);
BUBBLES_BUFFER_RO(2, float, sy);
BUBBLES_BUFFER_RO(3, float, sz);
BUBBLES_BUFFER_RO(4, float, mass);
BUBBLES_BUFFER_WO(5, vec4, xyzm);
void main() {
  const uint t = dispatch_thread_index();
  if (t >= d.grid.n) return;
  xyzm[t] = vec4(sx[t], sy[t], sz[t], mass[sorted[t]]);
}
