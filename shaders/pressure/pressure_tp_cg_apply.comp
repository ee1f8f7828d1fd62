#version 450
// CG matrix product of the two-phase projection (PressureProjection::project, two_phase):
// q = A p in difference form, sum_f w_f (p_c - p_n) + excess_c p_c on unknown cells
// (diag != 0), 0 elsewhere (double, the CPU's order), and this workgroup's partial of
// <p, q> (fixed tree over its 256 threads) at partial[workgroup].
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
#include "common/pressure.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuCgOp op; };
BUBBLES_BUFFER_RO(0, double, p);
BUBBLES_BUFFER_RO(1, float, diag);
BUBBLES_BUFFER_RO(2, float, cx);
BUBBLES_BUFFER_RO(3, float, cy);
BUBBLES_BUFFER_RO(4, float, cz);
BUBBLES_BUFFER_RO(5, float, excess);
BUBBLES_BUFFER_WO(6, double, q);
BUBBLES_BUFFER_WO(7, double, partial);
const uint kLocal = BUBBLES_LOCAL_3D_X * BUBBLES_LOCAL_3D_Y * BUBBLES_LOCAL_3D_Z;
shared double s[kLocal];
void main() {
  const ivec3 g = ivec3(gl_GlobalInvocationID);
  const uint t = gl_LocalInvocationIndex;
  double acc = 0.0;
  if (g.x < op.nx && g.y < op.ny && g.z < op.nz) {
    const uint c = padded_index(g.x, g.y, g.z, op.nx, op.ny);
    const uint sy = padded_sy(op.nx), sz = padded_sz(op.nx, op.ny);
    const double pc = p[c];
    precise double s6 = double(cx[c]) * (pc - p[c - 1u]) + double(cx[c + 1u]) * (pc - p[c + 1u]);
    s6 = s6 + double(cy[c]) * (pc - p[c - sy]);
    s6 = s6 + double(cy[c + sy]) * (pc - p[c + sy]);
    s6 = s6 + double(cz[c]) * (pc - p[c - sz]);
    s6 = s6 + double(cz[c + sz]) * (pc - p[c + sz]);
    precise double ep = double(excess[c]) * pc;
    precise double qv = s6 + ep;
    const double qc = diag[c] != 0.0 ? qv : 0.0;
    q[c] = qc;
    precise double pr = pc * qc;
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
