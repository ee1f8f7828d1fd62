#version 450
// Error correction, pass 2 (ParticleLevelSet::correct) as a gather: cell c visits the
// escaped particles binned at the (up to 8) base cells c - {0,1}^3, in ascending
// particle index (a merge of the sorted bins, the CPU's order), forms
// phi_p(x_c) = s_p (r_p - |x_c - x_p|) (Enright et al. 2002), phi+ = max(phi, phi_p) over
// s_p > 0, phi- = min(phi, phi_p) over s_p < 0, and keeps the one of smaller magnitude.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/grid.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuPlsParams p; };
BUBBLES_BUFFER(0, float, phi);
BUBBLES_BUFFER_RO(1, uint, start);
BUBBLES_BUFFER_RO(2, uint, sorted);
BUBBLES_BUFFER_RO(3, float, px);
BUBBLES_BUFFER_RO(4, float, py);
BUBBLES_BUFFER_RO(5, float, pz);
BUBBLES_BUFFER_RO(6, float, radius);
BUBBLES_BUFFER_RO(7, int, sgn);
void main() {
  const ivec3 n = grid_res(p.grid);
  const ivec3 c = ivec3(gl_GlobalInvocationID);
  if (any(greaterThanEqual(c, n))) return;
  uint pos[8], end[8];
  int bins = 0;
  for (int o = 0; o < 8; ++o) {
    const ivec3 b = c - ivec3(o & 1, (o >> 1) & 1, (o >> 2) & 1);
    if (any(lessThan(b, ivec3(0)))) continue;
    const uint e = array_index(n, b);
    if (start[e] == start[e + 1u]) continue;
    pos[bins] = start[e];
    end[bins] = start[e + 1u];
    ++bins;
  }
  if (bins == 0) return;
  const uint idx = array_index(n, c);
  float plus = phi[idx], minus = plus;
  const vec3 xc = cell_center(p.grid, c);
  const vec3 act = vec3(p.active_x != 0 ? 1.0 : 0.0, p.active_y != 0 ? 1.0 : 0.0, p.active_z != 0 ? 1.0 : 0.0);
  for (;;) {
    int best = -1;
    uint best_q = 0xffffffffu;
    for (int b = 0; b < bins; ++b)
      if (pos[b] < end[b] && sorted[pos[b]] < best_q) {
        best_q = sorted[pos[b]];
        best = b;
      }
    if (best < 0) break;
    ++pos[best];
    const uint q = best_q;
    precise vec3 dv = xc - vec3(px[q], py[q], pz[q]);
    for (int a = 0; a < 3; ++a)
      if (act[a] == 0.0) dv[a] = 0.0;
    precise const float len2 = dv.x * dv.x + dv.y * dv.y + dv.z * dv.z;
    const int s = sgn[q];
    precise const float phi_p = float(s) * (radius[q] - sqrt(len2));
    if (s > 0)
      plus = plus < phi_p ? phi_p : plus;
    else
      minus = phi_p < minus ? phi_p : minus;
  }
  phi[idx] = abs(plus) <= abs(minus) ? plus : minus;
}
