#version 450
// PressureProjection::assemble_two_phase, eq. (P3): per interior unknown cell the
// diagonal (sum of face coefficients, towards an open ghost w / theta_open, float, in face
// order -x,+x,-y,+y,-z,+z), the excess of the open faces (w (1/theta_open - 1)) and
// b = -net outflow (m/s, double); every other interior cell gets diag = 0 and b = 0
// (excess is left as it was, as on the CPU). With surface tension b also loses
// sum_f w_f J (pressure_jump between the cell and each non-solid, non-open neighbour;
// phi: level set, kappa: curvature in 1/m, both unpadded, read only then).
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
#include "common/pressure.glsl"
#include "pressure/surface_tension.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuProjectionSetup p; };
BUBBLES_BUFFER_RO(0, uint, kind);
BUBBLES_BUFFER_RO(1, float, cx);
BUBBLES_BUFFER_RO(2, float, cy);
BUBBLES_BUFFER_RO(3, float, cz);
BUBBLES_BUFFER_RO(4, float, u0);
BUBBLES_BUFFER_RO(5, float, u1);
BUBBLES_BUFFER_RO(6, float, u2);
BUBBLES_BUFFER_WO(7, float, diag);
BUBBLES_BUFFER(8, float, excess);
BUBBLES_BUFFER_WO(9, double, b);
BUBBLES_BUFFER_RO(10, float, phi);
BUBBLES_BUFFER_RO(11, float, kappa);
uint cell(int i, int j, int k) { return uint(i) + uint(p.nx) * (uint(j) + uint(p.ny) * uint(k)); }
float coef_at(int a, uint f) { return a == 0 ? cx[f] : (a == 1 ? cy[f] : cz[f]); }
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
  const double sigma = sigma_scale_of(p);
  precise float d = 0.0, e = 0.0;
  precise double jumps = 0.0;
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) {
      const uint nb = side == 1 ? c + stride[a] : c - stride[a];
      const uint kn = kind[nb];
      if (kn == BUBBLES_PRESSURE_SOLID) continue;
      const float w = coef_at(a, side == 1 ? nb : c);
      if (kn == BUBBLES_PRESSURE_OPEN) {
        precise float wd = w / kOpenTheta;
        precise float we = w * (1.0 / kOpenTheta - 1.0);
        d += wd;
        e += we;
        continue;
      }
      d += w;
      if (sigma != 0.0) {
        ivec3 o = q;
        o[a] += side == 1 ? 1 : -1;
        const uint cc = cell(q.x, q.y, q.z), cn = cell(o.x, o.y, o.z);
        const double j = pressure_jump(sigma, phi[cc], phi[cn], kappa[cc], kappa[cn]);
        precise double wj = double(w) * j;
        jumps += wj;
      }
    }
  diag[c] = d;
  excess[c] = e;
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
    precise double bc = -o - jumps;
    b[c] = bc;
  } else {
    b[c] = -o;
  }
}
