#version 450
// PressureProjection::update_velocity_two_phase, eq. (P3): u -= w_f (x_1 - x_0 - J) on
// faces between open (unknown or pinned) cells (J = pressure_jump with surface tension,
// phi and kappa unpadded, read only then; 0 without), with an open ghost
// holding p = 0 on the wall plane (x_1 / theta_open or -x_0 / theta_open); blocked faces
// untouched and valid = 0, valid = 1 elsewhere. Faces of axis p.axis, one thread each.
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
#include "common/pressure.glsl"
#include "pressure/surface_tension.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuProjectionSetup p; };
BUBBLES_BUFFER_RO(0, uint, kind);
BUBBLES_BUFFER_RO(1, float, coef);
BUBBLES_BUFFER_RO(2, double, x);
BUBBLES_BUFFER(3, float, u);
BUBBLES_BUFFER_WO(4, uint, valid);
BUBBLES_BUFFER_RO(5, float, phi);
BUBBLES_BUFFER_RO(6, float, kappa);
uint cell(ivec3 q) { return uint(q.x) + uint(p.nx) * (uint(q.y) + uint(p.ny) * uint(q.z)); }
void main() {
  ivec3 fr = ivec3(p.nx, p.ny, p.nz);
  fr[p.axis] += 1;
  const ivec3 f = ivec3(gl_GlobalInvocationID);
  if (f.x >= fr.x || f.y >= fr.y || f.z >= fr.z) return;
  const uint stride = p.axis == 0 ? 1u : (p.axis == 1 ? padded_sy(p.nx) : padded_sz(p.nx, p.ny));
  const uint c1 = padded_index(f.x, f.y, f.z, p.nx, p.ny), c0 = c1 - stride;
  const uint fi = uint(f.x) + uint(fr.x) * (uint(f.y) + uint(fr.y) * uint(f.z));
  const uint k0 = kind[c0], k1 = kind[c1];
  if (k0 == BUBBLES_PRESSURE_SOLID || k1 == BUBBLES_PRESSURE_SOLID) {
    valid[fi] = 0u;
    return;
  }
  const double w = double(coef[c1]);
  precise double dx;
  if (k0 == BUBBLES_PRESSURE_OPEN) dx = x[c1] / double(kOpenTheta);
  else if (k1 == BUBBLES_PRESSURE_OPEN) dx = -x[c0] / double(kOpenTheta);
  else {
    dx = x[c1] - x[c0];
    const double sigma = sigma_scale_of(p);
    if (sigma != 0.0) {
      ivec3 lo = f;
      lo[p.axis] -= 1;
      const uint a0 = cell(lo), a1 = cell(f);
      dx = dx - pressure_jump(sigma, phi[a0], phi[a1], kappa[a0], kappa[a1]);
    }
  }
  precise double wd = w * dx;
  precise float nu = u[fi] - float(wd);
  u[fi] = nu;
  valid[fi] = 1u;
}
