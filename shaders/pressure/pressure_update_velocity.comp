#version 450
// PressureProjection::update_velocity, eq. (P2): u -= (x_1 - x_0) on faces between water
// cells, the ghost-fluid form with weight 1/theta (face_weight) on faces from water to
// air, open ghost or pinned cell (x = 0 there), untouched elsewhere; valid = 1 on the
// faces it set; with surface tension the air side holds sigma kappa (surface_value) instead
// of 0 (kappa: curvature, 1/m, unpadded, read only then). Faces of axis p.axis, one thread
// per face.
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
#include "common/pressure.glsl"
#include "pressure/surface_tension.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuProjectionSetup p; };
BUBBLES_BUFFER_RO(0, uint, kind);
BUBBLES_BUFFER_RO(1, float, phi);
BUBBLES_BUFFER_RO(2, double, x);
BUBBLES_BUFFER(3, float, u);
BUBBLES_BUFFER_WO(4, uint, valid);
BUBBLES_BUFFER_RO(5, float, kappa);
uint cell(ivec3 q) { return uint(q.x) + uint(p.nx) * (uint(q.y) + uint(p.ny) * uint(q.z)); }
void main() {
  ivec3 fr = ivec3(p.nx, p.ny, p.nz);
  fr[p.axis] += 1;
  const ivec3 f = ivec3(gl_GlobalInvocationID);
  if (f.x >= fr.x || f.y >= fr.y || f.z >= fr.z) return;
  const uint stride = p.axis == 0 ? 1u : (p.axis == 1 ? padded_sy(p.nx) : padded_sz(p.nx, p.ny));
  const uint c1 = padded_index(f.x, f.y, f.z, p.nx, p.ny), c0 = c1 - stride;
  ivec3 lo = f;
  lo[p.axis] -= 1;
  const uint fi = uint(f.x) + uint(fr.x) * (uint(f.y) + uint(fr.y) * uint(f.z));
  const uint k0 = kind[c0], k1 = kind[c1];
  const double sigma = sigma_scale_of(p);
  uint set = 0u;
  if (k0 == BUBBLES_PRESSURE_SOLID || k1 == BUBBLES_PRESSURE_SOLID) {
    set = 0u;
  } else if (k0 == BUBBLES_PRESSURE_WATER && k1 == BUBBLES_PRESSURE_WATER) {
    precise double dxp = x[c1] - x[c0];
    precise float v = u[fi] - float(dxp);
    u[fi] = v;
    set = 1u;
  } else if (k0 == BUBBLES_PRESSURE_WATER) {
    const float phi_w = phi[cell(lo)];
    const float phi_n = k1 == BUBBLES_PRESSURE_AIR ? phi[cell(f)] : 0.0;
    const float w = face_weight(k1, phi_w, phi_n);
    const double xi = (k1 == BUBBLES_PRESSURE_AIR && sigma != 0.0)
                          ? surface_value(sigma, phi_w, phi_n, kappa[cell(lo)], kappa[cell(f)])
                          : 0.0;
    precise double g = (xi - x[c0]) * double(w);
    precise float v = u[fi] - float(g);
    u[fi] = v;
    set = 1u;
  } else if (k1 == BUBBLES_PRESSURE_WATER) {
    const float phi_w = phi[cell(f)];
    const float phi_n = k0 == BUBBLES_PRESSURE_AIR ? phi[cell(lo)] : 0.0;
    const float w = face_weight(k0, phi_w, phi_n);
    const double xi = (k0 == BUBBLES_PRESSURE_AIR && sigma != 0.0)
                          ? surface_value(sigma, phi_w, phi_n, kappa[cell(f)], kappa[cell(lo)])
                          : 0.0;
    precise double g = (x[c1] - xi) * double(w);
    precise float v = u[fi] - float(g);
    u[fi] = v;
    set = 1u;
  }
  valid[fi] = set;
}
