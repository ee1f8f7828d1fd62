#version 450
// SPH pair forces of the bubbles (Hong et al. 2008): pressure eq. (4), cohesion eq. (8),
// vorticity confinement eq. (7) at the pair's mass centre. One thread per sorted slot t
// (particle i = sorted[t]) sums its neighbours j (slots s) within p.radius in the visit order of
// NeighborGrid::for_each_neighbor, in double, and writes only its own force: a gather,
// no float atomics. With p.cap != ~0 the list stops before the (cap+1)-th other (as
// compute_sph_forces_sorted), the particle is counted in capped_count[0] (integer
// atomic: order-independent); others[i] = others in the list (coincident included).
// Per-slot inputs come packed by sph_pair_pack (same values, slot order).
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
#include "sph/sph_neighbor_grid.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
#include "sph/sph_pair_kernels.glsl"
layout(push_constant) uniform Push { GpuSphPair p; };
BUBBLES_BUFFER_RO(0, uint, cell_start);
BUBBLES_BUFFER_RO(1, uint, sorted);
BUBBLES_BUFFER_RO(2, vec4, pos_r);  // per slot (x, y, z, r), sph_pair_pack
BUBBLES_BUFFER_RO(3, vec4, mrp);    // per slot (m, rho, P, 0)
BUBBLES_BUFFER_RO(4, vec4, om);     // per slot (omega (1/s), 0)
BUBBLES_BUFFER(5, float, fx);
BUBBLES_BUFFER(6, float, fy);
BUBBLES_BUFFER(7, float, fz);
BUBBLES_BUFFER_WO(8, uint, others_out);
BUBBLES_BUFFER(9, uint, capped_count);

void main() {
  const uint t = dispatch_thread_index();
  if (t >= p.grid.n) return;
  const bool pressure_on = (p.flags & BUBBLES_SPH_PRESSURE) != 0u;
  const bool cohesion_on = (p.flags & BUBBLES_SPH_COHESION) != 0u;
  const bool vorticity_on = (p.flags & BUBBLES_SPH_VORTICITY) != 0u;
  const bool limited = p.cap != 0xffffffffu;
  const uint i = sorted[t];
  const vec4 me = pos_r[t], me2 = mrp[t];
  const vec3 x = me.xyz;
  const float r_i = me.w, m_i = me2.x, rho_i = me2.y, P_i = me2.z;
  precise float h_i = p.support_scale * r_i;
  precise float V_i = rho_i > 0.0 ? m_i / rho_i : 0.0;
  const vec3 om_i = vorticity_on ? om[t].xyz : vec3(0.0);
  double ax = 0.0, ay = 0.0, az = 0.0;
  uint others = 0u;
  bool capped = false;
  if (p.radius > 0.0) {
    precise float r2 = p.radius * p.radius;
    precise float pad = p.radius * 1.0001;
    precise vec3 xlo = x - vec3(pad), xhi = x + vec3(pad);
    const ivec3 lo = sph_cell_coord(p.grid, xlo), hi = sph_cell_coord(p.grid, xhi);
    for (int k = lo.z; k <= hi.z && !capped; ++k) {
      for (int jr = lo.y; jr <= hi.y && !capped; ++jr) {
        const uint row = sph_cell_index(p.grid, ivec3(0, jr, k));
        const uint begin = cell_start[row + uint(lo.x)], end = cell_start[row + uint(hi.x) + 1u];
        for (uint s = begin; s < end; ++s) {
          vec3 rv;
          const vec4 o = pos_r[s];
          const float d2 = sph_dist2(x, o.xyz, rv);
          if (!(d2 < r2)) continue;
          if (s == t) continue;  // self
          if (limited && others == p.cap) {  // the (cap+1)-th other ends the list
            capped = true;
            break;
          }
          ++others;
          if (!(d2 > 0.0)) continue;  // coincident: no direction
          const vec4 o2 = mrp[s];
          precise float r = sqrt(d2);
          precise float inv_r = -1.0 / r;
          precise vec3 u = rv * inv_r;  // unit vector from i towards j
          const float r_j = o.w, m_j = o2.x, rho_j = o2.y, P_j = o2.z;
          precise float h_j = p.support_scale * r_j;
          // Central terms share u: f = u (a_pressure + a_cohesion).
          precise float a = 0.0;
          if (pressure_on) {  // eq. (4)
            precise float V_j = rho_j > 0.0 ? m_j / rho_j : 0.0;
            a += sph_pressure_pair_scalar(r, h_i, h_j, V_i, V_j, P_i, P_j, p.c_spiky);
          }
          if (cohesion_on) a += sph_cohesion_pair_scalar(d2, r_i, r_j, rho_i, rho_j, p.cohesion_k, p.c_coh);  // eq. (8)
          precise vec3 f = u * a;
          if (vorticity_on) {  // eq. (7), pairs |x_ij| < max(h_i, h_j)
            precise float h = max(h_i, h_j);
            if (d2 < h * h)
              f += sph_vorticity_pair_force_u(u, m_i, m_j, om_i, om[s].xyz, rho_i, p.vorticity_eps, p.omega_min);
          }
          ax += double(f.x);
          ay += double(f.y);
          az += double(f.z);
        }
      }
    }
  }
  if ((p.flags & BUBBLES_SPH_ADD) != 0u) {
    fx[i] = float(double(fx[i]) + ax);
    fy[i] = float(double(fy[i]) + ay);
    fz[i] = float(double(fz[i]) + az);
  } else {
    fx[i] = float(ax);
    fy[i] = float(ay);
    fz[i] = float(az);
  }
  if ((p.flags & BUBBLES_SPH_OTHERS) != 0u) others_out[i] = others;
  if (capped) atomicAdd(capped_count[0], 1u);
}
