#version 450
// Cell-centred vorticity omega = curl u (compute_vorticity, sim/sph/grid_transfer.cpp) in
// the cells [box.lo, box.hi] (inclusive, already clamped to the grid); other cells keep
// their values. Central differences of cell-centred velocities, one-sided at the border,
// zero along an axis one cell thick; a slab (nz == 1) has only omega_z.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "layout/sph_bubble.h"
#include "common/grid.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuBubbleBox box; };
BUBBLES_BUFFER_RO(0, float, u0);
BUBBLES_BUFFER_RO(1, float, u1);
BUBBLES_BUFFER_RO(2, float, u2);
BUBBLES_BUFFER(3, float, w0);
BUBBLES_BUFFER(4, float, w1);
BUBBLES_BUFFER(5, float, w2);

float face_value(int a, ivec3 c) {
  const uint i = array_index(face_res(box.grid, a), c);
  return a == 0 ? u0[i] : (a == 1 ? u1[i] : u2[i]);
}
float centred(int a, ivec3 c) {
  ivec3 o = ivec3(0);
  o[a] = 1;
  precise float s = 0.5 * (face_value(a, c) + face_value(a, c + o));
  return s;
}
float centred_derivative(int a, int b, ivec3 c) {
  const int n = grid_res(box.grid)[b];
  if (n < 2) return 0.0;
  ivec3 lo = c, hi = c;
  if (lo[b] > 0) lo[b] -= 1;
  if (hi[b] < n - 1) hi[b] += 1;
  precise float span = float(hi[b] - lo[b]) * box.grid.dx;
  precise float d = (centred(a, hi) - centred(a, lo)) / span;
  return d;
}
void main() {
  const ivec3 c = ivec3(gl_GlobalInvocationID) + ivec3(box.lo[0], box.lo[1], box.lo[2]);
  if (c.x > box.hi[0] || c.y > box.hi[1] || c.z > box.hi[2]) return;
  precise float wz = centred_derivative(1, 0, c) - centred_derivative(0, 1, c);
  float wx = 0.0, wy = 0.0;
  if (box.grid.nz != 1) {
    precise float x = centred_derivative(2, 1, c) - centred_derivative(1, 2, c);
    precise float y = centred_derivative(0, 2, c) - centred_derivative(2, 0, c);
    wx = x;
    wy = y;
  }
  const uint i = array_index(grid_res(box.grid), c);
  w0[i] = wx;
  w1[i] = wy;
  w2[i] = wz;
}
