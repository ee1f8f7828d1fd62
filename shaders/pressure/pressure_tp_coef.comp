#version 450
// PressureProjection::assemble_two_phase, face coefficients of eq. (P3): on face (i,j,k)
// of axis op.axis (face_res, unpadded) between padded cells c0 = c1 - stride and
// c1 = index(i,j,k): w = 0 next to a solid, else rho_water / rho_f with rho_f of eq. (TP1)
// from the two cells' phi (an open ghost takes its interior cell's phi). Written at c1 of
// the padded coefficient array of the axis.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/pressure.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuTwoPhaseOp op; };
BUBBLES_BUFFER_RO(0, uint, kind);
BUBBLES_BUFFER_RO(1, float, phi);
BUBBLES_BUFFER_WO(2, float, coef);
uint cell(int i, int j, int k) { return uint(i) + uint(op.fnx) * (uint(j) + uint(op.fny) * uint(k)); }
/// liquid_fraction of two_phase.h.
float liquid_fraction(float phi0, float phi1) {
  const bool l0 = phi0 < 0.0, l1 = phi1 < 0.0;
  if (l0 && l1) return 1.0;
  if (!l0 && !l1) return 0.0;
  precise float t = phi0 / (phi0 - phi1);
  precise float u = 1.0 - t;
  return l0 ? t : u;
}
void main() {
  const ivec3 q = ivec3(gl_GlobalInvocationID);
  ivec3 o = ivec3(0);
  o[op.axis] = 1;
  const ivec3 fr = ivec3(op.fnx, op.fny, op.fnz) + o;
  if (q.x >= fr.x || q.y >= fr.y || q.z >= fr.z) return;
  const uint stride[3] = uint[3](1u, padded_sy(op.fnx), padded_sz(op.fnx, op.fny));
  const uint c1 = padded_index(q.x, q.y, q.z, op.fnx, op.fny);
  const uint c0 = c1 - stride[op.axis];
  const uint k0 = kind[c0], k1 = kind[c1];
  float w = 0.0;
  if (k0 != BUBBLES_PRESSURE_SOLID && k1 != BUBBLES_PRESSURE_SOLID) {
    const bool in0 = k0 != BUBBLES_PRESSURE_OPEN, in1 = k1 != BUBBLES_PRESSURE_OPEN;
    const ivec3 b = q - o;
    const float p0 = in0 ? phi[cell(b.x, b.y, b.z)] : phi[cell(q.x, q.y, q.z)];
    const float p1 = in1 ? phi[cell(q.x, q.y, q.z)] : p0;
    const float th = liquid_fraction(p0, p1);
    precise float lw = th * op.rho_water;
    precise float ga = (1.0 - th) * op.rho_air;
    precise float rho = lw + ga;
    precise float v = op.rho_water / rho;
    w = v;
  }
  coef[c1] = w;
}
