#version 450
// Moves every bubble by v dt with walls and obstacles (move_bubble, bubble_system.cpp):
// axis by axis, clamped into the domain shrunk by the wall margin, stopping before the
// first obstacle cell on the way; a stopped axis loses a velocity pointing into the
// solid. Counts non-finite results in counters[BUBBLES_COUNTER_NONFINITE].
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "layout/sph_bubble.h"
#include "common/grid.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuBubblePass pass; };
BUBBLES_BUFFER(0, float, px);
BUBBLES_BUFFER(1, float, py);
BUBBLES_BUFFER(2, float, pz);
BUBBLES_BUFFER(3, float, pvx);
BUBBLES_BUFFER(4, float, pvy);
BUBBLES_BUFFER(5, float, pvz);
BUBBLES_BUFFER_RO(6, float, radius);
BUBBLES_BUFFER_RO(7, uint, solid);
BUBBLES_BUFFER(8, uint, counters);

int axis_cell(float x, int a) {
  precise float q = (x - grid_origin(pass.grid)[a]) / pass.grid.dx;
  const float c = floor(q);
  const int res = grid_res(pass.grid)[a];
  const float hi = float(res - 1);
  return !(c > 0.0) ? 0 : (c < hi ? int(c) : res - 1);
}
bool cell_solid(ivec3 c) { return (pass.flags & 1u) != 0u && solid[array_index(grid_res(pass.grid), c)] != 0u; }

void main() {
  const uint n = gl_GlobalInvocationID.x;
  if (n >= pass.n) return;
  vec3 x = vec3(px[n], py[n], pz[n]);
  vec3 v = vec3(pvx[n], pvy[n], pvz[n]);
  const float dx = pass.grid.dx;
  precise float q1 = 0.25 * dx, q2 = 1e-3 * dx;
  const float m = max(min(radius[n], q1), q2);
  ivec3 c = ivec3(axis_cell(x.x, 0), axis_cell(x.y, 1), axis_cell(x.z, 2));
  for (int a = 0; a < 3; ++a) {
    const float o = grid_origin(pass.grid)[a];
    precise float lo = o + m, hi = o + float(grid_res(pass.grid)[a]) * dx - m;
    precise float t = x[a] + v[a] * pass.dt;
    if (!(t >= lo)) {
      t = lo;
      if (!(v[a] >= 0.0)) v[a] = 0.0;
    } else if (!(t <= hi)) {
      t = hi;
      if (!(v[a] <= 0.0)) v[a] = 0.0;
    }
    if ((pass.flags & 1u) != 0u) {
      const int ct = axis_cell(t, a);
      const int stp = ct > c[a] ? 1 : -1;
      while (c[a] != ct) {
        ivec3 next = c;
        next[a] += stp;
        if (cell_solid(next)) {
          precise float face = o + float(stp > 0 ? c[a] + 1 : c[a]) * dx;
          t = face - float(stp) * m;
          if (v[a] * float(stp) > 0.0) v[a] = 0.0;
          break;
        }
        c[a] = next[a];
      }
    }
    x[a] = t;
    c[a] = axis_cell(t, a);
  }
  px[n] = x.x;
  py[n] = x.y;
  pz[n] = x.z;
  pvx[n] = v.x;
  pvy[n] = v.y;
  pvz[n] = v.z;
  if (any(isnan(x)) || any(isinf(x)) || any(isnan(v)) || any(isinf(v))) atomicAdd(counters[BUBBLES_COUNTER_NONFINITE], 1u);
}
