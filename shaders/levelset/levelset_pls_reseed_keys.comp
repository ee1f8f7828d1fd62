#version 450
// Reseeding, pass 1 (ParticleLevelSet::reseed, step 1): sphi[q] = s*phi(x_q); particles
// with |sphi| > far (band + half a cell diagonal) are dropped (keep = 0, key =
// BUBBLES_BIN_NONE); the others are keyed by their holding cell for the counting sort
// (the trim pass splits each cell's list by sign: the CPU's (cell, sign) buckets).
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/grid.glsl"
#include "common/dispatch.glsl"
#include "levelset/levelset_pls_reseed_common.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuPlsReseedParams p; };
BUBBLES_BUFFER_RO(0, float, px);
BUBBLES_BUFFER_RO(1, float, py);
BUBBLES_BUFFER_RO(2, float, pz);
BUBBLES_BUFFER_RO(3, int, sgn);
BUBBLES_BUFFER_RO(4, float, phi);
BUBBLES_BUFFER_WO(5, float, sphi);
BUBBLES_BUFFER_WO(6, uint, keep);
BUBBLES_BUFFER_WO(7, uint, key);
BUBBLES_DEFINE_TRILINEAR(tri_phi, phi)
void main() {
  const uint q = dispatch_thread_index();
  if (q >= p.n) return;
  const vec3 x = vec3(px[q], py[q], pz[q]);
  const int s = sgn[q];
  precise const float sp = float(s) * tri_phi(grid_res(p.grid), to_cell_space(p.grid, x));
  sphi[q] = sp;
  if (abs(sp) > p.far) {
    keep[q] = 0u;
    key[q] = BUBBLES_BIN_NONE;
    return;
  }
  keep[q] = 1u;
  key[q] = holding_cell(p.grid, x);
}
