#version 450
// compute_face_densities (sim/grid/two_phase.h): eq. (TP1) rho_f = theta rho_l +
// (1 - theta) rho_g on every stacked face, theta = liquid_fraction of the segment between
// the face's two cells (a boundary face: its one cell on both sides).
// p.a = rho_l, p.b = rho_g (kg/m^3), p.total = faces.
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
#include "common/grid.glsl"
#include "common/dispatch.glsl"
#include "grid/grid_visc_common.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuViscosity p; };
BUBBLES_BUFFER_RO(0, float, phi);
BUBBLES_BUFFER_WO(1, float, rho);
void main() {
  const uint f = dispatch_thread_index();
  if (f >= p.total) return;
  int a;
  ivec3 c;
  visc_face_coord(p, f, a, c);
  const ivec3 res = visc_res(p), o = visc_offset(a);
  const int lo = c[a] == 0 ? 0 : -1, hi = c[a] == res[a] ? -1 : 0;
  const float p0 = phi[array_index(res, c + lo * o)], p1 = phi[array_index(res, c + hi * o)];
  const bool l0 = p0 < 0.0, l1 = p1 < 0.0;
  float th;
  if (l0 && l1) th = 1.0;
  else if (!l0 && !l1) th = 0.0;
  else {
    precise const float d = p0 - p1;
    precise const float t = p0 / d;
    precise const float u = 1.0 - t;
    th = l0 ? t : u;
  }
  precise const float r = th * p.a + (1.0 - th) * p.b;
  rho[f] = r;
}
