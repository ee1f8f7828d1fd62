#include "sim/levelset/reinitialize.h"

#include <cmath>
#include <limits>
#include <vector>
#include <tbb/parallel_invoke.h>

#include "sim/core/parallel.h"
#include "sim/levelset/level_set.h"

namespace bubbles {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
/// Interface cells whose |grad phi| lies within 1 +- this keep their value.
constexpr double kGradientTolerance = 0.1;

inline bool negative(float v) { return v < 0.0f; }

inline float minmod(float a, float b) { return a * b <= 0.0f ? 0.0f : (std::fabs(a) < std::fabs(b) ? a : b); }

/// Kernel: fraction s in (0, 1] of the way from a cell (value p0) to a neighbour of the
/// other sign (p1) where phi crosses zero. Quadratic through p0, p1 with the minmod of
/// the two second differences (Min 2010, JCP 229:2764, subcell crossing), linear where
/// those are missing. `before` is the value on the far side of p0, `after` beyond p1.
float crossing_fraction(float p0, float p1, const float* before, const float* after) {
  float dd = 0.0f;
  if (before && after)
    dd = minmod(*before - 2.0f * p0 + p1, p0 - 2.0f * p1 + *after);
  const float lin = p0 / (p0 - p1);
  const float c2 = 0.5f * dd, c1 = p1 - p0 - c2, c0 = p0;
  if (std::fabs(c2) <= 1e-6f * std::fabs(p1 - p0)) return lin;
  const float disc = c1 * c1 - 4.0f * c2 * c0;
  if (disc < 0.0f) return lin;
  // Stable roots of c2 s^2 + c1 s + c0; the one in [0, 1] (exactly one: sign change).
  const float qq = -0.5f * (c1 + std::copysign(std::sqrt(disc), c1));
  const float r0 = qq / c2, r1 = qq != 0.0f ? c0 / qq : r0;
  if (r0 >= 0.0f && r0 <= 1.0f) return r0;
  if (r1 >= 0.0f && r1 <= 1.0f) return r1;
  return lin;
}

/// Kernel: frozen distance (m) of an interface cell, or -1 when (i,j,k) has no
/// 6-neighbour of the other sign. The cell keeps |phi|: advection put the crossing
/// there, and rescaling by an estimated |grad phi| moves it by that estimate's error,
/// which repeated every step drifts the interface (measured on Zalesak's disk at 100^2,
/// level set alone: 7-12 % area error per revolution) and thickens thin sheets. Only
/// where the stencil is smooth (forward and backward differences differ by at most half
/// of |grad phi| dx on every axis) and the central-difference |grad phi| is outside
/// [1 - tau, 1 + tau] is the value rescaled, just enough to bring |grad phi| to the
/// nearer end of that range (Russo & Smereka 2000's |phi|/|grad phi| estimate, limited).
/// Never more than the distance to the nearest crossing along an axis (subcell
/// fraction as in Min 2010).
float interface_distance(const GridDesc& g, const Array3f& phi, int i, int j, int k) {
  const Vec3i n = phi.size();
  const Vec3i c(i, j, k);
  const float p = phi(c);
  if (p == 0.0f) return 0.0f;  // on the interface
  const bool neg = negative(p);
  // Only a 6-neighbour of the other sign brings `cap` (below) to 1 or less (a crossing
  // fraction is at most 1): without one the cell is not an interface cell. Checked
  // first, as it is for nearly every cell.
  {
    const size_t idx = phi.index(i, j, k);
    const size_t stride[3] = {1, size_t(n.x), size_t(n.x) * size_t(n.y)};
    bool other = false;
    for (int a = 0; a < 3 && !other; ++a) {
      if (!axis_active(n, a)) continue;
      if (c[a] > 0 && negative(phi[idx - stride[a]]) != neg) other = true;
      if (c[a] < n[a] - 1 && negative(phi[idx + stride[a]]) != neg) other = true;
    }
    if (!other) return -1.0f;
  }
  float cap = 2.0f;      // nearest crossing along an axis, in cells
  double grad2 = 0.0;    // |grad phi|^2 in (m per cell)^2
  float jump = 0.0f;     // largest |forward - backward difference| over the axes (m)
  for (int a = 0; a < 3; ++a) {
    if (!axis_active(n, a)) continue;
    const Vec3i o = axis_offset(a);
    const int m = c[a];
    auto at = [&](int off) -> const float* {
      const int q = m + off;
      return q >= 0 && q < n[a] ? &phi(c + Vec3i(o.x * off, o.y * off, o.z * off)) : nullptr;
    };
    const float* lo = at(-1);
    const float* hi = at(1);
    if (lo && negative(*lo) != neg) cap = std::min(cap, crossing_fraction(p, *lo, hi, at(-2)));
    if (hi && negative(*hi) != neg) cap = std::min(cap, crossing_fraction(p, *hi, lo, at(2)));
    if (lo && hi) jump = std::max(jump, std::fabs((*hi - p) - (p - *lo)));
    const float span = float((lo ? 1 : 0) + (hi ? 1 : 0));
    const float slope = span > 0 ? ((hi ? *hi : p) - (lo ? *lo : p)) / span : 0.0f;
    grad2 += double(slope) * double(slope);
  }
  if (cap > 1.0f) return -1.0f;
  double d = std::fabs(p);
  const double grad = std::sqrt(grad2) / double(g.dx);  // |grad phi|, m/m
  // A kink or a feature thinner than the stencil shows as one-sided differences that
  // disagree by a good part of the gradient; there the central difference is wrong.
  const bool smooth = double(jump) <= 0.5 * std::sqrt(grad2);
  if (smooth && grad > 0.0) {
    if (grad > 1.0 + kGradientTolerance) d /= grad / (1.0 + kGradientTolerance);
    if (grad < 1.0 - kGradientTolerance) d /= grad / (1.0 - kGradientTolerance);
  }
  return float(std::min(d, double(cap) * double(g.dx)));
}

/// The cells a sweep can change, as one i range per (j,k) row (x fastest, rows j + ny k).
/// Every update that lowers d sets it to a Godunov solution, which is at least
/// h / sqrt(D) >= h / 2 above its smallest neighbour (D <= 3 active axes), and only cells
/// below `far` ever seed one. So a cell d(cell) 6-neighbour steps from the nearest frozen
/// cell ends at d >= d(cell) h / 2 or stays at `far`: cells more than 2 far / h steps
/// away never change, and neither do the second-order refinement's (d < limit <= far).
/// The range of a row covers every cell within that many steps (an L-inf box, a
/// superset) of a frozen cell; visiting only those does exactly the same updates in the
/// same order as visiting the whole grid, where the other visits do nothing.
struct SweepRows {
  std::vector<int> lo, hi;  ///< per row: first and last i to visit (lo > hi: none)
};

SweepRows sweep_rows(const Vec3i& n, const std::vector<uint8_t>& frozen, int reach) {
  const size_t rows = size_t(n.y) * size_t(n.z);
  SweepRows r;
  r.lo.assign(rows, n.x);
  r.hi.assign(rows, -1);
  // 1. Frozen extent of each row.
  std::vector<int> flo(rows), fhi(rows);
  parallel_for(int64_t(rows), [&](int64_t m) {
    const uint8_t* f = frozen.data() + size_t(m) * size_t(n.x);
    int lo = n.x, hi = -1;
    for (int i = 0; i < n.x; ++i)
      if (f[i]) {
        lo = std::min(lo, i);
        hi = i;
      }
    flo[size_t(m)] = lo;
    fhi[size_t(m)] = hi;
  });
  // 2. Dilation by `reach` along the active axes: y, then z, then x.
  const int ry = axis_active(n, 1) ? reach : 0, rz = axis_active(n, 2) ? reach : 0,
            rx = axis_active(n, 0) ? reach : 0;
  std::vector<int> ylo(rows), yhi(rows);
  parallel_for(int64_t(rows), [&](int64_t m) {
    const int j = int(m % n.y), k = int(m / n.y);
    int lo = n.x, hi = -1;
    for (int jj = std::max(j - ry, 0); jj <= std::min(j + ry, n.y - 1); ++jj) {
      const size_t q = size_t(jj) + size_t(n.y) * size_t(k);
      lo = std::min(lo, flo[q]);
      hi = std::max(hi, fhi[q]);
    }
    ylo[size_t(m)] = lo;
    yhi[size_t(m)] = hi;
  });
  parallel_for(int64_t(rows), [&](int64_t m) {
    const int j = int(m % n.y), k = int(m / n.y);
    int lo = n.x, hi = -1;
    for (int kk = std::max(k - rz, 0); kk <= std::min(k + rz, n.z - 1); ++kk) {
      const size_t q = size_t(j) + size_t(n.y) * size_t(kk);
      lo = std::min(lo, ylo[q]);
      hi = std::max(hi, yhi[q]);
    }
    if (lo <= hi) {
      r.lo[size_t(m)] = std::max(lo - rx, 0);
      r.hi[size_t(m)] = std::min(hi + rx, n.x - 1);
    }
  });
  return r;
}

/// Calls f(i,j,k) over the cells of `rows` once in each of the 2^D sweep orderings
/// (Zhao 2005): every combination of increasing/decreasing index along the active axes.
template <class F>
void for_each_sweep(Vec3i n, const SweepRows& rows, F&& f) {
  const bool active[3] = {axis_active(n, 0), axis_active(n, 1), axis_active(n, 2)};
  const int dims = int(active[0]) + int(active[1]) + int(active[2]);
  for (int s = 0; s < (1 << dims); ++s) {
    // Bit b of s flips the direction of the b-th active axis.
    int dir[3] = {1, 1, 1}, bit = 0;
    for (int a = 0; a < 3; ++a)
      if (active[a]) dir[a] = ((s >> bit++) & 1) ? -1 : 1;
    const int k0 = dir[2] > 0 ? 0 : n.z - 1, j0 = dir[1] > 0 ? 0 : n.y - 1;
    for (int k = k0; k >= 0 && k < n.z; k += dir[2])
      for (int j = j0; j >= 0 && j < n.y; j += dir[1]) {
        const size_t row = size_t(j) + size_t(n.y) * size_t(k);
        const int lo = rows.lo[row], hi = rows.hi[row];
        if (lo > hi) continue;
        if (dir[0] > 0)
          for (int i = lo; i <= hi; ++i) f(i, j, k);
        else
          for (int i = hi; i >= lo; --i) f(i, j, k);
      }
  }
}

/// Sweeps the cells of one sign in all 2^D orderings until nothing changes. `d` holds
/// unsigned distances (m); frozen cells and cells of the other sign are only read.
void sweep_sign(const Array3f& phi, const std::vector<uint8_t>& frozen, const SweepRows& rows, std::vector<float>& d,
                bool neg, float h) {
  const Vec3i n = phi.size();
  const bool active[3] = {axis_active(n, 0), axis_active(n, 1), axis_active(n, 2)};
  const int dims = int(active[0]) + int(active[1]) + int(active[2]);
  // The smallest Godunov solution from neighbours >= a1 is a1 + h/sqrt(D): used to skip
  // cells that cannot improve.
  const float min_step = h / std::sqrt(float(std::max(dims, 1)));
  const size_t sx = 1, sy = size_t(n.x), sz = size_t(n.x) * size_t(n.y);
  auto update = [&](int i, int j, int k) -> bool {
    const size_t idx = phi.index(i, j, k);
    if (frozen[idx] || negative(phi[idx]) != neg) return false;
    float a[3] = {kInf, kInf, kInf};
    if (active[0]) a[0] = std::min(i > 0 ? d[idx - sx] : kInf, i < n.x - 1 ? d[idx + sx] : kInf);
    if (active[1]) a[1] = std::min(j > 0 ? d[idx - sy] : kInf, j < n.y - 1 ? d[idx + sy] : kInf);
    if (active[2]) a[2] = std::min(k > 0 ? d[idx - sz] : kInf, k < n.z - 1 ? d[idx + sz] : kInf);
    const float a_min = std::min(a[0], std::min(a[1], a[2]));
    if (a_min + min_step >= d[idx]) return false;
    const float x = godunov_eikonal_update(a[0], a[1], a[2], h);
    if (x < d[idx]) {
      const bool changed = d[idx] - x > 1e-6f * h;
      d[idx] = x;
      return changed;
    }
    return false;
  };
  for (int round = 0; round < 4; ++round) {
    bool changed = false;
    for_each_sweep(n, rows, [&](int i, int j, int k) { changed |= update(i, j, k); });
    if (!changed) break;
  }
}

/// Second-order refinement of one sign's distances near the interface (cells with
/// d < limit): Gauss-Seidel sweeps of the upwind discretisation with second-order
/// one-sided differences (3 d_i - 4 d_i-1 + d_i-2) / 2h where the second upwind value is
/// available and monotone, first order otherwise (Sethian 1999, "Level set methods and
/// fast marching methods", second-order fast marching). Values of the other sign enter
/// with their sign (they are frozen interface cells), so the stencil reaches across the
/// interface. Starts from the converged first-order field and replaces values in place.
void refine_second_order(const Array3f& phi, const std::vector<uint8_t>& frozen, const SweepRows& rows,
                         std::vector<float>& d, bool neg, float h, float limit, int rounds) {
  const Vec3i n = phi.size();
  const bool active[3] = {axis_active(n, 0), axis_active(n, 1), axis_active(n, 2)};
  const size_t stride[3] = {1, size_t(n.x), size_t(n.x) * size_t(n.y)};
  auto value = [&](size_t idx) { return negative(phi[idx]) == neg ? d[idx] : -d[idx]; };
  auto update = [&](int i, int j, int k) {
    const size_t idx = phi.index(i, j, k);
    if (frozen[idx] || negative(phi[idx]) != neg || d[idx] >= limit) return;
    const int c[3] = {i, j, k};
    float alpha[3], beta[3], t[3];
    int m = 0;
    for (int a = 0; a < 3; ++a) {
      if (!active[a]) continue;
      // Upwind side: the smaller neighbour value.
      float v1 = kInf;
      int side = 0;
      if (c[a] > 0 && value(idx - stride[a]) < v1) { v1 = value(idx - stride[a]); side = -1; }
      if (c[a] < n[a] - 1 && value(idx + stride[a]) < v1) { v1 = value(idx + stride[a]); side = 1; }
      if (side == 0 || v1 >= d[idx] + h) continue;
      const int c2 = c[a] + 2 * side;
      float v2 = kInf;
      if (c2 >= 0 && c2 < n[a]) {
        const size_t idx2 = side < 0 ? idx - 2 * stride[a] : idx + 2 * stride[a];
        v2 = value(idx2);
      }
      if (v2 <= v1) {
        alpha[m] = 1.5f / h;
        beta[m] = (4.0f * v1 - v2) / (2.0f * h);
      } else {
        alpha[m] = 1.0f / h;
        beta[m] = v1 / h;
      }
      t[m] = beta[m] / alpha[m];
      ++m;
    }
    if (m == 0) return;
    // Sort axes by t (the value at which that axis' difference vanishes).
    for (int x = 1; x < m; ++x)
      for (int y = x; y > 0 && t[y - 1] > t[y]; --y) {
        std::swap(t[y - 1], t[y]);
        std::swap(alpha[y - 1], alpha[y]);
        std::swap(beta[y - 1], beta[y]);
      }
    // sum_a (alpha_a x - beta_a)^2 = 1 over the first q axes, x >= t of each used axis.
    float x = kInf;
    double A = 0, B = 0, C = -1;
    for (int q = 0; q < m; ++q) {
      A += double(alpha[q]) * alpha[q];
      B += double(alpha[q]) * beta[q];
      C += double(beta[q]) * beta[q];
      const double disc = B * B - A * C;
      if (disc < 0) break;
      const float xq = float((B + std::sqrt(disc)) / A);
      x = xq;
      if (q + 1 == m || xq <= t[q + 1]) break;
    }
    if (x < kInf && x >= 0.0f) d[idx] = x;
  };
  for (int r = 0; r < rounds; ++r) for_each_sweep(n, rows, update);
}

}  // namespace

float godunov_eikonal_update(float a0, float a1, float a2, float h) {
  // Sort a0 <= a1 <= a2.
  if (a0 > a1) std::swap(a0, a1);
  if (a1 > a2) std::swap(a1, a2);
  if (a0 > a1) std::swap(a0, a1);
  float x = a0 + h;
  if (x <= a1) return x;
  const float diff = a0 - a1;
  x = 0.5f * (a0 + a1 + std::sqrt(std::max(0.0f, 2.0f * h * h - diff * diff)));
  if (x <= a2) return x;
  const float s = a0 + a1 + a2;
  const float q = a0 * a0 + a1 * a1 + a2 * a2 - h * h;
  return (s + std::sqrt(std::max(0.0f, s * s - 3.0f * q))) / 3.0f;
}

void reinitialize(const GridDesc& g, Array3f& phi, int band_cells) {
  const Vec3i n = phi.size();
  const float far = float(band_cells) * g.dx;
  std::vector<float> d(phi.count(), far);
  std::vector<uint8_t> frozen(phi.count(), 0);

  // 1. Frozen interface layer from the interpolated crossings.
  parallel_for_3d(n, [&](int i, int j, int k) {
    const float dist = interface_distance(g, phi, i, j, k);
    if (dist >= 0.0f) {
      const size_t idx = phi.index(i, j, k);
      d[idx] = std::min(dist, far);
      frozen[idx] = 1;
    }
  });

  // 2. Fast sweeping, one task per sign. Starting from `far` clamps the result at the
  //    band edge without changing any value below it.
  const float limit = std::min(far, 4.0f * g.dx);
  // Cells more than 2 far / dx steps from the frozen layer stay at `far` (SweepRows).
  const SweepRows rows = sweep_rows(n, frozen, 2 * std::max(band_cells, 0) + 1);
  tbb::parallel_invoke(
      [&] {
        sweep_sign(phi, frozen, rows, d, true, g.dx);
        refine_second_order(phi, frozen, rows, d, true, g.dx, limit, 1);
      },
      [&] {
        sweep_sign(phi, frozen, rows, d, false, g.dx);
        refine_second_order(phi, frozen, rows, d, false, g.dx, limit, 1);
      });

  // 3. Restore the signs.
  parallel_for(int64_t(phi.count()), [&](int64_t idx) {
    const size_t m = size_t(idx);
    phi[m] = negative(phi[m]) ? -d[m] : d[m];
  });
}

}  // namespace bubbles
