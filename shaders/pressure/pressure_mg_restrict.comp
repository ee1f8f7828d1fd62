#version 450
// restrict_residual of multigrid.cpp: coarse b = R fine res with R = P^T / 2^d (weights
// 1/8, 3/8, 3/8, 1/8 per coarsened axis, out-of-range fine rows skipped, x ghosts read
// as 0) plus the transposed Neumann fold (each child hands scale * fold * res to its
// parent); 0 on non-fluid coarse cells. Same order of additions as the CPU. One thread
// per coarse interior cell.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/pressure.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuPoissonTransfer t; };
BUBBLES_BUFFER_RO(0, float, res);
BUBBLES_BUFFER_RO(1, float, fold);
BUBBLES_BUFFER_RO(2, float, cdiag);
BUBBLES_BUFFER_WO(3, float, cb);
/// restrict_stencil of multigrid.cpp: fine indices (in range) and weights of coarse I.
int stencil(int I, int coarsened, int fine_n, out int f[4], out float w[4]) {
  for (int q = 0; q < 4; ++q) { f[q] = 0; w[q] = 0.0; }
  if (coarsened == 0) { f[0] = I; w[0] = 1.0; return 1; }
  const float ws[4] = float[4](0.125, 0.375, 0.375, 0.125);
  int n = 0;
  for (int q = 0; q < 4; ++q) {
    const int idx = 2 * I - 1 + q;
    if (idx < 0 || idx >= fine_n) continue;
    f[n] = idx;
    w[n] = ws[q];
    ++n;
  }
  return n;
}
void main() {
  const ivec3 Q = ivec3(gl_GlobalInvocationID);
  if (Q.x >= t.cnx || Q.y >= t.cny || Q.z >= t.cnz) return;
  const uint cc = padded_index(Q.x, Q.y, Q.z, t.cnx, t.cny);
  int fy[4], fz[4];
  float wy[4], wz[4];
  const int ny = stencil(Q.y, t.cy, t.fny, fy, wy), nz = stencil(Q.z, t.cz, t.fnz, fz, wz);
  const int j0 = t.cy != 0 ? 2 * Q.y : Q.y, j1 = t.cy != 0 ? min(2 * Q.y + 1, t.fny - 1) : Q.y;
  const int k0 = t.cz != 0 ? 2 * Q.z : Q.z, k1 = t.cz != 0 ? min(2 * Q.z + 1, t.fnz - 1) : Q.z;
  const float scale = 1.0 / float((t.cx != 0 ? 2 : 1) * (t.cy != 0 ? 2 : 1) * (t.cz != 0 ? 2 : 1));
  const int I = Q.x;
  precise float a = 0.0;
  if (t.cx != 0) {
    for (int qz = 0; qz < nz; ++qz)
      for (int qy = 0; qy < ny; ++qy) {
        const uint fr = padded_index(0, fy[qy], fz[qz], t.fnx, t.fny);
        precise float w = wy[qy] * wz[qz];
        precise float outer = res[fr + uint(2 * I - 1)] + res[fr + uint(2 * I + 2)];
        precise float inner = res[fr + uint(2 * I)] + res[fr + uint(2 * I + 1)];
        precise float v = 0.125 * outer + 0.375 * inner;
        a += w * v;
      }
    for (int k = k0; k <= k1; ++k)
      for (int j = j0; j <= j1; ++j) {
        const uint row = padded_index(0, j, k, t.fnx, t.fny);
        const uint f0 = row + uint(2 * I), f1 = f0 + 1u;
        precise float v = fold[f0] * res[f0] + fold[f1] * res[f1];
        a += scale * v;
      }
  } else {
    for (int qz = 0; qz < nz; ++qz)
      for (int qy = 0; qy < ny; ++qy) {
        const uint fr = padded_index(0, fy[qy], fz[qz], t.fnx, t.fny);
        precise float w = wy[qy] * wz[qz];
        a += w * res[fr + uint(I)];
      }
    for (int k = k0; k <= k1; ++k)
      for (int j = j0; j <= j1; ++j) {
        const uint f = padded_index(I, j, k, t.fnx, t.fny);
        precise float v = scale * fold[f];
        a += v * res[f];
      }
  }
  cb[cc] = cdiag[cc] != 0.0 ? a : 0.0;
}
