#version 450
// residual of multigrid.cpp on a variable-coefficient level: res = b - (diag x - sum_faces
// coef_f x_n) on fluid cells, 0 on every other interior cell. Level res: fnx..fnz.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/pressure.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuTwoPhaseOp op; };
BUBBLES_BUFFER_RO(0, float, x);
BUBBLES_BUFFER_RO(1, float, b);
BUBBLES_BUFFER_RO(2, float, diag);
BUBBLES_BUFFER_RO(3, float, cx);
BUBBLES_BUFFER_RO(4, float, cy);
BUBBLES_BUFFER_RO(5, float, cz);
BUBBLES_BUFFER_WO(6, float, res);
void main() {
  const ivec3 q = ivec3(gl_GlobalInvocationID);
  if (q.x >= op.fnx || q.y >= op.fny || q.z >= op.fnz) return;
  const uint c = padded_index(q.x, q.y, q.z, op.fnx, op.fny);
  const uint sy = padded_sy(op.fnx), sz = padded_sz(op.fnx, op.fny);
  const float d = diag[c];
  precise float s = cx[c] * x[c - 1u] + cx[c + 1u] * x[c + 1u];
  s = s + cy[c] * x[c - sy];
  s = s + cy[c + sy] * x[c + sy];
  s = s + cz[c] * x[c - sz];
  s = s + cz[c + sz] * x[c + sz];
  precise float ax = d * x[c];
  precise float v = b[c] - (ax - s);
  res[c] = d != 0.0 ? v : 0.0;
}
