#version 450
// CG matrix product of PressureProjection::project: q = A p on the fine level (diag p_c -
// sum_6 p_n on water cells, 0 elsewhere; double) and this workgroup's partial of <p, q>
// (fixed tree over its 256 threads) at partial[workgroup].
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
#include "common/pressure.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuCgOp op; };
BUBBLES_BUFFER_RO(0, double, p);
BUBBLES_BUFFER_RO(1, float, diag);
BUBBLES_BUFFER_WO(2, double, q);
BUBBLES_BUFFER_WO(3, double, partial);
const uint kLocal = BUBBLES_LOCAL_3D_X * BUBBLES_LOCAL_3D_Y * BUBBLES_LOCAL_3D_Z;
shared double s[kLocal];
void main() {
  const ivec3 g = ivec3(gl_GlobalInvocationID);
  const uint t = gl_LocalInvocationIndex;
  double acc = 0.0;
  if (g.x < op.nx && g.y < op.ny && g.z < op.nz) {
    const uint c = padded_index(g.x, g.y, g.z, op.nx, op.ny);
    const uint sy = padded_sy(op.nx), sz = padded_sz(op.nx, op.ny);
    precise double s6 = p[c - 1u] + p[c + 1u];
    s6 = s6 + p[c - sy];
    s6 = s6 + p[c + sy];
    s6 = s6 + p[c - sz];
    s6 = s6 + p[c + sz];
    const float d = diag[c];
    precise double qc = d != 0.0 ? double(d) * p[c] - s6 : 0.0;
    q[c] = qc;
    precise double pr = p[c] * qc;
    acc = pr;
  }
  s[t] = acc;
  barrier();
  for (uint w = kLocal / 2u; w > 0u; w >>= 1) {
    if (t < w) s[t] += s[t + w];
    barrier();
  }
  if (t == 0u) partial[workgroup_linear()] = s[0];
}
