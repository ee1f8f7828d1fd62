#version 450
// Line sweep of the flood fill of PressureProjection::pin_enclosed_regions: one thread per
// grid line along axis p.axis walks it forward and back, carrying "reached" through runs
// of consecutive water cells (any distance in one pass), and sets flag[0] = 1 when it
// marked a cell. Lines are disjoint and only 0 -> 1 writes of constants happen, so the
// alternating x/y/z sweeps converge to the reachable set whatever the schedule (a half-
// full tank is done by its first vertical sweep).
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/pressure.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y) in;
layout(push_constant) uniform Push { GpuProjectionSetup p; };
BUBBLES_BUFFER_RO(0, uint, kind);
BUBBLES_BUFFER(1, uint, reached);
BUBBLES_BUFFER(2, uint, flag);
void main() {
  const ivec3 res = ivec3(p.nx, p.ny, p.nz);
  // The two other axes, the lower one on the fastest thread index (coalesced reads).
  const int a = p.axis, b = a == 0 ? 1 : 0, c = a == 2 ? 1 : 2;
  const ivec2 g = ivec2(gl_GlobalInvocationID.xy);
  if (g.x >= res[b] || g.y >= res[c]) return;
  ivec3 q = ivec3(0);
  q[b] = g.x;
  q[c] = g.y;
  const uint stride = a == 0 ? 1u : (a == 1 ? padded_sy(p.nx) : padded_sz(p.nx, p.ny));
  const uint first = padded_index(q.x, q.y, q.z, p.nx, p.ny);
  const int n = res[a];
  bool changed = false;
  bool carry = false;
  for (int s = 0; s < n; ++s) {
    const uint e = first + uint(s) * stride;
    if (kind[e] != BUBBLES_PRESSURE_WATER) { carry = false; continue; }
    if (reached[e] != 0u) { carry = true; continue; }
    if (carry) { reached[e] = 1u; changed = true; }
  }
  carry = false;
  for (int s = n - 1; s >= 0; --s) {
    const uint e = first + uint(s) * stride;
    if (kind[e] != BUBBLES_PRESSURE_WATER) { carry = false; continue; }
    if (reached[e] != 0u) { carry = true; continue; }
    if (carry) { reached[e] = 1u; changed = true; }
  }
  if (changed) flag[0] = 1u;
}
