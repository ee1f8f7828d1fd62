#version 450
// PressureProjection::assemble, eq. (P1): per interior water cell the diagonal (sum of
// ghost-fluid face weights, float, in face order -x,+x,-y,+y,-z,+z) and the right side
// b = -net outflow (m/s, double), plus with surface tension the Dirichlet part
// sum over air faces of w * sigma kappa (surface_value); every other interior cell gets
// diag = 0 and b = 0. kappa (curvature, 1/m, unpadded) is read only with surface tension.
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
#include "common/pressure.glsl"
#include "pressure/surface_tension.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuProjectionSetup p; };
BUBBLES_BUFFER_RO(0, uint, kind);
BUBBLES_BUFFER_RO(1, float, phi);
BUBBLES_BUFFER_RO(2, float, u0);
BUBBLES_BUFFER_RO(3, float, u1);
BUBBLES_BUFFER_RO(4, float, u2);
BUBBLES_BUFFER_WO(5, float, diag);
BUBBLES_BUFFER_WO(6, double, b);
BUBBLES_BUFFER_RO(7, float, kappa);
uint cell(int i, int j, int k) { return uint(i) + uint(p.nx) * (uint(j) + uint(p.ny) * uint(k)); }
void main() {
  const ivec3 q = ivec3(gl_GlobalInvocationID);
  if (q.x >= p.nx || q.y >= p.ny || q.z >= p.nz) return;
  const uint c = padded_index(q.x, q.y, q.z, p.nx, p.ny);
  if (kind[c] != BUBBLES_PRESSURE_WATER) {
    diag[c] = 0.0;
    b[c] = 0.0;
    return;
  }
  const uint stride[3] = uint[3](1u, padded_sy(p.nx), padded_sz(p.nx, p.ny));
  const float phi_c = phi[cell(q.x, q.y, q.z)];
  const double sigma = sigma_scale_of(p);
  precise float d = 0.0;
  precise double dirichlet = 0.0;  // sum of w x_I over air faces (surface tension)
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) {
      const uint nb = side == 1 ? c + stride[a] : c - stride[a];
      const uint kn = kind[nb];
      float phi_n = 0.0;
      ivec3 o = q;
      if (kn == BUBBLES_PRESSURE_AIR) {
        o[a] += side == 1 ? 1 : -1;
        phi_n = phi[cell(o.x, o.y, o.z)];
      }
      const float w = face_weight(kn, phi_c, phi_n);
      d += w;
      if (kn == BUBBLES_PRESSURE_AIR && sigma != 0.0) {
        const double xi = surface_value(sigma, phi_c, phi_n, kappa[cell(q.x, q.y, q.z)], kappa[cell(o.x, o.y, o.z)]);
        precise double wx = double(w) * xi;
        dirichlet += wx;
      }
    }
  diag[c] = d;
  // net_outflow: the sum over faces of the outward velocity, in double, CPU order.
  const int fx = p.nx + 1, fy = p.ny + 1;
  const uint x0 = uint(q.x) + uint(fx) * (uint(q.y) + uint(p.ny) * uint(q.z));
  const uint y0 = uint(q.x) + uint(p.nx) * (uint(q.y) + uint(fy) * uint(q.z));
  const uint z0 = cell(q.x, q.y, q.z);
  precise double o = double(u0[x0 + 1u]) - double(u0[x0]);
  o = o + double(u1[y0 + uint(p.nx)]);
  o = o - double(u1[y0]);
  o = o + double(u2[z0 + uint(p.nx) * uint(p.ny)]);
  o = o - double(u2[z0]);
  if (sigma != 0.0) {
    precise double bc = -o + dirichlet;
    b[c] = bc;
  } else {
    b[c] = -o;
  }
}
