#version 450
// copy_rhs of multigrid.cpp: the fine level's float right side b = float(r) on interior
// cells (r: the CG residual, double, 0 outside fluid).
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
#include "common/pressure.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuCgOp op; };
BUBBLES_BUFFER_RO(0, double, r);
BUBBLES_BUFFER_WO(1, float, b);
void main() {
  const ivec3 q = ivec3(gl_GlobalInvocationID);
  if (q.x >= op.nx || q.y >= op.ny || q.z >= op.nz) return;
  const uint c = padded_index(q.x, q.y, q.z, op.nx, op.ny);
  b[c] = float(r[c]);
}
