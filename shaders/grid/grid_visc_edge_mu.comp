#version 450
// ViscositySolver::prepare (sim/grid/viscosity.cpp), edge viscosities: on every stacked
// edge of pair (a, b) the weight w_e (1 inside, 1/2 per no-slip wall, 0 on a free-slip
// wall) times the mean of the in-domain cells around the edge (eq. V2); 0 when a or b has
// one cell. p.total = edges of the three pairs.
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
#include "common/grid.glsl"
#include "common/dispatch.glsl"
#include "grid/grid_visc_common.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuViscosity p; };
BUBBLES_BUFFER_RO(0, float, mu);
BUBBLES_BUFFER_WO(1, float, edge_mu);
void main() {
  const uint n = dispatch_thread_index();
  if (n >= p.total) return;
  int q = 0;
  uint local = n;
  while (q < 2 && local >= visc_edge_count(p, q)) local -= visc_edge_count(p, q++);
  const int a = visc_pair_a(q), b = visc_pair_b(q);
  const ivec3 res = visc_res(p), e = array_coord(visc_edge_res(p, q), local);
  if (!visc_active(p, a) || !visc_active(p, b)) {
    edge_mu[n] = 0.0;
    return;
  }
  const double wa = e[a] == 0 ? visc_wall_weight(p, a, 0) : (e[a] == res[a] ? visc_wall_weight(p, a, 1) : 1.0LF);
  const double wb = e[b] == 0 ? visc_wall_weight(p, b, 0) : (e[b] == res[b] ? visc_wall_weight(p, b, 1) : 1.0LF);
  const double w = wa * wb;
  if (w == 0.0LF) {
    edge_mu[n] = 0.0;
    return;
  }
  double sum = 0.0LF;
  int cnt = 0;
  for (int da = 0; da < 2; ++da)
    for (int db = 0; db < 2; ++db) {
      ivec3 c = e;
      c[a] -= da;
      c[b] -= db;
      if (c[a] < 0 || c[a] >= res[a] || c[b] < 0 || c[b] >= res[b]) continue;
      sum += double(mu[array_index(res, c)]);
      ++cnt;
    }
  edge_mu[n] = float(w * sum / double(cnt));
}
