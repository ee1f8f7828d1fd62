#version 450
// ViscositySolver::prepare (sim/grid/viscosity.cpp), per stacked face: mask = 1 on the
// unknowns (active axis, not blocked by a closed/no-slip wall or an obstacle cell:
// SolidBoundary::face_blocked) and the inverse of the exact Jacobi diagonal
//   rho/dt + (2 mu_c0 + 2 mu_c1)/dx^2 + sum_edges c^2 w mu_e / dx^2,
// c = 2 for an edge on a no-slip wall, else 1 (eq. V2); 0 off the unknowns. In double.
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
#include "common/grid.glsl"
#include "common/dispatch.glsl"
#include "grid/grid_visc_common.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuViscosity p; };
BUBBLES_BUFFER_RO(0, uint, solid);
BUBBLES_BUFFER_RO(1, float, mu);
BUBBLES_BUFFER_RO(2, float, edge_mu);
BUBBLES_BUFFER_RO(3, float, rho);
BUBBLES_BUFFER_WO(4, uint, mask);
BUBBLES_BUFFER_WO(5, float, inv_diag);
void main() {
  const uint n = dispatch_thread_index();
  if (n >= p.total) return;
  int a;
  ivec3 f;
  visc_face_coord(p, n, a, f);
  const ivec3 res = visc_res(p), oa = visc_offset(a);
  bool blocked;
  if (f[a] == 0) blocked = p.walls.type[2 * a] != BUBBLES_WALL_OPEN;
  else if (f[a] == res[a]) blocked = p.walls.type[2 * a + 1] != BUBBLES_WALL_OPEN;
  else blocked = solid[array_index(res, f)] != 0u || solid[array_index(res, f - oa)] != 0u;
  const bool on = visc_active(p, a) && !blocked;
  mask[n] = on ? 1u : 0u;
  if (!on) {
    inv_diag[n] = 0.0;
    return;
  }
  double d = 0.0LF;
  if (f[a] > 0) d += 2.0LF * double(mu[array_index(res, f - oa)]);
  if (f[a] < res[a]) d += 2.0LF * double(mu[array_index(res, f)]);
  for (int b = 0; b < 3; ++b) {
    if (b == a || !visc_active(p, b)) continue;
    const int q = visc_pair_of(min(a, b), max(a, b));
    const double cl = f[b] == 0 ? 1.0LF - visc_ghost_sign(p, b, 0) : 1.0LF;
    const double ch = f[b] + 1 == res[b] ? 1.0LF - visc_ghost_sign(p, b, 1) : 1.0LF;
    d += cl * cl * double(edge_mu[visc_edge(p, q, f)]) + ch * ch * double(edge_mu[visc_edge(p, q, f + visc_offset(b))]);
  }
  const double dx = double(p.dx);
  const double inv_dx2 = 1.0LF / (dx * dx);
  inv_diag[n] = float(1.0LF / (double(rho[n]) * visc_inv_dt(p) + d * inv_dx2));
}
