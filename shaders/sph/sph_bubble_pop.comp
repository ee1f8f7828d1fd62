#version 450
// Popping (§3.3, BubbleSystem::substep): keep[n] = 0 where the level set at the bubble's
// centre is > 0 (trilinear sample_cell of phi), else 1; the popped bubble's momentum
// m_eff v (N s) goes to the scratch record's J (0 for kept bubbles), to be spread with dt = 1.
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
#include "layout/sph_bubble.h"
#include "common/grid.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuBubblePass pass; };
BUBBLES_BUFFER_RO(0, float, px);
BUBBLES_BUFFER_RO(1, float, py);
BUBBLES_BUFFER_RO(2, float, pz);
BUBBLES_BUFFER_RO(3, float, pvx);
BUBBLES_BUFFER_RO(4, float, pvy);
BUBBLES_BUFFER_RO(5, float, pvz);
BUBBLES_BUFFER_RO(6, double, rconst);
BUBBLES_BUFFER_RO(7, float, phi);
BUBBLES_BUFFER(8, float, scratch);
BUBBLES_BUFFER_WO(9, uint, keep);
BUBBLES_DEFINE_TRILINEAR(sample_phi, phi)

void main() {
  const uint n = gl_GlobalInvocationID.x;
  if (n >= pass.n) return;
  const vec3 c = to_cell_space(pass.grid, vec3(px[n], py[n], pz[n]));
  const bool pop = sample_phi(grid_res(pass.grid), c) > 0.0;
  keep[n] = pop ? 0u : 1u;
  const float m = float(rconst[n * BUBBLES_RCONST_DOUBLES + BUBBLES_RCONST_MASS]);
  precise vec3 j = pop ? vec3(pvx[n], pvy[n], pvz[n]) * m : vec3(0.0);
  for (int a = 0; a < 3; ++a) scratch[n * BUBBLES_SCRATCH_FLOATS + BUBBLES_SCRATCH_J + a] = j[a];
}
