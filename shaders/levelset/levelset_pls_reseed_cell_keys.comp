#version 450
// Reseeding, pass 5 (ParticleLevelSet::sort_by_cell): key[q] = the cell holding particle
// q for q < kept + placed, where placed = scan[total] (the appended new particles; the
// count stays on the device), BUBBLES_BIN_NONE for the unused slots up to kept + total.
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
BUBBLES_BUFFER_RO(3, uint, scan);
BUBBLES_BUFFER_WO(4, uint, key);
void main() {
  const uint q = dispatch_thread_index();
  if (q >= p.n) return;
  if (q >= p.kept + scan[p.total]) {
    key[q] = BUBBLES_BIN_NONE;
    return;
  }
  key[q] = holding_cell(p.grid, vec3(px[q], py[q], pz[q]));
}
