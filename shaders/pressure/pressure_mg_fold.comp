#version 450
// MultigridPreconditioner::build_fold: per fine fluid cell the summed trilinear weight of
// the Neumann coarse cells in its interpolation stencil (0 on non-fluid cells).
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/pressure.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuPoissonTransfer t; };
BUBBLES_BUFFER_RO(0, float, fdiag);
BUBBLES_BUFFER_RO(1, uint, ctype);
BUBBLES_BUFFER_WO(2, float, fold);
/// prolong_axis of multigrid.cpp: parent (3/4) first, then its neighbour towards i (1/4).
int prolong_axis(int i, int coarsened, out int o[2], out float w[2]) {
  o[1] = 0;
  w[1] = 0.0;
  if (coarsened == 0) { o[0] = i; w[0] = 1.0; return 1; }
  const int parent = i >> 1;
  o[0] = parent; w[0] = 0.75;
  o[1] = (i & 1) != 0 ? parent + 1 : parent - 1; w[1] = 0.25;
  return 2;
}
void main() {
  const ivec3 q = ivec3(gl_GlobalInvocationID);
  if (q.x >= t.fnx || q.y >= t.fny || q.z >= t.fnz) return;
  const uint c = padded_index(q.x, q.y, q.z, t.fnx, t.fny);
  precise float folded = 0.0;
  if (fdiag[c] != 0.0) {
    int cx[2], cy[2], cz[2];
    float wx[2], wy[2], wz[2];
    const int ny = prolong_axis(q.y, t.cy, cy, wy), nz = prolong_axis(q.z, t.cz, cz, wz);
    const int nx = prolong_axis(q.x, t.cx, cx, wx);
    for (int qz = 0; qz < nz; ++qz)
      for (int qy = 0; qy < ny; ++qy)
        for (int qx = 0; qx < nx; ++qx)
          if (ctype[padded_index(cx[qx], cy[qy], cz[qz], t.cnx, t.cny)] == BUBBLES_POISSON_NEUMANN) {
            precise float w = wz[qz] * wy[qy];
            w = w * wx[qx];
            folded += w;
          }
  }
  fold[c] = folded;
}
