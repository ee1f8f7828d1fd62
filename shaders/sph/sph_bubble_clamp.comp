#version 450
// Bubbles added from outside at the start of a grid step (BubbleSystem::advance): every
// position is clamped into the domain shrunk by the wall margin (max(min(r, dx/4),
// dx/1000)), and keep[n] = 0 where the clamped centre's cell is an obstacle, else 1
// (remove_flagged drops them).
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "layout/sph_bubble.h"
#include "common/grid.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuBubblePass pass; };
BUBBLES_BUFFER(0, float, px);
BUBBLES_BUFFER(1, float, py);
BUBBLES_BUFFER(2, float, pz);
BUBBLES_BUFFER_RO(3, float, radius);
BUBBLES_BUFFER_RO(4, uint, solid);
BUBBLES_BUFFER_WO(5, uint, keep);

int axis_cell(float x, int a) {
  precise float q = (x - grid_origin(pass.grid)[a]) / pass.grid.dx;
  const float c = floor(q);
  const int res = grid_res(pass.grid)[a];
  const float hi = float(res - 1);
  return !(c > 0.0) ? 0 : (c < hi ? int(c) : res - 1);
}

void main() {
  const uint n = gl_GlobalInvocationID.x;
  if (n >= pass.n) return;
  vec3 x = vec3(px[n], py[n], pz[n]);
  const float dx = pass.grid.dx;
  precise float q1 = 0.25 * dx, q2 = 1e-3 * dx;
  const float m = max(min(radius[n], q1), q2);
  for (int a = 0; a < 3; ++a) {
    const float o = grid_origin(pass.grid)[a];
    precise float lo = o + m, hi = o + float(grid_res(pass.grid)[a]) * dx - m;
    x[a] = x[a] < lo ? lo : (x[a] > hi ? hi : x[a]);  // clampv
  }
  px[n] = x.x;
  py[n] = x.y;
  pz[n] = x.z;
  const ivec3 c = ivec3(axis_cell(x.x, 0), axis_cell(x.y, 1), axis_cell(x.z, 2));
  const bool in_solid = (pass.flags & 1u) != 0u && solid[array_index(grid_res(pass.grid), c)] != 0u;
  keep[n] = in_solid ? 0u : 1u;
}
