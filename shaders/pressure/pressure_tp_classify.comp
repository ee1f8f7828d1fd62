#version 450
// PressureProjection::classify with two_phase: kind of every padded cell (ghosts: open
// outside an open wall, solid outside a closed one, a slab's z walls always closed;
// interior: solid, else water, since air is solved too) and its multigrid role
// (poisson_role). One thread per padded cell.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/pressure.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuProjectionSetup p; };
BUBBLES_BUFFER_RO(0, uint, solid);
BUBBLES_BUFFER_WO(1, uint, kind);
BUBBLES_BUFFER_WO(2, uint, type);
void main() {
  const ivec3 q = ivec3(gl_GlobalInvocationID) - 1;
  if (q.x > p.nx || q.y > p.ny || q.z > p.nz) return;
  const ivec3 res = ivec3(p.nx, p.ny, p.nz);
  uint kd = BUBBLES_PRESSURE_WATER;
  bool ghost = false;
  for (int a = 0; a < 3; ++a) {
    if (q[a] < 0 || q[a] >= res[a]) {
      const bool open = p.walls[2 * a + (q[a] < 0 ? 0 : 1)] == BUBBLES_WALL_OPEN && !(p.slab != 0 && a == 2);
      kd = open ? BUBBLES_PRESSURE_OPEN : BUBBLES_PRESSURE_SOLID;
      ghost = true;
      break;
    }
  }
  if (!ghost) {
    const uint n = uint(q.x) + uint(p.nx) * (uint(q.y) + uint(p.ny) * uint(q.z));
    const bool s = p.has_solid != 0 && solid[n] != 0u;
    kd = s ? BUBBLES_PRESSURE_SOLID : BUBBLES_PRESSURE_WATER;
  }
  const uint c = padded_index(q.x, q.y, q.z, p.nx, p.ny);
  kind[c] = kd;
  type[c] = kd == BUBBLES_PRESSURE_WATER ? BUBBLES_POISSON_FLUID
                                         : (kd == BUBBLES_PRESSURE_SOLID ? BUBBLES_POISSON_NEUMANN : BUBBLES_POISSON_DIRICHLET);
}
