// The viscosity operator out = (rho/dt) x + de/du (eq. V2; ViscositySolver::apply_masked:
// its interior fast path and its general path, term for term) on every stacked face, 0 off the unknowns, strains formed in double,
// plus the group partials of <x, out> (slot 1; slot 0 holds 0). Included by
// grid_visc_apply_d.comp (x double: the CG iterate) and grid_visc_apply_f.comp (x float:
// the CG direction) after `#define VISC_T double|float`. x must be 0 off the unknowns.
//   (de/du)_a(f) = (2/dx) [mu D_aa(f - o_a) - mu D_aa(f) + sum_b (c_lo T(f) - c_hi T(f + o_b))],
// T = w_e mu_e D_ab on the edges below and above f along b, c = 1 - s on a wall edge.
#include "layout.h"
#include "common/grid.glsl"
#include "common/dispatch.glsl"
#include "grid/grid_visc_common.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuViscosity p; };
BUBBLES_BUFFER_RO(0, VISC_T, x);
BUBBLES_BUFFER_RO(1, uint, mask);
BUBBLES_BUFFER_RO(2, float, mu);
BUBBLES_BUFFER_RO(3, float, edge_mu);
BUBBLES_BUFFER_RO(4, float, rho);
BUBBLES_BUFFER_WO(5, float, outv);
BUBBLES_BUFFER(6, double, partial);
BUBBLES_VISC_DEFINE_REDUCE2(partial)

double xa(int a, ivec3 c) { return double(x[visc_face(p, a, c)]); }

// D_ab at edge e = ((u_a(e) - u_a(e - o_b)) + (u_b(e) - u_b(e - o_a))) / (2 dx), a ghost
// s * (inside value) for a face outside the domain (ViscositySolver::edge_strain).
double edge_strain(int a, int b, ivec3 e) {
  const ivec3 res = visc_res(p);
  const bool b_lo = e[b] == 0, b_hi = e[b] == res[b];
  const bool a_lo = e[a] == 0, a_hi = e[a] == res[a];
  const double ua_hi_in = b_hi ? 0.0LF : xa(a, e);
  const double ua_lo_in = b_lo ? 0.0LF : xa(a, e - visc_offset(b));
  const double ub_hi_in = a_hi ? 0.0LF : xa(b, e);
  const double ub_lo_in = a_lo ? 0.0LF : xa(b, e - visc_offset(a));
  const double ua_hi = b_hi ? visc_ghost_sign(p, b, 1) * ua_lo_in : ua_hi_in;
  const double ua_lo = b_lo ? visc_ghost_sign(p, b, 0) * ua_hi_in : ua_lo_in;
  const double ub_hi = a_hi ? visc_ghost_sign(p, a, 1) * ub_lo_in : ub_hi_in;
  const double ub_lo = a_lo ? visc_ghost_sign(p, a, 0) * ub_hi_in : ub_lo_in;
  return ((ua_hi - ua_lo) + (ub_hi - ub_lo)) * (0.5LF / double(p.dx));
}

void face(uint n, inout double mx, inout double sm) {
  {
    if (mask[n] == 0u) {
      outv[n] = 0.0;
    } else {
      int a;
      ivec3 f;
      visc_face_coord(p, n, a, f);
      const ivec3 res = visc_res(p), oa = visc_offset(a);
      const double dx = double(p.dx), inv_dx = 1.0LF / dx, two_dx = 2.0LF / dx;
      const double xv = double(x[n]);
      // Interior faces (both cells in the domain, no edge on a wall): the CPU's fast path,
      // the same sums in the same order with flat strides and no boundary branches.
      bool inside = f[a] >= 1 && f[a] <= res[a] - 1;
      for (int b = 0; b < 3; ++b)
        if (b != a) inside = inside && (visc_active(p, b) ? f[b] >= 1 && f[b] <= res[b] - 2 : true);
      float o;
      if (inside) {
        const ivec3 fra = visc_face_res(p, a);
        const uint sa = array_index(fra, oa);
        const uint ic = array_index(res, f), cs = array_index(res, oa);
        const double d_lo = xv - double(x[n - sa]), d_hi = double(x[n + sa]) - xv;
        const double s = (double(mu[ic - cs]) * d_lo - double(mu[ic]) * d_hi) * inv_dx;
        double e = 0.0LF;
        for (int b = 0; b < 3; ++b) {
          if (b == a || !visc_active(p, b)) continue;
          const int q = visc_pair_of(min(a, b), max(a, b));
          const ivec3 ob = visc_offset(b), frb = visc_face_res(p, b), er = visc_edge_res(p, q);
          const uint sab = array_index(fra, ob), sba = array_index(frb, oa), sbb = array_index(frb, ob);
          const uint ib = visc_face(p, b, f), ie = visc_edge(p, q, f), seb = array_index(er, ob);
          const double dl = (xv - double(x[n - sab])) + (double(x[ib]) - double(x[ib - sba]));
          const uint ibu = ib + sbb;
          const double du = (double(x[n + sab]) - xv) + (double(x[ibu]) - double(x[ibu - sba]));
          e += double(edge_mu[ie]) * dl - double(edge_mu[ie + seb]) * du;
        }
        const double half_dx2 = 1.0LF / (dx * dx);
        o = float(double(rho[n]) * visc_inv_dt(p) * xv + two_dx * s + half_dx2 * e);
      } else {
        double s = 0.0LF;
        if (f[a] > 0) s += double(mu[array_index(res, f - oa)]) * (xv - xa(a, f - oa)) * inv_dx;
        if (f[a] < res[a]) s -= double(mu[array_index(res, f)]) * (xa(a, f + oa) - xv) * inv_dx;
        for (int b = 0; b < 3; ++b) {
          if (b == a || !visc_active(p, b)) continue;
          const int q = visc_pair_of(min(a, b), max(a, b));
          const ivec3 up = f + visc_offset(b);
          const double ml = double(edge_mu[visc_edge(p, q, f)]), mh = double(edge_mu[visc_edge(p, q, up)]);
          if (ml != 0.0LF) s += (f[b] == 0 ? 1.0LF - visc_ghost_sign(p, b, 0) : 1.0LF) * ml * edge_strain(a, b, f);
          if (mh != 0.0LF) s -= (up[b] == res[b] ? 1.0LF - visc_ghost_sign(p, b, 1) : 1.0LF) * mh * edge_strain(a, b, up);
        }
        o = float(double(rho[n]) * visc_inv_dt(p) * xv + two_dx * s);
      }
      outv[n] = o;
      sm += xv * double(o);
    }
  }
}
BUBBLES_VISC_DEFINE_REDUCING_MAIN(face)
