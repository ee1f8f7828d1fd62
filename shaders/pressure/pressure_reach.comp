#version 450
// Flood fill of PressureProjection::pin_enclosed_regions, as a fixpoint: mode 0 seeds
// reached = 1 on water cells next to air or an open ghost (0 on every other interior
// cell); mode 1 marks unreached water next to reached water and sets flag[0] = 1 when it
// marked any; mode 2 sets flag[1] = 1 when some water cell is unreached. Only 0 -> 1
// writes of constants: the fixpoint is the reachable set, whatever the schedule.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/pressure.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuProjectionSetup p; };
BUBBLES_BUFFER_RO(0, uint, kind);
BUBBLES_BUFFER(1, uint, reached);
BUBBLES_BUFFER(2, uint, flag);
void main() {
  const ivec3 q = ivec3(gl_GlobalInvocationID);
  if (q.x >= p.nx || q.y >= p.ny || q.z >= p.nz) return;
  const uint c = padded_index(q.x, q.y, q.z, p.nx, p.ny);
  const uint sy = padded_sy(p.nx), sz = padded_sz(p.nx, p.ny);
  const uint nb[6] = uint[6](c - 1u, c + 1u, c - sy, c + sy, c - sz, c + sz);
  const bool water = kind[c] == BUBBLES_PRESSURE_WATER;
  if (p.axis == 0) {
    uint r = 0u;
    if (water)
      for (int n = 0; n < 6; ++n) {
        const uint kn = kind[nb[n]];
        if (kn == BUBBLES_PRESSURE_AIR || kn == BUBBLES_PRESSURE_OPEN) r = 1u;
      }
    reached[c] = r;
  } else if (p.axis == 1) {
    if (!water || reached[c] != 0u) return;
    for (int n = 0; n < 6; ++n)
      if (kind[nb[n]] == BUBBLES_PRESSURE_WATER && reached[nb[n]] != 0u) {
        reached[c] = 1u;
        flag[0] = 1u;
        return;
      }
  } else {
    if (water && reached[c] == 0u) flag[1] = 1u;
  }
}
