#version 450
// Radius adjustment (ParticleLevelSet::adjust_radii): r_q = clamp(s*phi(x_q), r_min, r_max).
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/grid.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuPlsParams p; };
BUBBLES_BUFFER_RO(0, float, px);
BUBBLES_BUFFER_RO(1, float, py);
BUBBLES_BUFFER_RO(2, float, pz);
BUBBLES_BUFFER_WO(3, float, radius);
BUBBLES_BUFFER_RO(4, int, sgn);
BUBBLES_BUFFER_RO(5, float, phi);
BUBBLES_DEFINE_TRILINEAR(tri_phi, phi)
void main() {
  const uint q = gl_GlobalInvocationID.x;
  if (q >= p.n) return;
  precise const float sp = float(sgn[q]) * tri_phi(grid_res(p.grid), to_cell_space(p.grid, vec3(px[q], py[q], pz[q])));
  radius[q] = sp < p.r_min ? p.r_min : (sp > p.r_max ? p.r_max : sp);
}
