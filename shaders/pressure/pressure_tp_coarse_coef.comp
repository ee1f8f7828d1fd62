#version 450
// build_coarse_coefficients of multigrid.cpp, axis op.axis: the coarse face (I,J,K)
// (between coarse cells I-1 and I along the axis, boundary faces included) gets 1/4 of
// the mean of the non-zero fine faces on its plane covering it (fine plane 2I when
// coarsened, clipped; children ranges across), 0 when none; summed in k, j, i order.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/pressure.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuTwoPhaseOp op; };
BUBBLES_BUFFER_RO(0, float, fc);
BUBBLES_BUFFER_WO(1, float, cc);
void main() {
  const ivec3 q = ivec3(gl_GlobalInvocationID);
  ivec3 o = ivec3(0);
  o[op.axis] = 1;
  const ivec3 n = ivec3(op.cnx, op.cny, op.cnz) + o;
  if (q.x >= n.x || q.y >= n.y || q.z >= n.z) return;
  const ivec3 fres = ivec3(op.fnx, op.fny, op.fnz);
  const ivec3 co = ivec3(op.cx, op.cy, op.cz);
  ivec3 lo, hi;
  for (int b = 0; b < 3; ++b) {
    if (b == op.axis) {
      const int f = co[b] != 0 ? min(2 * q[b], fres[b]) : q[b];
      lo[b] = f;
      hi[b] = f;
    } else {
      lo[b] = co[b] != 0 ? 2 * q[b] : q[b];
      hi[b] = co[b] != 0 ? min(2 * q[b] + 1, fres[b] - 1) : q[b];
    }
  }
  precise float sum = 0.0;
  int count = 0;
  for (int k = lo.z; k <= hi.z; ++k)
    for (int j = lo.y; j <= hi.y; ++j)
      for (int i = lo.x; i <= hi.x; ++i) {
        const float w = fc[padded_index(i, j, k, op.fnx, op.fny)];
        if (w > 0.0) {
          sum += w;
          ++count;
        }
      }
  precise float m = 0.25 * sum;
  precise float v = m / float(count);
  cc[padded_index(q.x, q.y, q.z, op.cnx, op.cny)] = count != 0 ? v : 0.0;
}
