#pragma once
/// The water level set as the renderer sees it: phi sampled at cell centres (the
/// "lattice": node (i,j,k) = cell centre (i,j,k), lattice cells between 8 neighbouring
/// nodes), interpolated trilinearly or tricubically (SurfaceInterpolation), +infinity (air)
/// outside the lattice box. Holds the brick decomposition of the Embree user geometry and
/// the exact ray/zero-set search of the interpolant.
///
/// Trilinear: inside one lattice cell phi along a ray is a cubic in t; its first
/// sign change is bracketed by the sign tests at the cell's ends and at the cubic's
/// critical points, then refined by safeguarded Newton/bisection (Marmitt et al. 2004,
/// "Fast and accurate ray-voxel intersection techniques for iso-surface ray tracing").
/// Sign convention: phi < 0 is water, phi >= 0 air. Double precision inside.
///
/// Tricubic (SurfaceInterpolation::Tricubic): the tensor Catmull-Rom spline of the nodes
/// (Catmull & Rom 1974; Keys 1981, a = -1/2), interpolating, 4x4x4 node stencil, O(dx^3)
/// for smooth phi; beyond the lattice edge the missing stencil node is the linear
/// extrapolation 2 v_0 - v_1 of the two edge nodes (folded into their weights), so linear
/// fields are reproduced exactly everywhere, quadratics away from the edge cells (cubics
/// are not: the error is O(dx^3)). Along a ray inside one lattice cell it is a polynomial of degree <= 9 in t; its
/// zeros are isolated exactly by Bernstein sign variations (Descartes' rule in the
/// Bernstein basis; the control polygon bounds the polynomial) with de Casteljau
/// subdivision (a segment whose control polygon keeps one sign holds no zero; one sign
/// variation holds exactly one), then refined by safeguarded Newton/bisection to 1e-9
/// relative in t. Cells are culled first by a per-brick bit mask of the cells whose
/// tricubic Bezier net straddles 0 (surface_bricks()).
///
/// The water solid is closed: where water (phi < 0) reaches the lattice box, the box face
/// is part of its surface (a "cap"), so a ray entering the lattice through water enters
/// the water there and one leaving the lattice from water leaves it there.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>
#include "render/scene/render_frame.h"
#include "sim/core/vec.h"

namespace bubbles::render {

/// Reconstruction of phi between the lattice nodes.
enum class SurfaceInterpolation {
  Trilinear,  ///< 2x2x2 nodes, C0, O(dx^2); normals blend central-difference node gradients
  Tricubic,   ///< 4x4x4 Catmull-Rom nodes, C1, O(dx^3); normals = its analytic gradient
};

/// max over a lattice cell of sum |w| of the tricubic weights (1D: 1.25 inside, 1.148 in
/// an edge cell with the folded ghost node, 1.0 with both folded): |phi - m| <= 1.25^3 h
/// for m, h the midrange and half-range of the cell's 64 stencil nodes.
inline constexpr double kTricubicWeightBound = 1.25 * 1.25 * 1.25;

/// A brick: lattice nodes [lo, hi] (inclusive) per axis, hi - lo <= kBrickCells.
struct LevelSetBrick {
  Vec3i lo, hi;
  /// Tricubic only: bit (i + nx (j + ny k)) set for local cell (i,j,k) (n = hi - lo)
  /// whose Bezier control net straddles 0 (the tricubic's hull: no bit, no zero in the
  /// cell). Empty: every cell is searched.
  std::vector<uint64_t> cell_mask;
};

/// A crossing of the water surface found along a ray: ray parameter, the lattice cell it
/// lies in, and for a cap crossing the lattice-box face (axis, side) it lies on.
struct LevelSetRoot {
  double t = std::numeric_limits<double>::infinity();
  Vec3i cell{};       ///< lattice cell (lower node index)
  int cap_axis = -1;  ///< -1: a zero of phi; 0..2: on the lattice box face normal to this axis
  int cap_side = 0;   ///< +1: the max face, -1: the min face (the outward normal is cap_side * e_axis)
};

class LevelSetField {
 public:
  LevelSetField() = default;
  /// Views `w` (not copied; it must outlive the field). `brick_cells` = cells per brick edge.
  LevelSetField(const WaterLevelSet& w, int brick_cells,
                SurfaceInterpolation interp = SurfaceInterpolation::Trilinear);

  /// The reconstruction every query uses (phi, gradient, roots, bricks).
  SurfaceInterpolation interpolation() const { return interp_; }

  /// No lattice (empty level set, or fewer than 2 nodes along an axis).
  bool empty() const { return phi_ == nullptr; }
  /// Interpolated phi (m) at world point p; +infinity outside the lattice box.
  double phi(const Vec3f& p) const;
  /// phi(p) < 0 (water), the same answer for every p, read from the sign classes where the
  /// reconstruction over p's lattice cell keeps one sign (all cells of bricks whose node
  /// bound excludes 0; per cell in the rest: the node bound, then the tricubic's Bezier
  /// hull, each with a rounding margin of 1e-10 max |phi| of the cell's stencil), and
  /// evaluated only in the undecided cells (those near the zero set).
  bool in_water(const Vec3f& p) const;
  /// Bytes held by the sign classes: 4 per brick + 1 per cell of the bricks that mix classes.
  std::size_t sign_class_bytes() const { return brick_class_.size() * 4 + cell_class_.size(); }
  /// Unnormalised gradient of the smooth interpolant at world p (clamped into the lattice).
  /// Trilinear: trilinear blend of the central-difference gradients at the 8 nodes of the
  /// lattice cell containing p (one-sided at the lattice border). Tricubic: the analytic
  /// gradient of the tricubic. Both in phi per lattice unit; point towards increasing phi
  /// (out of the water).
  Vec3f gradient(const Vec3f& p) const;

  /// The bricks that hold water surface, in brick order (x fastest). Trilinear: those whose
  /// corner-inclusive node samples hold a sign change (min < 0 <= max), and those with a
  /// water node (phi < 0) on a lattice-box face they lie on (a cap). Tricubic
  /// (conservative): those whose stencil nodes (one node wider per side, clamped) bound an
  /// interval [m - K h, m + K h] (K = kTricubicWeightBound) holding 0 or, on a
  /// lattice-box face, reaching below 0.
  std::vector<LevelSetBrick> surface_bricks() const;
  /// World-space box (m) of a brick's nodes.
  void brick_box(const LevelSetBrick& b, Vec3f& lo, Vec3f& hi) const;

  /// First water-surface crossing along o + t d, t in (tnear, tfar), inside brick b, whose
  /// ray parameter `accept(t)` accepts (the CSG rule): the entry cap, the zeros of phi in
  /// the brick's lattice cells walked in ray order (3D DDA), the exit cap. t = +inf if none.
  template <class Accept>
  LevelSetRoot first_root(const LevelSetBrick& b, const Vec3f& o, const Vec3f& d, double tnear, double tfar,
                          Accept&& accept) const;

  /// Lattice nodes per axis (= grid.res).
  Vec3i nodes() const { return n_; }

 private:
  /// Interpolated phi at lattice point x (inside the lattice).
  double lattice_phi(const double x[3]) const;
  /// lattice_phi(x) < 0, from the sign classes where they decide it.
  bool lattice_in_water(const double x[3]) const;
  /// Fills brick_class_ / cell_class_ (constructor).
  void build_sign_classes();
  /// Sign class of lattice cell c (kAir, kWater or kUndecided) from its stencil nodes.
  uint8_t cell_sign_class(const Vec3i& c) const;
  static constexpr uint8_t kAir = 0, kWater = 1, kUndecided = 2;
  double trilinear_phi(const double x[3]) const;
  /// Tricubic phi and, if grad != nullptr, its gradient (phi per lattice unit).
  double tricubic_phi(const double x[3], double* grad) const;
  /// The tricubic stencil of lattice cell c along axis a: node indices idx[4] (clamped)
  /// and weight polynomials w_i(X) = sum_p m[i][p] X^p, X in [0, 1] local (ghost folded).
  void cubic_stencil(int a, int c, int idx[4], double m[4][4]) const;
  /// Min and max of the tricubic's Bezier control net over lattice cell c (bounds phi there).
  void cubic_cell_hull(const Vec3i& c, double& lo, double& hi) const;
  Vec3f cubic_gradient(const Vec3f& p) const;
  double node(int i, int j, int k) const {
    return double(phi_[std::size_t(i) + std::size_t(n_.x) * (std::size_t(j) + std::size_t(n_.y) * std::size_t(k))]);
  }
  Vec3f node_gradient(int i, int j, int k) const;
  template <class Accept>
  bool cell_root(const Vec3i& c, const double co[3], const double cd[3], double ta, double tb, double tnear,
                 Accept& accept, double& t_out) const;
  template <class Accept>
  bool cell_root_cubic(const Vec3i& c, const double co[3], const double cd[3], double ta, double tb, double tnear,
                       Accept& accept, double& t_out) const;

  const float* phi_ = nullptr;
  Vec3i n_{};
  double origin_[3] = {0, 0, 0};  ///< world position of node (0,0,0), m
  double dx_ = 1.0;
  int brick_ = 8;
  SurfaceInterpolation interp_ = SurfaceInterpolation::Trilinear;
  /// Sign classes, over the bricks of brick_ cells (x fastest, nbricks_ per axis): kAir or
  /// kWater for a brick whose every cell has that class, else 2 + m: its cells' classes
  /// are cell_class_[m brick_^3 + local cell (x fastest)].
  Vec3i nbricks_{};
  std::vector<uint32_t> brick_class_;
  std::vector<uint8_t> cell_class_;
};

// ---- implementation of the templates ------------------------------------------------------

namespace detail {
/// Real roots of a s^2 + b s + c in (0, L), ascending; returns how many (0..2).
inline int quadratic_roots_in(double a, double b, double c, double L, double out[2]) {
  int n = 0;
  double r[2];
  const double scale = std::max({std::fabs(a) * L * L, std::fabs(b) * L, std::fabs(c)});
  if (scale == 0.0) return 0;
  if (std::fabs(a) * L * L <= 1e-14 * scale) {  // effectively linear
    if (b != 0.0) r[n++] = -c / b;
  } else {
    const double disc = b * b - 4.0 * a * c;
    if (disc < 0.0) return 0;
    const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
    r[n++] = q / a;
    if (q != 0.0) r[n++] = c / q;
  }
  int m = 0;
  for (int i = 0; i < n; ++i)
    if (r[i] > 0.0 && r[i] < L) out[m++] = r[i];
  if (m == 2 && out[0] > out[1]) std::swap(out[0], out[1]);
  return m;
}
}  // namespace detail

template <class Accept>
bool LevelSetField::cell_root(const Vec3i& c, const double co[3], const double cd[3], double ta, double tb,
                              double tnear, Accept& accept, double& t_out) const {
  if (interp_ == SurfaceInterpolation::Tricubic) return cell_root_cubic(c, co, cd, ta, tb, tnear, accept, t_out);
  // Corner values, x fastest.
  const double v000 = node(c.x, c.y, c.z), v100 = node(c.x + 1, c.y, c.z), v010 = node(c.x, c.y + 1, c.z),
               v110 = node(c.x + 1, c.y + 1, c.z), v001 = node(c.x, c.y, c.z + 1), v101 = node(c.x + 1, c.y, c.z + 1),
               v011 = node(c.x, c.y + 1, c.z + 1), v111 = node(c.x + 1, c.y + 1, c.z + 1);
  // Quick reject: trilinear phi stays within its corner values.
  const double vmin = std::min({v000, v100, v010, v110, v001, v101, v011, v111});
  const double vmax = std::max({v000, v100, v010, v110, v001, v101, v011, v111});
  if (!(vmin < 0.0 && vmax >= 0.0)) return false;
  // phi = k0 + kx X + ky Y + kz Z + kxy XY + kxz XZ + kyz YZ + kxyz XYZ, local X in [0,1].
  const double k0 = v000, kx = v100 - v000, ky = v010 - v000, kz = v001 - v000;
  const double kxy = v110 - v100 - v010 + v000, kxz = v101 - v100 - v001 + v000, kyz = v011 - v010 - v001 + v000;
  const double kxyz = v111 - v110 - v101 - v011 + v100 + v010 + v001 - v000;
  // Along the ray, s = t - ta: X = x0 + ux s etc. Cubic coefficients p0..p3.
  const double x0 = co[0] + cd[0] * ta - c.x, y0 = co[1] + cd[1] * ta - c.y, z0 = co[2] + cd[2] * ta - c.z;
  const double ux = cd[0], uy = cd[1], uz = cd[2];
  double p[4];
  p[0] = k0 + kx * x0 + ky * y0 + kz * z0 + kxy * x0 * y0 + kxz * x0 * z0 + kyz * y0 * z0 + kxyz * x0 * y0 * z0;
  p[1] = kx * ux + ky * uy + kz * uz + kxy * (x0 * uy + ux * y0) + kxz * (x0 * uz + ux * z0) + kyz * (y0 * uz + uy * z0) +
         kxyz * (ux * y0 * z0 + x0 * uy * z0 + x0 * y0 * uz);
  p[2] = kxy * ux * uy + kxz * ux * uz + kyz * uy * uz + kxyz * (ux * uy * z0 + ux * y0 * uz + x0 * uy * uz);
  p[3] = kxyz * ux * uy * uz;
  const auto f = [&](double s) { return ((p[3] * s + p[2]) * s + p[1]) * s + p[0]; };
  const auto df = [&](double s) { return (3.0 * p[3] * s + 2.0 * p[2]) * s + p[1]; };
  const double L = tb - ta;
  // Monotone pieces between the critical points.
  double brk[4];
  int nb = 0;
  brk[nb++] = 0.0;
  double crit[2];
  const int nc = detail::quadratic_roots_in(3.0 * p[3], 2.0 * p[2], p[1], L, crit);
  for (int i = 0; i < nc; ++i) brk[nb++] = crit[i];
  brk[nb++] = L;
  double sa = brk[0], fa = f(sa);
  for (int piece = 1; piece < nb; ++piece) {
    const double sb = brk[piece], fb = f(sb);
    if ((fa < 0.0) != (fb < 0.0)) {
      // Refine: keep lo with the sign of fa, hi with the sign of fb.
      double lo = sa, hi = sb;
      const bool lo_neg = fa < 0.0;
      double s = 0.5 * (lo + hi);
      const double tol = 1e-9 * (std::fabs(ta) + std::fabs(tb)) + 1e-300;
      for (int it = 0; it < 100 && hi - lo > tol; ++it) {
        const double fs = f(s);
        if ((fs < 0.0) == lo_neg) lo = s; else hi = s;
        const double g = df(s);
        double sn = g != 0.0 ? s - fs / g : 0.5 * (lo + hi);
        if (!(sn > lo && sn < hi)) sn = 0.5 * (lo + hi);
        s = sn;
      }
      const double t = ta + 0.5 * (lo + hi);
      if (t > tnear && accept(t)) {
        t_out = t;
        return true;
      }
    }
    sa = sb;
    fa = fb;
  }
  return false;
}

namespace detail {
/// Product of polynomials a (degree na) and b (degree nb), monomial coefficients, added to out.
inline void poly_mul_add(const double* a, int na, const double* b, int nb, double* out) {
  for (int i = 0; i <= na; ++i)
    for (int j = 0; j <= nb; ++j) out[i + j] += a[i] * b[j];
}
}  // namespace detail

template <class Accept>
bool LevelSetField::cell_root_cubic(const Vec3i& c, const double co[3], const double cd[3], double ta, double tb,
                                    double tnear, Accept& accept, double& t_out) const {
  int idx[3][4];
  double m[3][4][4];
  for (int a = 0; a < 3; ++a) cubic_stencil(a, c[a], idx[a], m[a]);
  double v[4][4][4];  // v[k][j][i]
  double vmin = std::numeric_limits<double>::infinity(), vmax = -vmin;
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) {
        const double x = node(idx[0][i], idx[1][j], idx[2][k]);
        v[k][j][i] = x;
        vmin = std::min(vmin, x);
        vmax = std::max(vmax, x);
      }
  // Quick reject: |phi - mid| <= K * half-range over the cell (kTricubicWeightBound).
  {
    const double mid = 0.5 * (vmin + vmax), half = 0.5 * (vmax - vmin) * kTricubicWeightBound;
    if (!(mid - half < 0.0 && mid + half >= 0.0)) return false;
  }
  const double L = tb - ta;
  if (!(L > 0.0)) return false;
  // Weight polynomials along the ray in u = (t - ta) / L in [0, 1]: X_a = x0 + (cd L) u.
  double q[3][4][4];
  for (int a = 0; a < 3; ++a) {
    const double x0 = co[a] + cd[a] * ta - c[a], du = cd[a] * L;
    const double pw[4][4] = {{1, 0, 0, 0},
                             {x0, du, 0, 0},
                             {x0 * x0, 2 * x0 * du, du * du, 0},
                             {x0 * x0 * x0, 3 * x0 * x0 * du, 3 * x0 * du * du, du * du * du}};
    for (int i = 0; i < 4; ++i)
      for (int e = 0; e < 4; ++e) {
        double s = 0.0;
        for (int p = 0; p < 4; ++p) s += m[a][i][p] * pw[p][e];
        q[a][i][e] = s;
      }
  }
  // Contract x, then y, then z: phi(u) = sum_k qz_k (sum_j qy_j (sum_i qx_i v_kji)), degree <= 9.
  double f[10] = {0};
  for (int k = 0; k < 4; ++k) {
    double B[7] = {0};
    for (int j = 0; j < 4; ++j) {
      double A[4] = {0};
      for (int i = 0; i < 4; ++i)
        for (int e = 0; e < 4; ++e) A[e] += q[0][i][e] * v[k][j][i];
      detail::poly_mul_add(q[1][j], 3, A, 3, B);
    }
    detail::poly_mul_add(q[2][k], 3, B, 6, f);
  }
  // Bernstein coefficients on [0, 1]: b_i = sum_{j<=i} C(i,j)/C(9,j) f_j.
  static constexpr double kToBernstein[10][10] = {
      {1}, {1, 1. / 9}, {1, 2. / 9, 1. / 36}, {1, 3. / 9, 3. / 36, 1. / 84}, {1, 4. / 9, 6. / 36, 4. / 84, 1. / 126},
      {1, 5. / 9, 10. / 36, 10. / 84, 5. / 126, 1. / 126},
      {1, 6. / 9, 15. / 36, 20. / 84, 15. / 126, 6. / 126, 1. / 84},
      {1, 7. / 9, 21. / 36, 35. / 84, 35. / 126, 21. / 126, 7. / 84, 1. / 36},
      {1, 8. / 9, 28. / 36, 56. / 84, 70. / 126, 56. / 126, 28. / 84, 8. / 36, 1. / 9},
      {1, 1, 1, 1, 1, 1, 1, 1, 1, 1}};
  struct Seg {
    double u0, u1;
    double b[10];
  };
  Seg stack[64];
  int sp = 0;
  Seg& s0 = stack[sp++];
  s0.u0 = 0.0, s0.u1 = 1.0;
  for (int i = 0; i < 10; ++i) {
    double s = 0.0;
    for (int j = 0; j <= i; ++j) s += kToBernstein[i][j] * f[j];
    s0.b[i] = s;
  }
  const auto F = [&](double u) {
    double r = f[9];
    for (int e = 8; e >= 0; --e) r = r * u + f[e];
    return r;
  };
  const auto dF = [&](double u) {
    double r = 9.0 * f[9];
    for (int e = 8; e >= 1; --e) r = r * u + double(e) * f[e];
    return r;
  };
  const double tol_u = (1e-9 * (std::fabs(ta) + std::fabs(tb)) + 1e-300) / L;
  while (sp > 0) {
    const Seg sg = stack[--sp];
    int var = 0;
    for (int i = 1; i < 10; ++i) var += (sg.b[i] < 0.0) != (sg.b[i - 1] < 0.0);
    if (var == 0) continue;  // the control polygon keeps one side: no crossing here
    const bool n0 = sg.b[0] < 0.0, n9 = sg.b[9] < 0.0;
    if (var == 1 || sg.u1 - sg.u0 <= tol_u || sp >= 62) {
      // One variation: exactly one simple crossing (ends of opposite class). At the
      // resolution limit with equal end classes: a tangent graze below tolerance, none.
      if (n0 == n9) continue;
      double lo = sg.u0, hi = sg.u1, u = 0.5 * (lo + hi);
      for (int it = 0; it < 100 && hi - lo > tol_u; ++it) {
        const double fu = F(u);
        if ((fu < 0.0) == n0) lo = u; else hi = u;
        const double g = dF(u);
        double un = g != 0.0 ? u - fu / g : 0.5 * (lo + hi);
        if (!(un > lo && un < hi)) un = 0.5 * (lo + hi);
        u = un;
      }
      const double t = ta + 0.5 * (lo + hi) * L;
      if (t > tnear && accept(t)) {
        t_out = t;
        return true;
      }
      continue;
    }
    // de Casteljau at the midpoint: left half on top of the stack (ray order).
    Seg left, right;
    double w[10];
    std::copy(sg.b, sg.b + 10, w);
    const double um = 0.5 * (sg.u0 + sg.u1);
    left.u0 = sg.u0, left.u1 = um, right.u0 = um, right.u1 = sg.u1;
    for (int r = 0; r < 10; ++r) {
      left.b[r] = w[0];
      right.b[9 - r] = w[9 - r];
      for (int i = 0; i < 9 - r; ++i) w[i] = 0.5 * (w[i] + w[i + 1]);
    }
    stack[sp++] = right;
    stack[sp++] = left;
  }
  return false;
}

template <class Accept>
LevelSetRoot LevelSetField::first_root(const LevelSetBrick& b, const Vec3f& o, const Vec3f& d, double tnear,
                                       double tfar, Accept&& accept) const {
  LevelSetRoot out;
  if (empty()) return out;
  // Ray in lattice coordinates (node (i,j,k) at integer (i,j,k)); t unchanged.
  double co[3], cd[3];
  double tb0 = -std::numeric_limits<double>::infinity(), tb1 = std::numeric_limits<double>::infinity();
  int in_axis = -1, out_axis = -1;  // slab that bounds the brick clip at entry / exit
  for (int a = 0; a < 3; ++a) {
    co[a] = (double(o[a]) - origin_[a]) / dx_;
    cd[a] = double(d[a]) / dx_;
    if (!std::isfinite(co[a]) || !std::isfinite(cd[a])) return out;  // no crossing for a broken ray
    const double lo = b.lo[a], hi = b.hi[a];
    if (cd[a] == 0.0) {
      if (co[a] < lo || co[a] > hi) return out;
    } else {
      double ta = (lo - co[a]) / cd[a], tb = (hi - co[a]) / cd[a];
      if (ta > tb) std::swap(ta, tb);
      if (ta > tb0) tb0 = ta, in_axis = a;
      if (tb < tb1) tb1 = tb, out_axis = a;
    }
  }
  const double t0 = std::max(tnear, tb0), t1 = std::min(tfar, tb1);
  if (!(t0 <= t1)) return out;
  // Caps: the brick's entry/exit face is a lattice-box face (outside the lattice: air).
  const auto cap = [&](double t, int a, int side) {
    const int face = side > 0 ? b.hi[a] : b.lo[a];
    if (face != (side > 0 ? n_[a] - 1 : 0)) return false;
    double x[3];
    for (int q = 0; q < 3; ++q) x[q] = std::clamp(co[q] + cd[q] * t, double(b.lo[q]), double(b.hi[q]));
    x[a] = face;
    if (!lattice_in_water(x) || !accept(t)) return false;
    out.t = t;
    out.cap_axis = a;
    out.cap_side = side;
    for (int q = 0; q < 3; ++q) out.cell[q] = std::min(int(x[q]), n_[q] - 2);
    return true;
  };
  if (in_axis >= 0 && tb0 > tnear && tb0 < tfar && cap(tb0, in_axis, cd[in_axis] > 0.0 ? -1 : 1)) return out;
  // A brick whose cell mask is all clear (a cap brick of one sign) holds no zero: exit cap only.
  const bool no_cells = !b.cell_mask.empty() && std::all_of(b.cell_mask.begin(), b.cell_mask.end(),
                                                            [](uint64_t w) { return w == 0; });
  if (no_cells) {
    if (out_axis >= 0 && tb1 > tnear && tb1 < tfar && tb1 >= tb0) cap(tb1, out_axis, cd[out_axis] > 0.0 ? 1 : -1);
    return out;
  }
  // 3D DDA over the brick's cells [lo, hi - 1].
  Vec3i c;
  int step[3];
  for (int a = 0; a < 3; ++a) {
    const double x = co[a] + cd[a] * t0;
    c[a] = clampv(int(std::floor(x)), b.lo[a], b.hi[a] - 1);
    step[a] = cd[a] > 0.0 ? 1 : (cd[a] < 0.0 ? -1 : 0);
  }
  const auto next_boundary = [&](int a) {
    if (step[a] == 0) return std::numeric_limits<double>::infinity();
    const double plane = step[a] > 0 ? double(c[a] + 1) : double(c[a]);
    return (plane - co[a]) / cd[a];
  };
  double tcur = t0;
  for (;;) {
    const double tx = next_boundary(0), ty = next_boundary(1), tz = next_boundary(2);
    const double tnext = std::min({tx, ty, tz, t1});
    const bool skip = [&] {
      if (b.cell_mask.empty()) return false;
      const Vec3i n = b.hi - b.lo, l = c - b.lo;
      const std::size_t bit = std::size_t(l.x + n.x * (l.y + n.y * l.z));
      return ((b.cell_mask[bit >> 6] >> (bit & 63)) & 1u) == 0;
    }();
    if (tnext >= tcur) {
      double t;
      if (!skip && cell_root(c, co, cd, tcur, tnext, tnear, accept, t)) {
        out.t = t;
        out.cell = c;
        return out;
      }
      tcur = tnext;
    }
    if (tnext >= t1) break;
    const int a = tx <= ty && tx <= tz ? 0 : (ty <= tz ? 1 : 2);
    c[a] += step[a];
    if (c[a] < b.lo[a] || c[a] > b.hi[a] - 1) break;
  }
  if (out_axis >= 0 && tb1 > tnear && tb1 < tfar && tb1 >= tb0) cap(tb1, out_axis, cd[out_axis] > 0.0 ? 1 : -1);
  return out;
}

}  // namespace bubbles::render
