#version 450
// Pressure (Pa) = x rho dx / dt on interior cells (PressureProjection::pressure()),
// unpadded cell array; op.scale = rho dx / dt as the CPU rounds it (float).
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
#include "common/pressure.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuCgOp op; };
BUBBLES_BUFFER_RO(0, double, x);
BUBBLES_BUFFER_WO(1, float, pressure);
void main() {
  const ivec3 g = ivec3(gl_GlobalInvocationID);
  if (g.x >= op.nx || g.y >= op.ny || g.z >= op.nz) return;
  precise double v = x[padded_index(g.x, g.y, g.z, op.nx, op.ny)] * double(op.scale);
  pressure[uint(g.x) + uint(op.nx) * (uint(g.y) + uint(op.ny) * uint(g.z))] = float(v);
}
