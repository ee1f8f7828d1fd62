#version 450
// ||b||_inf of the right side with the CPU's finiteness test: this workgroup's max |b|,
// or NaN when one of its values is NaN or infinite.
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
#include "common/pressure.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuCgOp op; };
BUBBLES_BUFFER_RO(0, double, b);
BUBBLES_BUFFER_WO(1, double, partial);
const uint kLocal = BUBBLES_LOCAL_3D_X * BUBBLES_LOCAL_3D_Y * BUBBLES_LOCAL_3D_Z;
shared double s[kLocal];
shared uint bad;
void main() {
  const ivec3 g = ivec3(gl_GlobalInvocationID);
  const uint t = gl_LocalInvocationIndex;
  if (t == 0u) bad = 0u;
  barrier();
  double m = 0.0;
  if (g.x < op.nx && g.y < op.ny && g.z < op.nz) {
    const double v = b[padded_index(g.x, g.y, g.z, op.nx, op.ny)];
    if (isnan(v) || isinf(v)) bad = 1u;
    m = abs(v);
  }
  s[t] = m;
  barrier();
  for (uint w = kLocal / 2u; w > 0u; w >>= 1) {
    if (t < w) s[t] = s[t] < s[t + w] ? s[t + w] : s[t];
    barrier();
  }
  if (t == 0u) {
    const double zero = 0.0;
    partial[workgroup_linear()] = bad != 0u ? zero / zero : s[0];
  }
}
