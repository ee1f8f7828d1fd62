#version 450
// residual of multigrid.cpp: res = b - (diag x - off * sum_6 x_n) on fluid cells, 0 on
// every other interior cell.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/pressure.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuPoissonLevel L; };
BUBBLES_BUFFER_RO(0, float, x);
BUBBLES_BUFFER_RO(1, float, b);
BUBBLES_BUFFER_RO(2, float, diag);
BUBBLES_BUFFER_WO(3, float, res);
void main() {
  const ivec3 q = ivec3(gl_GlobalInvocationID);
  if (q.x >= L.nx || q.y >= L.ny || q.z >= L.nz) return;
  const uint c = padded_index(q.x, q.y, q.z, L.nx, L.ny);
  const uint sy = padded_sy(L.nx), sz = padded_sz(L.nx, L.ny);
  const float d = diag[c];
  precise float s = x[c - 1u] + x[c + 1u];
  s = s + x[c - sy];
  s = s + x[c + sy];
  s = s + x[c - sz];
  s = s + x[c + sz];
  precise float ax = d * x[c];
  precise float os = L.off * s;
  precise float v = b[c] - (ax - os);
  res[c] = d != 0.0 ? v : 0.0;
}
