#version 450
// New CG direction p = double(z) + beta p (beta from status[BUBBLES_CG_BETA]).
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
#include "common/pressure.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuCgOp op; };
BUBBLES_BUFFER_RO(0, float, z);
BUBBLES_BUFFER(1, double, p);
BUBBLES_BUFFER_RO(2, double, status);
void main() {
  const ivec3 g = ivec3(gl_GlobalInvocationID);
  if (g.x >= op.nx || g.y >= op.ny || g.z >= op.nz) return;
  const uint c = padded_index(g.x, g.y, g.z, op.nx, op.ny);
  precise double bp = status[BUBBLES_CG_BETA] * p[c];
  precise double v = double(z[c]) + bp;
  p[c] = v;
}
