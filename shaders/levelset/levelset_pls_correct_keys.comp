#version 450
// Error correction, pass 1 (ParticleLevelSet::correct): key[q] = the lower corner cell
// `base` of the 8 cell centres around particle q when it is escaped (s*phi(x_q) < -r_q;
// air particles only with air_particles_correct), else BUBBLES_BIN_NONE. The keys feed
// the counting sort, so that each cell can gather the particles that touch it.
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
BUBBLES_BUFFER_WO(6, uint, key);
BUBBLES_DEFINE_TRILINEAR(tri_phi, phi)
float clampv(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }
void main() {
  const uint q = gl_GlobalInvocationID.x;
  if (q >= p.n) return;
  const int s = sgn[q];
  if (s > 0 && p.flag == 0) {
    key[q] = BUBBLES_BIN_NONE;
    return;
  }
  const ivec3 n = grid_res(p.grid);
  const vec3 c = to_cell_space(p.grid, vec3(px[q], py[q], pz[q]));
  precise const float sp = float(s) * tri_phi(n, c);
  if (!(sp < -radius[q])) {
    key[q] = BUBBLES_BIN_NONE;
    return;
  }
  ivec3 base;
  for (int a = 0; a < 3; ++a) {
    const float f = clampv(c[a], 0.0, float(n[a] - 1));
    base[a] = min(int(f), max(n[a] - 2, 0));
  }
  key[q] = array_index(n, base);
}
