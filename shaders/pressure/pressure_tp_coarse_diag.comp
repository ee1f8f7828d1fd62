#version 450
// coarse_diagonal of multigrid.cpp with variable coefficients: per fluid coarse cell the
// sum over its faces of the coarse face coefficient towards fluid and Dirichlet
// neighbours, twice that towards a Dirichlet ghost outside an open wall; 0 elsewhere.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/pressure.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuTwoPhaseOp op; };
BUBBLES_BUFFER_RO(0, uint, ctype);
BUBBLES_BUFFER_RO(1, float, cx);
BUBBLES_BUFFER_RO(2, float, cy);
BUBBLES_BUFFER_RO(3, float, cz);
BUBBLES_BUFFER_WO(4, float, cdiag);
float coef_at(int a, uint f) { return a == 0 ? cx[f] : (a == 1 ? cy[f] : cz[f]); }
void main() {
  const ivec3 q = ivec3(gl_GlobalInvocationID);
  if (q.x >= op.cnx || q.y >= op.cny || q.z >= op.cnz) return;
  const uint c = padded_index(q.x, q.y, q.z, op.cnx, op.cny);
  if (ctype[c] != BUBBLES_POISSON_FLUID) {
    cdiag[c] = 0.0;
    return;
  }
  const ivec3 cres = ivec3(op.cnx, op.cny, op.cnz);
  const uint stride[3] = uint[3](1u, padded_sy(op.cnx), padded_sz(op.cnx, op.cny));
  precise float d = 0.0;
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) {
      const uint nb = side == 1 ? c + stride[a] : c - stride[a];
      if (ctype[nb] == BUBBLES_POISSON_NEUMANN) continue;
      const bool ghost = side == 1 ? q[a] == cres[a] - 1 : q[a] == 0;
      precise float w = (ghost ? 2.0 : 1.0) * coef_at(a, side == 1 ? nb : c);
      d += w;
    }
  cdiag[c] = d;
}
