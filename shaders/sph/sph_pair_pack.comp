#version 450
// Gathers what a neighbour contributes to a pair term into sorted-slot order (as the
// CPU's SphSortedWork::PairSlot), so the pair sweep reads a cell row's neighbours from
// consecutive 16-byte records instead of scattered per-particle arrays. Slot t holds
// particle i = sorted[t]: pos_r = (x, y, z, r), mrp = (m, rho, P, 0), om = (omega, 0).
// Plain copies: the pair terms see bit-identical values.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "sph/sph_neighbor_grid.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuSphPair p; };
BUBBLES_BUFFER_RO(0, uint, sorted);
BUBBLES_BUFFER_RO(1, float, sx);
BUBBLES_BUFFER_RO(2, float, sy);
BUBBLES_BUFFER_RO(3, float, sz);
BUBBLES_BUFFER_RO(4, float, radius);
BUBBLES_BUFFER_RO(5, float, mass);
BUBBLES_BUFFER_RO(6, float, density);
BUBBLES_BUFFER_RO(7, float, pressure);
BUBBLES_BUFFER_RO(8, float, omega);  // 3 floats per particle (1/s)
BUBBLES_BUFFER_WO(9, vec4, pos_r);
BUBBLES_BUFFER_WO(10, vec4, mrp);
BUBBLES_BUFFER_WO(11, vec4, om);
void main() {
  const uint t = dispatch_thread_index();
  if (t >= p.grid.n) return;
  const uint i = sorted[t];
  pos_r[t] = vec4(sx[t], sy[t], sz[t], radius[i]);
  mrp[t] = vec4(mass[i], density[i], pressure[i], 0.0);
  if ((p.flags & BUBBLES_SPH_VORTICITY) != 0u) om[t] = vec4(omega[3u * i], omega[3u * i + 1u], omega[3u * i + 2u], 0.0);
}
