#version 450
// One colour pass of red-black Gauss-Seidel (gs_row of multigrid.cpp) on a constant-
// coefficient level: x_c = (b_c + off * sum_6 x_n) / diag_c on fluid cells of colour
// L.colour ((i+j+k) even = red 0, odd = black 1), threads over the half row of that
// colour. L.colour == 2 is the first red pass from x = 0 (gs_first_red_row): red fluid
// cells get b/diag, every other interior cell 0; one thread per interior cell.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/pressure.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuPoissonLevel L; };
BUBBLES_BUFFER(0, float, x);
BUBBLES_BUFFER_RO(1, float, b);
BUBBLES_BUFFER_RO(2, float, diag);
void main() {
  const ivec3 g = ivec3(gl_GlobalInvocationID);
  if (g.y >= L.ny || g.z >= L.nz) return;
  if (L.colour == 2) {
    if (g.x >= L.nx) return;
    const uint c = padded_index(g.x, g.y, g.z, L.nx, L.ny);
    const float d = diag[c];
    precise float v = b[c] / d;
    x[c] = (((g.x + g.y + g.z) & 1) == 0 && d != 0.0) ? v : 0.0;
    return;
  }
  const int i = 2 * g.x + ((L.colour + g.y + g.z) & 1);
  if (i >= L.nx) return;
  const uint c = padded_index(i, g.y, g.z, L.nx, L.ny);
  const float d = diag[c];
  if (d == 0.0) return;
  const uint sy = padded_sy(L.nx), sz = padded_sz(L.nx, L.ny);
  precise float s = x[c - 1u] + x[c + 1u];
  s = s + x[c - sy];
  s = s + x[c + sy];
  s = s + x[c - sz];
  s = s + x[c + sz];
  precise float v = (b[c] + L.off * s) / d;
  x[c] = v;
}
