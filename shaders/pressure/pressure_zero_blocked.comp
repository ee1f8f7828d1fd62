#version 450
// PressureProjection::zero_blocked_faces: faces of axis p.axis with a solid cell on either
// side get velocity 0 (the static solid's). One thread per face.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/pressure.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuProjectionSetup p; };
BUBBLES_BUFFER_RO(0, uint, kind);
BUBBLES_BUFFER(1, float, u);
void main() {
  ivec3 fr = ivec3(p.nx, p.ny, p.nz);
  fr[p.axis] += 1;
  const ivec3 f = ivec3(gl_GlobalInvocationID);
  if (f.x >= fr.x || f.y >= fr.y || f.z >= fr.z) return;
  const uint stride = p.axis == 0 ? 1u : (p.axis == 1 ? padded_sy(p.nx) : padded_sz(p.nx, p.ny));
  const uint c1 = padded_index(f.x, f.y, f.z, p.nx, p.ny), c0 = c1 - stride;
  if (kind[c0] == BUBBLES_PRESSURE_SOLID || kind[c1] == BUBBLES_PRESSURE_SOLID)
    u[uint(f.x) + uint(fr.x) * (uint(f.y) + uint(fr.y) * uint(f.z))] = 0.0;
}
