#version 450
// level_set_curvature (sim/grid/curvature.cpp): kappa = div(grad phi / |grad phi|) (1/m)
// per cell, second-order central differences in double on index-clamped neighbours,
// inactive (size-1) axes contributing nothing, clamped to +-max(d - 1, 1) / dx (float)
// with d active axes. phi and kappa are unpadded cell arrays; one thread per cell.
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuProjectionSetup p; };
BUBBLES_BUFFER_RO(0, float, phi);
BUBBLES_BUFFER_WO(1, float, kappa);
ivec3 q;
double at(int di, int dj, int dk) {
  const int i = clamp(q.x + di, 0, p.nx - 1), j = clamp(q.y + dj, 0, p.ny - 1), k = clamp(q.z + dk, 0, p.nz - 1);
  return double(phi[uint(i) + uint(p.nx) * (uint(j) + uint(p.ny) * uint(k))]);
}
void main() {
  q = ivec3(gl_GlobalInvocationID);
  if (q.x >= p.nx || q.y >= p.ny || q.z >= p.nz) return;
  const bool on[3] = bool[3](p.nx > 1, p.ny > 1, p.nz > 1);
  const int dims = (on[0] ? 1 : 0) + (on[1] ? 1 : 0) + (on[2] ? 1 : 0);
  const double h = double(p.dx);
  precise float kmax = float(max(dims - 1, 1)) / p.dx;
  const ivec3 off[3] = ivec3[3](ivec3(1, 0, 0), ivec3(0, 1, 0), ivec3(0, 0, 1));
  double d1[3] = double[3](0.0, 0.0, 0.0);
  double d2[3][3] = double[3][3](double[3](0.0, 0.0, 0.0), double[3](0.0, 0.0, 0.0), double[3](0.0, 0.0, 0.0));
  const double c = at(0, 0, 0);
  for (int a = 0; a < 3; ++a) {
    if (!on[a]) continue;
    const ivec3 o = off[a];
    const double pp1 = at(o.x, o.y, o.z), mm1 = at(-o.x, -o.y, -o.z);
    precise double g1 = (pp1 - mm1) / (2.0 * h);
    precise double g2a = ((pp1 - 2.0 * c) + mm1) / (h * h);
    d1[a] = g1;
    d2[a][a] = g2a;
    for (int b = a + 1; b < 3; ++b) {
      if (!on[b]) continue;
      const ivec3 r = off[b];
      const double pp = at(o.x + r.x, o.y + r.y, o.z + r.z), mm = at(-o.x - r.x, -o.y - r.y, -o.z - r.z);
      const double pm = at(o.x - r.x, o.y - r.y, o.z - r.z), mp = at(-o.x + r.x, -o.y + r.y, -o.z + r.z);
      precise double dab = (((pp - pm) - mp) + mm) / ((4.0 * h) * h);
      d2[a][b] = dab;
      d2[b][a] = dab;
    }
  }
  const double x = d1[0], y = d1[1], z = d1[2];
  precise double g2 = (x * x + y * y) + z * z;
  precise double kv = 0.0;
  if (g2 > 1e-12LF) {
    precise double num = x * x * (d2[1][1] + d2[2][2]) + y * y * (d2[0][0] + d2[2][2]) + z * z * (d2[0][0] + d2[1][1]) -
                         2.0 * x * y * d2[0][1] - 2.0 * x * z * d2[0][2] - 2.0 * y * z * d2[1][2];
    precise double den = g2 * sqrt(g2);
    kv = num / den;
  }
  kappa[uint(q.x) + uint(p.nx) * (uint(q.y) + uint(p.ny) * uint(q.z))] = clamp(float(kv), -kmax, kmax);
}
