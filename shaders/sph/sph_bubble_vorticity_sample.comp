#version 450
// Vorticity at every bubble (interpolate_vorticity): trilinear samples of the three
// cell-centred components with one stencil (sample_cells3), into the scratch record's w
// and, with pass.flags & 1, also into omega_xyz (3 floats per bubble, SPH-PAIR's layout).
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "layout/sph_bubble.h"
#include "common/grid.glsl"
#include "sph/sph_bubble_common.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuBubblePass pass; };
BUBBLES_BUFFER_RO(0, float, px);
BUBBLES_BUFFER_RO(1, float, py);
BUBBLES_BUFFER_RO(2, float, pz);
BUBBLES_BUFFER_RO(3, float, w0);
BUBBLES_BUFFER_RO(4, float, w1);
BUBBLES_BUFFER_RO(5, float, w2);
BUBBLES_BUFFER(6, float, scratch);
BUBBLES_BUFFER_WO(7, float, omega_xyz);

float cell_value(int a, uint i) { return a == 0 ? w0[i] : (a == 1 ? w1[i] : w2[i]); }

void main() {
  const uint n = gl_GlobalInvocationID.x;
  if (n >= pass.n) return;
  const vec3 c = to_cell_space(pass.grid, vec3(px[n], py[n], pz[n]));
  const ivec3 nr = grid_res(pass.grid);
  ivec3 lo, hi;
  vec3 f;
  corner_stencil(nr, c, lo, hi, f);
  for (int a = 0; a < 3; ++a) {
    float v[8];
    for (int k = 0; k < 8; ++k) v[k] = cell_value(a, corner_index(nr, lo, hi, k));
    const float w = lerp_exact(lerp_exact(lerp_exact(v[0], v[1], f.x), lerp_exact(v[2], v[3], f.x), f.y),
                               lerp_exact(lerp_exact(v[4], v[5], f.x), lerp_exact(v[6], v[7], f.x), f.y), f.z);
    scratch[n * BUBBLES_SCRATCH_FLOATS + BUBBLES_SCRATCH_W + a] = w;
    if ((pass.flags & 1u) != 0u) omega_xyz[3 * n + uint(a)] = w;
  }
}
