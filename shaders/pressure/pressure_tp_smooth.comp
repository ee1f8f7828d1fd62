#version 450
// One colour pass of red-black Gauss-Seidel on a variable-coefficient level (gs_row of
// multigrid.cpp, L.variable): x_c = (b_c + sum_faces coef_f x_n) / diag_c on fluid cells
// of colour op.colour, the face sum in FaceCoefs::neighbour_sum order (-x,+x,-y,+y,-z,+z).
// op.colour == 2 is the first red pass from x = 0 (gs_first_red_row). Level res: fnx..fnz.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/pressure.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuTwoPhaseOp op; };
BUBBLES_BUFFER(0, float, x);
BUBBLES_BUFFER_RO(1, float, b);
BUBBLES_BUFFER_RO(2, float, diag);
BUBBLES_BUFFER_RO(3, float, cx);
BUBBLES_BUFFER_RO(4, float, cy);
BUBBLES_BUFFER_RO(5, float, cz);
void main() {
  const ivec3 g = ivec3(gl_GlobalInvocationID);
  if (g.y >= op.fny || g.z >= op.fnz) return;
  if (op.colour == 2) {
    if (g.x >= op.fnx) return;
    const uint c = padded_index(g.x, g.y, g.z, op.fnx, op.fny);
    const float d = diag[c];
    precise float v = b[c] / d;
    x[c] = (((g.x + g.y + g.z) & 1) == 0 && d != 0.0) ? v : 0.0;
    return;
  }
  const int i = 2 * g.x + ((op.colour + g.y + g.z) & 1);
  if (i >= op.fnx) return;
  const uint c = padded_index(i, g.y, g.z, op.fnx, op.fny);
  const float d = diag[c];
  if (d == 0.0) return;
  const uint sy = padded_sy(op.fnx), sz = padded_sz(op.fnx, op.fny);
  precise float s = cx[c] * x[c - 1u] + cx[c + 1u] * x[c + 1u];
  s = s + cy[c] * x[c - sy];
  s = s + cy[c + sy] * x[c + sy];
  s = s + cz[c] * x[c - sz];
  s = s + cz[c + sz] * x[c + sz];
  precise float v = (b[c] + s) / d;
  x[c] = v;
}
