#version 450
// Solid-wall velocity (extrapolation.cpp enforce_solid_velocity): every blocked face of
// component p.axis (a closed/no-slip domain wall or next to an obstacle cell;
// SolidBoundary::face_blocked) takes the static solid's velocity, 0 m/s.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/grid.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuEnforceSolid p; };
BUBBLES_BUFFER(0, float, u);
BUBBLES_BUFFER_RO(1, uint, solid);
void main() {
  const int a = p.axis;
  const ivec3 n = face_res(p.grid, a), res = grid_res(p.grid);
  const ivec3 c = ivec3(gl_GlobalInvocationID);
  if (any(greaterThanEqual(c, n))) return;
  const int m = c[a];
  bool blocked;
  if (m == 0) blocked = p.walls.type[2 * a] != BUBBLES_WALL_OPEN;
  else if (m == res[a]) blocked = p.walls.type[2 * a + 1] != BUBBLES_WALL_OPEN;
  else {
    ivec3 lower = c;
    lower[a] -= 1;
    blocked = solid[array_index(res, c)] != 0u || solid[array_index(res, lower)] != 0u;
  }
  if (blocked) u[array_index(n, c)] = 0.0;
}
