#version 450
// Escaped particles of ParticleLevelSet::escaped_flags: flag[q] = 1 when particle q has
// the requested sign (0 = both) and s*phi(x_q) < -factor * r_q (factor = escape_factor).
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/grid.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuPlsParams p; };
BUBBLES_BUFFER_RO(0, float, px);
BUBBLES_BUFFER_RO(1, float, py);
BUBBLES_BUFFER_RO(2, float, pz);
BUBBLES_BUFFER_RO(3, float, radius);
BUBBLES_BUFFER_RO(4, int, sgn);
BUBBLES_BUFFER_RO(5, float, phi);
BUBBLES_BUFFER_WO(6, uint, flag);
BUBBLES_DEFINE_TRILINEAR(tri_phi, phi)
void main() {
  const uint q = gl_GlobalInvocationID.x;
  if (q >= p.n) return;
  const int s = sgn[q];
  if (p.sign != 0 && s != p.sign) {
    flag[q] = 0u;
    return;
  }
  precise const float sp = float(s) * tri_phi(grid_res(p.grid), to_cell_space(p.grid, vec3(px[q], py[q], pz[q])));
  precise const float limit = -p.factor * radius[q];
  flag[q] = sp < limit ? 1u : 0u;
}
