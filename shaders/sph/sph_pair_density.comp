#version 450
// Adaptive-radius SPH density and pressure (Hong et al. 2008 §3.2, eq. (4); Adams et al.
// 2007): rho_i = sum_j m_j W_poly6(|x_i - x_j|, h_i) in double, in the visit order of
// NeighborGrid::for_each_neighbor, P_i = k rho_i. One thread per sorted slot t (particle
// sorted[t]); a gather, no atomics. Uncapped (d.cap = ~0): as compute_sph_density.
// Capped: the neighbour list of compute_sph_forces_sorted (particles within d.radius, at
// most d.cap others, the first in visit order), the self term always counted.
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
#include "sph/sph_neighbor_grid.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuSphDensity d; };
BUBBLES_BUFFER_RO(0, uint, cell_start);
BUBBLES_BUFFER_RO(1, uint, sorted);
BUBBLES_BUFFER_RO(2, vec4, xyzm);  // per slot (x, y, z, m), sph_pair_pack_density
BUBBLES_BUFFER_RO(3, float, radius);
BUBBLES_BUFFER_WO(4, float, density);
BUBBLES_BUFFER_WO(5, float, pressure);
void main() {
  const uint t = dispatch_thread_index();
  if (t >= d.grid.n) return;
  const uint i = sorted[t];
  const vec4 me = xyzm[t];
  const vec3 x = me.xyz;
  precise float h = d.support_scale * radius[i];
  const bool capped = d.cap != 0xffffffffu;
  const float qr = capped ? d.radius : h;  // query radius (m)
  precise float h2 = h * h;
  precise float inv_h2 = 1.0 / h2;
  precise float c6 = d.c_poly6 / (h * h * h);
  double rho = 0.0;
  bool self_seen = false;
  if (qr > 0.0) {
    precise float r2 = qr * qr;
    precise float pad = qr * 1.0001;
    precise vec3 xlo = x - vec3(pad), xhi = x + vec3(pad);
    const ivec3 lo = sph_cell_coord(d.grid, xlo), hi = sph_cell_coord(d.grid, xhi);
    uint others = 0u;
    bool done = false;
    for (int k = lo.z; k <= hi.z && !done; ++k) {
      for (int j = lo.y; j <= hi.y && !done; ++j) {
        const uint row = sph_cell_index(d.grid, ivec3(0, j, k));
        const uint begin = cell_start[row + uint(lo.x)], end = cell_start[row + uint(hi.x) + 1u];
        for (uint s = begin; s < end; ++s) {
          vec3 rv;
          const vec4 o = xyzm[s];
          const float d2 = sph_dist2(x, o.xyz, rv);
          if (!(d2 < r2)) continue;
          if (capped) {
            if (s == t) {
              self_seen = true;
            } else {
              if (others == d.cap) {  // the (cap+1)-th other ends the list
                done = true;
                break;
              }
              ++others;
            }
          }
          // poly6_w_r2(d2, h): 315/(64 pi h^3) (1 - d2/h^2)^3 inside the support.
          if (d2 < h2) {
            precise float q = 1.0 - d2 * inv_h2;
            if (q > 0.0) {
              precise float w = c6 * q * q * q;
              rho += double(o.w) * double(w);
            }
          }
        }
      }
    }
  }
  if (capped && !self_seen) rho += double(me.w) * double(c6);  // self term cut off by the cap
  const float rho_f = float(rho);
  density[i] = rho_f;
  pressure[i] = d.pressure_k * rho_f;  // eq. (4): P = k rho
}
