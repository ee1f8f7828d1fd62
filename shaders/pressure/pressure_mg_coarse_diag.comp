#version 450
// coarse_diagonal of multigrid.cpp (constant coefficients): per fluid coarse cell the sum
// over its faces of (dx/H_a)^2 towards fluid and Dirichlet neighbours, twice that towards
// a Dirichlet ghost outside an open wall (on the wall, half a cell away); 0 elsewhere.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/pressure.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuPoissonTransfer t; };
BUBBLES_BUFFER_RO(0, uint, ctype);
BUBBLES_BUFFER_WO(1, float, cdiag);
void main() {
  const ivec3 q = ivec3(gl_GlobalInvocationID);
  if (q.x >= t.cnx || q.y >= t.cny || q.z >= t.cnz) return;
  const uint c = padded_index(q.x, q.y, q.z, t.cnx, t.cny);
  if (ctype[c] != BUBBLES_POISSON_FLUID) {
    cdiag[c] = 0.0;
    return;
  }
  const ivec3 cres = ivec3(t.cnx, t.cny, t.cnz);
  const uint stride[3] = uint[3](1u, padded_sy(t.cnx), padded_sz(t.cnx, t.cny));
  const float ac[3] = float[3](t.ax, t.ay, t.az);
  precise float d = 0.0;
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) {
      const uint nb = side == 1 ? c + stride[a] : c - stride[a];
      if (ctype[nb] == BUBBLES_POISSON_NEUMANN) continue;
      const bool ghost = side == 1 ? q[a] == cres[a] - 1 : q[a] == 0;
      precise float w = (ghost ? 2.0 : 1.0) * ac[a];
      d += w;
    }
  cdiag[c] = d;
}
