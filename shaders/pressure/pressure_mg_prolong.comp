#version 450
// prolong_add of multigrid.cpp: fine x += P coarse x on fine fluid cells (cell-centred
// trilinear interpolation, 3/4 parent and 1/4 its neighbour towards the child per
// coarsened axis, coarse ghosts 0) plus fold * parent (the Neumann fold). The y-z
// interpolated coarse row values are summed in the CPU's order. One thread per fine
// interior cell.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/pressure.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuPoissonTransfer t; };
BUBBLES_BUFFER_RO(0, float, xc);
BUBBLES_BUFFER_RO(1, float, fdiag);
BUBBLES_BUFFER_RO(2, float, fold);
BUBBLES_BUFFER(3, float, xf);
int prolong_axis(int i, int coarsened, out int o[2], out float w[2]) {
  o[1] = 0;
  w[1] = 0.0;
  if (coarsened == 0) { o[0] = i; w[0] = 1.0; return 1; }
  const int parent = i >> 1;
  o[0] = parent; w[0] = 0.75;
  o[1] = (i & 1) != 0 ? parent + 1 : parent - 1; w[1] = 0.25;
  return 2;
}
int cy[2], cz[2];
float wy[2], wz[2];
int ny, nz;
/// The y-z interpolated coarse value at coarse x index I (-1 .. cnx).
float row_value(int I) {
  precise float v = 0.0;
  for (int qz = 0; qz < nz; ++qz)
    for (int qy = 0; qy < ny; ++qy) {
      precise float w = wy[qy] * wz[qz];
      v += w * xc[padded_index(I, cy[qy], cz[qz], t.cnx, t.cny)];
    }
  return v;
}
void main() {
  const ivec3 q = ivec3(gl_GlobalInvocationID);
  if (q.x >= t.fnx || q.y >= t.fny || q.z >= t.fnz) return;
  const uint c = padded_index(q.x, q.y, q.z, t.fnx, t.fny);
  if (fdiag[c] == 0.0) return;  // x += 0
  ny = prolong_axis(q.y, t.cy, cy, wy);
  nz = prolong_axis(q.z, t.cz, cz, wz);
  const float fo = fold[c];
  precise float val;
  if (t.cx != 0) {
    const int I = q.x >> 1;
    const float parent = xc[padded_index(I, cy[0], cz[0], t.cnx, t.cny)];
    precise float a = 0.75 * row_value(I);
    precise float b = 0.25 * row_value((q.x & 1) != 0 ? I + 1 : I - 1);
    precise float f = fo * parent;
    val = a + b + f;
  } else {
    const float parent = xc[padded_index(q.x, cy[0], cz[0], t.cnx, t.cny)];
    precise float f = fo * parent;
    val = row_value(q.x) + f;
  }
  xf[c] = xf[c] + val;
}
