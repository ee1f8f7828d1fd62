#include "sim/grid/viscosity.h"

#include <cmath>
#include <string>
#include "sim/core/error.h"
#include "sim/core/parallel.h"
#include "sim/levelset/level_set.h"

namespace bubbles {
namespace {

template <class T>
void fit(Array3<T>& a, Vec3i size) {
  if (a.size() != size) a.resize(size, T{});
}

// NaN-sticky max of |values| (a NaN anywhere makes the result NaN).
inline double nan_max(double m, double v) {
  if (m != m) return m;
  if (v != v) return v;
  return v > m ? v : m;
}

// Edge arrays: pair p joins axes kPairA[p] < kPairB[p]; 0 = xy, 1 = xz, 2 = yz.
constexpr int kPairA[3] = {0, 0, 1};
constexpr int kPairB[3] = {1, 2, 2};
inline int pair_of(int a, int b) { return a + b - 1; }  // (0,1)->0, (0,2)->1, (1,2)->2

}  // namespace

// One pass over every x-row of every face array (all three axes), parallel over rows;
// f(a, j, k, row) with `row` a global row id in [0, face_rows_) used for row partials.
template <class F>
void ViscositySolver::for_face_rows(F&& f) const {
  const int total = int(face_rows_);
  parallel_for_3d(Vec3i(1, total, 1), [&](int, int row, int) {
    int a = 0, r = row;
    while (r >= row_count_[a]) r -= row_count_[a++];
    const Vec3i fr = face_res_[a];
    f(a, r % fr.y, r / fr.y, row);
  });
}

double ViscositySolver::sum_partials(int slot) const {
  double s = 0;
  for (int64_t r = 0; r < face_rows_; ++r) s += partial_[size_t(2 * r + slot)];
  return s;
}

double ViscositySolver::max_partials(int slot) const {
  double m = 0;
  for (int64_t r = 0; r < face_rows_; ++r) m = nan_max(m, partial_[size_t(2 * r + slot)]);
  return m;
}

void ViscositySolver::prepare(const GridDesc& g, const SolidBoundary& solids, const Array3f& mu,
                              const MacVelocity& rho, float dt) {
  BUBBLES_CHECK(mu.size() == g.res);
  BUBBLES_CHECK_GT(dt, 0.0f);
  res_ = g.res;
  dx_ = double(g.dx);
  inv_dt_ = 1.0 / double(dt);
  face_rows_ = 0;
  for (int a = 0; a < 3; ++a) {
    active_[a] = g.res[a] > 1;
    face_res_[a] = g.face_res(a);
    row_count_[a] = face_res_[a].y * face_res_[a].z;
    face_rows_ += row_count_[a];
    BUBBLES_CHECK(rho[a].size() == face_res_[a]);
    for (int side = 0; side < 2; ++side) {
      const bool no_slip = solids.walls[size_t(wall_index(a, side))] == WallType::NoSlip;
      // Zero shear on Closed/Open walls: edges on them carry no stress. No-slip walls: the
      // edge holds half its volume in the domain and sees the ghost -u (factor 1 - s = 2).
      wall_weight_[a][side] = no_slip ? 0.5 : 0.0;
      ghost_sign_[a][side] = no_slip ? -1.0 : 1.0;
    }
  }
  partial_.resize(size_t(2 * face_rows_));  // capacity is kept across calls

  for (int a = 0; a < 3; ++a) {
    fit(mask_[a], face_res_[a]);
    fit(inv_diag_[a], face_res_[a]);
    fit(x_[a], face_res_[a]);
    fit(r_[a], face_res_[a]);
    fit(p_[a], face_res_[a]);
    fit(ap_[a], face_res_[a]);
    fit(edge_mu_[a], res_ + axis_offset(kPairA[a]) + axis_offset(kPairB[a]));
  }

  // Unknown faces: active axis, not blocked by a wall or an obstacle.
  for (int a = 0; a < 3; ++a)
    parallel_for_3d(face_res_[a], [&](int i, int j, int k) {
      mask_[a](i, j, k) = uint8_t(active_[a] && !solids.face_blocked(g, a, i, j, k));
    });

  // Edge weight w_e (1 inside, 1/2 per no-slip wall, 0 on a free-slip wall) times the edge
  // viscosity, the mean of the in-domain cells around the edge.
  for (int p = 0; p < 3; ++p) {
    const int a = kPairA[p], b = kPairB[p];
    Array3f& m = edge_mu_[p];
    if (!active_[a] || !active_[b]) {
      m.fill(0.0f);
      continue;
    }
    parallel_for_3d(m.size(), [&](int i, int j, int k) {
      const Vec3i e(i, j, k);
      auto side_weight = [&](int ax) {
        return e[ax] == 0 ? wall_weight_[ax][0] : (e[ax] == res_[ax] ? wall_weight_[ax][1] : 1.0);
      };
      const double w = side_weight(a) * side_weight(b);
      if (w == 0.0) {
        m(e) = 0.0f;
        return;
      }
      double sum = 0;
      int n = 0;
      for (int da = 0; da < 2; ++da)
        for (int db = 0; db < 2; ++db) {
          Vec3i c = e;
          c[a] -= da;
          c[b] -= db;
          if (c[a] < 0 || c[a] >= res_[a] || c[b] < 0 || c[b] >= res_[b]) continue;
          sum += double(mu(c));
          ++n;
        }
      m(e) = float(w * sum / double(n));
    });
  }

  // Exact Jacobi diagonal: rho/dt + (2 mu_c0 + 2 mu_c1)/dx^2 + sum_edges c^2 w mu_e / dx^2,
  // c = 2 for an edge on a no-slip wall (the ghost doubles the face's weight), else 1.
  const double inv_dx2 = 1.0 / (dx_ * dx_);
  for (int a = 0; a < 3; ++a) {
    const Vec3i oa = axis_offset(a);
    parallel_for_3d(face_res_[a], [&](int i, int j, int k) {
      const Vec3i f(i, j, k);
      if (!mask_[a](f)) {
        inv_diag_[a](f) = 0.0f;
        return;
      }
      double d = 0;
      if (f[a] > 0) d += 2.0 * double(mu(f - oa));
      if (f[a] < res_[a]) d += 2.0 * double(mu(f));
      for (int b = 0; b < 3; ++b) {
        if (b == a || !active_[b]) continue;
        const Array3f& m = edge_mu_[pair_of(a, b)];
        const double cl = f[b] == 0 ? 1.0 - ghost_sign_[b][0] : 1.0;
        const double ch = f[b] + 1 == res_[b] ? 1.0 - ghost_sign_[b][1] : 1.0;
        d += cl * cl * double(m(f)) + ch * ch * double(m(f + axis_offset(b)));
      }
      inv_diag_[a](f) = float(1.0 / (double(rho[a](f)) * inv_dt_ + d * inv_dx2));
    });
  }
}

// D_ab at edge e = ((u_a(e) - u_a(e - o_b)) + (u_b(e) - u_b(e - o_a))) / (2 dx), with the
// ghost s * (inside value) for a face outside the domain (s = -1 on no-slip walls). Only
// called on edges of nonzero weight, so a ghost is always across a no-slip wall.
template <class T>
double ViscositySolver::edge_strain(int a, int b, Vec3i e, const Faces<T>& x) const {
  const Array3<T>& ua = x[a];
  const Array3<T>& ub = x[b];
  const bool b_lo = e[b] == 0, b_hi = e[b] == res_[b];
  const bool a_lo = e[a] == 0, a_hi = e[a] == res_[a];
  const double ua_hi_in = b_hi ? 0.0 : double(ua(e));
  const double ua_lo_in = b_lo ? 0.0 : double(ua(e - axis_offset(b)));
  const double ub_hi_in = a_hi ? 0.0 : double(ub(e));
  const double ub_lo_in = a_lo ? 0.0 : double(ub(e - axis_offset(a)));
  const double ua_hi = b_hi ? ghost_sign_[b][1] * ua_lo_in : ua_hi_in;
  const double ua_lo = b_lo ? ghost_sign_[b][0] * ua_hi_in : ua_lo_in;
  const double ub_hi = a_hi ? ghost_sign_[a][1] * ub_lo_in : ub_hi_in;
  const double ub_lo = a_lo ? ghost_sign_[a][0] * ub_hi_in : ub_lo_in;
  return ((ua_hi - ua_lo) + (ub_hi - ub_lo)) * (0.5 / dx_);
}

// out = (rho/dt) x + de/du (eq. V2) on unknown faces, 0 elsewhere, matrix-free with the
// strains formed on the fly in double. x must be 0 on every non-unknown face. With
// dot_slot >= 0 the row partials of x . out go to that slot.
//   (de/du)_a(f) = (2/dx) [mu D_aa(f - o_a) - mu D_aa(f) + sum_b (c_lo T(f) - c_hi T(f + o_b))],
// T = w_e mu_e D_ab on the edges below and above f along b, c = 1 - s on a wall edge.
template <class T>
void ViscositySolver::apply_masked(const Array3f& mu, const MacVelocity& rho, const Faces<T>& x, MacVelocity& out,
                                   int dot_slot) {
  const double inv_dx = 1.0 / dx_, two_dx = 2.0 / dx_;
  const double half_dx2 = 1.0 / (dx_ * dx_);  // (2/dx) * (1/(2 dx)) for the edge terms
  for_face_rows([&](int a, int j, int k, int row) {
    const Vec3i fr = face_res_[a];
    const Vec3i oa = axis_offset(a);
    const Array3<T>& xa = x[a];
    const size_t row0 = xa.index(0, j, k);
    float* o_row = &out[a][row0];
    const uint8_t* m_row = &mask_[a][row0];
    if (!active_[a]) {
      for (int i = 0; i < fr.x; ++i) o_row[i] = 0.0f;
      if (dot_slot >= 0) partial_[size_t(2 * row + dot_slot)] = 0.0;
      return;
    }
    double dot = 0;
    // Any face: walls, ghosts and edge weights handled term by term.
    auto general = [&](int i) {
      const Vec3i f(i, j, k);
      const double xv = double(xa(f));
      double s = 0;
      if (f[a] > 0) s += double(mu(f - oa)) * (xv - double(xa(f - oa))) * inv_dx;
      if (f[a] < res_[a]) s -= double(mu(f)) * (double(xa(f + oa)) - xv) * inv_dx;
      for (int b = 0; b < 3; ++b) {
        if (b == a || !active_[b]) continue;
        const Array3f& m = edge_mu_[pair_of(a, b)];
        const Vec3i up = f + axis_offset(b);
        const double ml = double(m(f)), mh = double(m(up));
        if (ml != 0.0) s += (f[b] == 0 ? 1.0 - ghost_sign_[b][0] : 1.0) * ml * edge_strain(a, b, f, x);
        if (mh != 0.0) s -= (up[b] == res_[b] ? 1.0 - ghost_sign_[b][1] : 1.0) * mh * edge_strain(a, b, up, x);
      }
      return double(rho[a](f)) * inv_dt_ * xv + two_dx * s;
    };
    // Interior faces (both cells in the domain, no edge on a wall): the same sum with flat
    // indices and no boundary branches. Range along x, and whether row (j, k) qualifies.
    auto range = [&](int c, int& lo, int& hi) {  // inclusive range of f[c] for interior faces
      if (c == a) lo = 1, hi = res_[a] - 1;
      else if (active_[c]) lo = 1, hi = res_[c] - 2;
      else lo = 0, hi = 0;
    };
    int lo = 0, hi = 0;
    bool row_inside = true;
    range(1, lo, hi);
    row_inside = row_inside && j >= lo && j <= hi;
    range(2, lo, hi);
    row_inside = row_inside && k >= lo && k <= hi;
    range(0, lo, hi);
    const int fast_begin = row_inside ? lo : 0, fast_end = row_inside ? hi + 1 : 0;

    const T* xp = xa.data();
    const float* mu_p = mu.data();
    const float* rho_p = &rho[a][row0];
    const int64_t sa = int64_t(xa.index(oa.x, oa.y, oa.z));       // stride of x_a along a
    const int64_t cs = int64_t(mu.index(oa.x, oa.y, oa.z));       // stride of cells along a
    const int64_t c0 = row_inside ? int64_t(mu.index(0, j, k)) : 0;
    struct Other { const T* xb; const float* m; int64_t sab, sba, sbb, seb, ib0, ie0; };
    Other other[2];
    int n_other = 0;
    for (int b = 0; b < 3; ++b) {
      if (b == a || !active_[b]) continue;
      const Vec3i ob = axis_offset(b);
      const Array3<T>& xb = x[b];
      const Array3f& m = edge_mu_[pair_of(a, b)];
      Other& q = other[n_other++];
      q.xb = xb.data();
      q.m = m.data();
      q.sab = int64_t(xa.index(ob.x, ob.y, ob.z));
      q.sba = int64_t(xb.index(oa.x, oa.y, oa.z));
      q.sbb = int64_t(xb.index(ob.x, ob.y, ob.z));
      q.seb = int64_t(m.index(ob.x, ob.y, ob.z));
      q.ib0 = row_inside ? int64_t(xb.index(0, j, k)) : 0;
      q.ie0 = row_inside ? int64_t(m.index(0, j, k)) : 0;
    }
    for (int i = 0; i < fr.x; ++i) {
      if (!m_row[i]) {
        o_row[i] = 0.0f;
        continue;
      }
      double v;
      const double xv = double(xp[row0 + size_t(i)]);
      if (i >= fast_begin && i < fast_end) {
        const int64_t ia = int64_t(row0) + i, ic = c0 + i;
        const double d_lo = xv - double(xp[ia - sa]), d_hi = double(xp[ia + sa]) - xv;
        const double s = (double(mu_p[ic - cs]) * d_lo - double(mu_p[ic]) * d_hi) * inv_dx;
        double e = 0;
        for (int n = 0; n < n_other; ++n) {
          const Other& q = other[n];
          const int64_t ib = q.ib0 + i, ie = q.ie0 + i;
          const double dl = (xv - double(xp[ia - q.sab])) + (double(q.xb[ib]) - double(q.xb[ib - q.sba]));
          const int64_t ibu = ib + q.sbb;
          const double du = (double(xp[ia + q.sab]) - xv) + (double(q.xb[ibu]) - double(q.xb[ibu - q.sba]));
          e += double(q.m[ie]) * dl - double(q.m[ie + q.seb]) * du;
        }
        v = double(rho_p[i]) * inv_dt_ * xv + two_dx * s + half_dx2 * e;
      } else {
        v = general(i);
      }
      const float o = float(v);
      o_row[i] = o;
      dot += xv * double(o);
    }
    if (dot_slot >= 0) partial_[size_t(2 * row + dot_slot)] = dot;
  });
}

void ViscositySolver::apply(const GridDesc& g, const SolidBoundary& solids, const Array3f& mu,
                            const MacVelocity& rho, float dt, const MacVelocity& u, MacVelocity& out) {
  prepare(g, solids, mu, rho, dt);
  for (int a = 0; a < 3; ++a) {
    fit(out[a], face_res_[a]);
    BUBBLES_CHECK(u[a].size() == face_res_[a]);
  }
  // Blocked faces of the input count as 0.
  for_face_rows([&](int a, int j, int k, int) {
    for (int i = 0; i < face_res_[a].x; ++i) p_[a](i, j, k) = mask_[a](i, j, k) ? u[a](i, j, k) : 0.0f;
  });
  apply_masked(mu, rho, p_.comp, out, -1);
}

ViscosityResult ViscositySolver::solve(const GridDesc& g, const SolidBoundary& solids, const Array3f& mu,
                                       const MacVelocity& rho, float dt, MacVelocity& u, const ViscositySettings& s) {
  prepare(g, solids, mu, rho, dt);
  for (int a = 0; a < 3; ++a) BUBBLES_CHECK(u[a].size() == face_res_[a]);
  ViscosityResult result;
  // b = rho u* / dt (rounded to float, as A x is) on unknown faces; u keeps u* until the end.
  auto rhs = [&](int a, int i, int j, int k) {
    return double(float(double(rho[a](i, j, k)) * inv_dt_ * double(u[a](i, j, k))));
  };

  // x = u* (0 on blocked faces); slot 0: max |b|.
  for_face_rows([&](int a, int j, int k, int row) {
    double m = 0;
    for (int i = 0; i < face_res_[a].x; ++i) {
      const bool on = mask_[a](i, j, k) != 0;
      x_[a](i, j, k) = on ? double(u[a](i, j, k)) : 0.0;
      if (on) m = nan_max(m, std::abs(rhs(a, i, j, k)));
    }
    partial_[size_t(2 * row)] = m;
  });
  const double bnorm = max_partials(0);

  // r = b - A x; slot 0: max |r|, slot 1: r . z with z = r / diag.
  double rnorm = 0, rz = 0;
  auto residual = [&]() {
    apply_masked(mu, rho, x_, ap_, -1);
    for_face_rows([&](int a, int j, int k, int row) {
      double m = 0, d = 0;
      for (int i = 0; i < face_res_[a].x; ++i) {
        const double r = mask_[a](i, j, k) ? rhs(a, i, j, k) - double(ap_[a](i, j, k)) : 0.0;
        r_[a](i, j, k) = float(r);
        m = nan_max(m, std::abs(r));
        d += r * r * double(inv_diag_[a](i, j, k));
      }
      partial_[size_t(2 * row)] = m;
      partial_[size_t(2 * row + 1)] = d;
    });
    rnorm = max_partials(0);
    rz = sum_partials(1);
  };
  // p = z + beta p.
  auto update_direction = [&](double beta) {
    for_face_rows([&](int a, int j, int k, int) {
      for (int i = 0; i < face_res_[a].x; ++i)
        p_[a](i, j, k) = float(double(r_[a](i, j, k)) * double(inv_diag_[a](i, j, k)) + beta * double(p_[a](i, j, k)));
    });
  };
  auto non_finite = [](const char* what, double v) {
    throw NumericalError(std::string("viscosity solve: non-finite ") + what + " (" + std::to_string(v) +
                         "): NaN or Inf in the velocity, viscosity or density");
  };
  // u = x (blocked faces 0).
  auto write_back = [&]() {
    for_face_rows([&](int a, int j, int k, int) {
      for (int i = 0; i < face_res_[a].x; ++i) u[a](i, j, k) = float(x_[a](i, j, k));
    });
  };

  residual();
  if (!std::isfinite(bnorm)) non_finite("right-hand side", bnorm);
  if (!std::isfinite(rnorm)) non_finite("residual", rnorm);
  if (bnorm == 0.0) {  // u* = 0 on every unknown face: u = 0 solves the system exactly
    result.converged = rnorm == 0.0;
    write_back();
    return result;
  }
  const double target = double(s.tolerance) * bnorm;
  double last_true = rnorm;  // true residual at the last (re)start
  result.residual = rnorm / bnorm;
  result.converged = rnorm <= target;

  update_direction(0.0);
  while (!result.converged && result.iterations < s.max_iterations) {
    apply_masked(mu, rho, p_.comp, ap_, 0);
    const double pap = sum_partials(0);
    if (!std::isfinite(pap)) non_finite("p.Ap", pap);
    if (pap <= 0.0) break;  // breakdown (not for an SPD operator and p != 0)
    const double alpha = rz / pap;
    // x += alpha p, r -= alpha Ap; slot 0: max |r|, slot 1: r . z.
    for_face_rows([&](int a, int j, int k, int row) {
      double m = 0, d = 0;
      for (int i = 0; i < face_res_[a].x; ++i) {
        x_[a](i, j, k) += alpha * double(p_[a](i, j, k));
        const double r = double(r_[a](i, j, k)) - alpha * double(ap_[a](i, j, k));
        r_[a](i, j, k) = float(r);
        m = nan_max(m, std::abs(r));
        d += r * r * double(inv_diag_[a](i, j, k));
      }
      partial_[size_t(2 * row)] = m;
      partial_[size_t(2 * row + 1)] = d;
    });
    ++result.iterations;
    rnorm = max_partials(0);
    const double rz_new = sum_partials(1);
    if (!std::isfinite(rnorm)) non_finite("residual", rnorm);
    if (rnorm <= target) {
      // The float recurrence can drift: confirm with the true residual, else restart
      // from it (and stop if restarts no longer gain: the residual has stagnated).
      residual();
      if (!std::isfinite(rnorm)) non_finite("residual", rnorm);
      result.converged = rnorm <= target;
      if (result.converged || rnorm > 0.5 * last_true) break;
      last_true = rnorm;
      update_direction(0.0);
      continue;
    }
    const double beta = rz_new / rz;
    rz = rz_new;
    update_direction(beta);
  }
  result.residual = rnorm / bnorm;
  write_back();
  return result;
}

void cell_viscosity(const GridDesc& g, const Array3f& phi, float mu_liquid, float mu_gas, Array3f& mu) {
  if (mu.size() != g.res) mu.resize(g.res);
  const float eps = kHeavisideHalfWidthCells * g.dx;
  parallel_for_3d(g.res, [&](int i, int j, int k) {
    mu(i, j, k) = mu_gas + (mu_liquid - mu_gas) * (1.0f - smeared_heaviside(phi(i, j, k), eps));
  });
}

}  // namespace bubbles
