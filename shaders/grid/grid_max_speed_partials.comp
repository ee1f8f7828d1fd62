#version 450
// Simulation::max_speed, first pass: the cell-centre speed |cell_velocity| of every cell
// with phi < near (0 elsewhere), maximised per BUBBLES_REDUCE_CHUNK cells into
// partial[w] (floats). Max is exact, so the result is order-independent.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/grid.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuMaxSpeed p; };
BUBBLES_BUFFER_RO(0, float, u0);
BUBBLES_BUFFER_RO(1, float, u1);
BUBBLES_BUFFER_RO(2, float, u2);
BUBBLES_BUFFER_RO(3, float, phi);
BUBBLES_BUFFER_WO(4, float, partial);
shared float s[BUBBLES_LOCAL_1D];
float speed(uint n) {
  if (phi[n] >= p.red.a) return 0.0;
  const ivec3 r = grid_res(p.grid);
  const ivec3 c = array_coord(r, n);
  const ivec3 n0 = face_res(p.grid, 0), n1 = face_res(p.grid, 1), n2 = face_res(p.grid, 2);
  precise const float vx = 0.5 * (u0[array_index(n0, c)] + u0[array_index(n0, c + ivec3(1, 0, 0))]);
  precise const float vy = 0.5 * (u1[array_index(n1, c)] + u1[array_index(n1, c + ivec3(0, 1, 0))]);
  precise const float vz = 0.5 * (u2[array_index(n2, c)] + u2[array_index(n2, c + ivec3(0, 0, 1))]);
  precise const float d = vx * vx + vy * vy + vz * vz;
  return sqrt(d);
}
void main() {
  const uint t = gl_LocalInvocationID.x;
  const uint base = gl_WorkGroupID.x * BUBBLES_REDUCE_CHUNK;
  float acc = 0.0;
  for (uint k = t; k < BUBBLES_REDUCE_CHUNK; k += BUBBLES_LOCAL_1D) {
    const uint n = base + k;
    if (n < p.red.n) {
      const float v = speed(n);
      acc = acc > v ? acc : v;
    }
  }
  s[t] = acc;
  barrier();
  for (uint w = BUBBLES_LOCAL_1D / 2; w > 0; w >>= 1) {
    if (t < w) s[t] = s[t] > s[t + w] ? s[t] : s[t + w];
    barrier();
  }
  if (t == 0) partial[p.red.offset + gl_WorkGroupID.x] = s[0];
}
