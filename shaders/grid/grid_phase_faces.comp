#version 450
// The faces of one phase for Simulation::advect_two_phase_velocity: a face is liquid when
// the mean of its two cells' phi is negative (mark_liquid_faces, two_phase.h; a boundary
// face takes its one cell). keep[e] = side[e] = (liquid == src.kind) for component
// src.axis; `side` is then grown by the extrapolation, `keep` selects the result.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/grid.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuSource src; };
BUBBLES_BUFFER_RO(0, float, phi);
BUBBLES_BUFFER_WO(1, uint, keep);
BUBBLES_BUFFER_WO(2, uint, side);
void main() {
  const int a = src.axis;
  const ivec3 n = face_res(src.grid, a), res = grid_res(src.grid);
  const uint e = gl_GlobalInvocationID.x;
  if (e >= uint(n.x * n.y * n.z)) return;
  const ivec3 c = array_coord(n, e);
  ivec3 o = ivec3(0);
  o[a] = 1;
  const int m = c[a];
  const int lo = m == 0 ? 0 : -1, hi = m == res[a] ? -1 : 0;  // clamp to the grid
  const float p0 = phi[array_index(res, c + lo * o)], p1 = phi[array_index(res, c + hi * o)];
  precise const float sum = p0 + p1;
  const uint liquid = sum < 0.0 ? 1u : 0u;
  const uint v = liquid == uint(src.kind) ? 1u : 0u;
  keep[e] = v;
  side[e] = v;
}
