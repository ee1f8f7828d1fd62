#version 450
// CG update of PressureProjection::project: x = (x_set ? x : 0) + alpha p, r -= alpha q
// (alpha from status[BUBBLES_CG_ALPHA]; double), and this workgroup's max |r|
// (std::max order: a NaN r is skipped, as on the CPU).
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
#include "common/pressure.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuCgOp op; };
BUBBLES_BUFFER_RO(0, double, p);
BUBBLES_BUFFER_RO(1, double, q);
BUBBLES_BUFFER(2, double, x);
BUBBLES_BUFFER(3, double, r);
BUBBLES_BUFFER_RO(4, double, status);
BUBBLES_BUFFER_WO(5, double, partial);
const uint kLocal = BUBBLES_LOCAL_3D_X * BUBBLES_LOCAL_3D_Y * BUBBLES_LOCAL_3D_Z;
shared double s[kLocal];
void main() {
  const ivec3 g = ivec3(gl_GlobalInvocationID);
  const uint t = gl_LocalInvocationIndex;
  double m = 0.0;
  if (g.x < op.nx && g.y < op.ny && g.z < op.nz) {
    const uint c = padded_index(g.x, g.y, g.z, op.nx, op.ny);
    const double alpha = status[BUBBLES_CG_ALPHA];
    precise double xa = alpha * p[c];
    precise double xn = (op.mode != 0 ? x[c] : 0.0) + xa;
    x[c] = xn;
    precise double ra = alpha * q[c];
    precise double rn = r[c] - ra;
    r[c] = rn;
    const double v = abs(rn);
    m = 0.0 < v ? v : 0.0;
  }
  s[t] = m;
  barrier();
  for (uint w = kLocal / 2u; w > 0u; w >>= 1) {
    if (t < w) s[t] = s[t] < s[t + w] ? s[t + w] : s[t];
    barrier();
  }
  if (t == 0u) partial[workgroup_linear()] = s[0];
}
