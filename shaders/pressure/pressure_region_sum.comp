#version 450
// Pinned residual of an enclosed region (PressureProjection::pinned_residual): this
// workgroup's partial of the sum of r over the cells labelled op.slot (the region's cells
// but its pinned seed).
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
#include "common/pressure.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuCgOp op; };
BUBBLES_BUFFER_RO(0, double, r);
BUBBLES_BUFFER_RO(1, int, label);
BUBBLES_BUFFER_WO(2, double, partial);
const uint kLocal = BUBBLES_LOCAL_3D_X * BUBBLES_LOCAL_3D_Y * BUBBLES_LOCAL_3D_Z;
shared double s[kLocal];
void main() {
  const ivec3 g = ivec3(gl_GlobalInvocationID);
  const uint t = gl_LocalInvocationIndex;
  double acc = 0.0;
  if (g.x < op.nx && g.y < op.ny && g.z < op.nz) {
    const uint c = padded_index(g.x, g.y, g.z, op.nx, op.ny);
    if (label[c] == op.slot) acc = r[c];
  }
  s[t] = acc;
  barrier();
  for (uint w = kLocal / 2u; w > 0u; w >>= 1) {
    if (t < w) s[t] += s[t + w];
    barrier();
  }
  if (t == 0u) partial[workgroup_linear()] = s[0];
}
