#version 450
// Reseeding, pass 2 (ParticleLevelSet::reseed, step 2), one thread per cell over the
// counting sort of the kept particles by cell, for each sign s its (cell, sign) bucket
// b = 2*cell + (s > 0): a bucket that is not a seeding one keeps all and needs none; a
// seeding bucket with have <= ppc particles of sign s needs ppc - have; one with more
// drops the deepest: in the CPU's order (s*phi descending, ties by index ascending) the
// first `have - ppc` with s*phi > 0 (escaped ones and those on the interface stay). A
// particle's place in that order is its rank among the bucket's particles, so no sort
// is needed.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/grid.glsl"
#include "common/dispatch.glsl"
#include "levelset/levelset_pls_reseed_common.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuPlsReseedParams p; };
BUBBLES_BUFFER_RO(0, float, phi);
BUBBLES_BUFFER_RO(1, uint, start);
BUBBLES_BUFFER_RO(2, uint, sorted);
BUBBLES_BUFFER_RO(3, float, sphi);
BUBBLES_BUFFER_RO(4, int, sgn);
BUBBLES_BUFFER(5, uint, keep);
BUBBLES_BUFFER_WO(6, uint, need);
void main() {
  const uint c = dispatch_thread_index();
  if (c >= p.cells) return;
  const uint first = start[c], last = start[c + 1u];
  for (int s = -1; s <= 1; s += 2) {
    const uint b = 2u * c + (s > 0 ? 1u : 0u);
    if (!seeding_cell(phi[c], s, p.half_diag, p.b_max)) {
      need[b] = 0u;
      continue;
    }
    uint have = 0u;
    for (uint m = first; m < last; ++m) have += sgn[sorted[m]] == s ? 1u : 0u;
    const uint ppc = uint(p.ppc);
    if (have <= ppc) {
      need[b] = ppc - have;
      continue;
    }
    need[b] = 0u;
    const uint excess = have - ppc;
    for (uint m = first; m < last; ++m) {
      const uint q = sorted[m];
      const float v = sphi[q];
      if (sgn[q] != s || !(v > 0.0)) continue;
      uint rank = 0u;
      for (uint o = first; o < last && rank < excess; ++o) {
        const uint r = sorted[o];
        if (sgn[r] != s) continue;
        const float w = sphi[r];
        if (w > v || (w == v && r < q)) ++rank;
      }
      if (rank < excess) keep[q] = 0u;
    }
  }
}
