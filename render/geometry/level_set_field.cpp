#include "render/geometry/level_set_field.h"

#include "sim/core/parallel.h"

namespace bubbles::render {

LevelSetField::LevelSetField(const WaterLevelSet& w, int brick_cells, SurfaceInterpolation interp)
    : brick_(brick_cells), interp_(interp) {
  const Vec3i n = w.phi.size();
  if (w.phi.count() == 0 || n.x < 2 || n.y < 2 || n.z < 2) return;
  phi_ = w.phi.data();
  n_ = n;
  dx_ = double(w.grid.dx);
  // Node (0,0,0) is the centre of cell (0,0,0).
  for (int a = 0; a < 3; ++a) origin_[a] = double(w.grid.origin[a]) + 0.5 * dx_;
  build_sign_classes();
}

namespace {
/// Relative rounding margin of the sign classes: a class is trusted only where the bound
/// clears 0 by 1e-10 of the stencil's max |phi| (the double evaluation of phi and of the
/// bounds each err by < ~1e-13 of it: <= 64 terms of weights summing to <= 1.25^3).
constexpr double kSignMargin = 1e-10;

/// Class from a bound [lo, hi] of phi over a region whose nodes have max |phi| = vabs.
uint8_t class_of(double lo, double hi, double vabs, uint8_t air, uint8_t water, uint8_t undecided) {
  const double margin = kSignMargin * vabs;
  if (lo > margin) return air;
  if (hi < -margin) return water;
  return undecided;  // includes NaN bounds
}
}  // namespace

uint8_t LevelSetField::cell_sign_class(const Vec3i& c) const {
  const bool cubic = interp_ == SurfaceInterpolation::Tricubic;
  const int r0 = cubic ? 1 : 0, r1 = cubic ? 2 : 1;  // stencil nodes c - r0 .. c + r1 (clamped)
  double vmin = std::numeric_limits<double>::infinity(), vmax = -vmin;
  bool nan = false;
  for (int k = std::max(c.z - r0, 0); k <= std::min(c.z + r1, n_.z - 1); ++k)
    for (int j = std::max(c.y - r0, 0); j <= std::min(c.y + r1, n_.y - 1); ++j)
      for (int i = std::max(c.x - r0, 0); i <= std::min(c.x + r1, n_.x - 1); ++i) {
        const double v = node(i, j, k);
        nan |= v != v;
        vmin = std::min(vmin, v);
        vmax = std::max(vmax, v);
      }
  if (nan) return kUndecided;
  const double vabs = std::max(std::fabs(vmin), std::fabs(vmax));
  if (!cubic) return class_of(vmin, vmax, vabs, kAir, kWater, kUndecided);  // trilinear: within its corners
  const double mid = 0.5 * (vmin + vmax), half = 0.5 * (vmax - vmin) * kTricubicWeightBound;
  const uint8_t quick = class_of(mid - half, mid + half, vabs, kAir, kWater, kUndecided);
  if (quick != kUndecided) return quick;
  double lo = 0.0, hi = 0.0;
  cubic_cell_hull(c, lo, hi);
  return class_of(lo, hi, vabs, kAir, kWater, kUndecided);
}

void LevelSetField::build_sign_classes() {
  const Vec3i cells = n_ - Vec3i(1, 1, 1);
  const int B = brick_;
  nbricks_ = Vec3i((cells.x + B - 1) / B, (cells.y + B - 1) / B, (cells.z + B - 1) / B);
  const int64_t nb = int64_t(nbricks_.volume());
  const std::size_t per_brick = std::size_t(B) * std::size_t(B) * std::size_t(B);
  brick_class_.assign(std::size_t(nb), kUndecided);
  // Per brick: one class from the bound of all its stencil nodes, else per cell.
  std::vector<std::vector<uint8_t>> mixed(static_cast<std::size_t>(nb));
  const bool cubic = interp_ == SurfaceInterpolation::Tricubic;
  const int r0 = cubic ? 1 : 0, r1 = cubic ? 1 : 0;  // stencil reach beyond the brick's nodes
  parallel_for(nb, [&](int64_t q) {
    const Vec3i bi(int(q % nbricks_.x), int((q / nbricks_.x) % nbricks_.y), int(q / (int64_t(nbricks_.x) * nbricks_.y)));
    const Vec3i lo(bi.x * B, bi.y * B, bi.z * B);
    const Vec3i hi(std::min(lo.x + B, cells.x), std::min(lo.y + B, cells.y), std::min(lo.z + B, cells.z));
    double vmin = std::numeric_limits<double>::infinity(), vmax = -vmin;
    bool nan = false;
    for (int k = std::max(lo.z - r0, 0); k <= std::min(hi.z + r1, n_.z - 1); ++k)
      for (int j = std::max(lo.y - r0, 0); j <= std::min(hi.y + r1, n_.y - 1); ++j)
        for (int i = std::max(lo.x - r0, 0); i <= std::min(hi.x + r1, n_.x - 1); ++i) {
          const double v = node(i, j, k);
          nan |= v != v;
          vmin = std::min(vmin, v);
          vmax = std::max(vmax, v);
        }
    uint8_t whole = kUndecided;
    if (!nan) {
      const double vabs = std::max(std::fabs(vmin), std::fabs(vmax));
      const double mid = 0.5 * (vmin + vmax), half = 0.5 * (vmax - vmin) * (cubic ? kTricubicWeightBound : 1.0);
      whole = class_of(mid - half, mid + half, vabs, kAir, kWater, kUndecided);
    }
    if (whole != kUndecided) {
      brick_class_[std::size_t(q)] = whole;
      return;
    }
    std::vector<uint8_t>& cc = mixed[std::size_t(q)];
    cc.assign(per_brick, kUndecided);
    for (int k = lo.z; k < hi.z; ++k)
      for (int j = lo.y; j < hi.y; ++j)
        for (int i = lo.x; i < hi.x; ++i)
          cc[std::size_t(i - lo.x) + std::size_t(B) * (std::size_t(j - lo.y) + std::size_t(B) * std::size_t(k - lo.z))] =
              cell_sign_class(Vec3i(i, j, k));
    // Every cell decided alike (the node bound was loose): one class for the brick.
    const uint8_t first = cc[0];
    bool uniform = first != kUndecided;
    for (int k = lo.z; k < hi.z && uniform; ++k)
      for (int j = lo.y; j < hi.y && uniform; ++j)
        for (int i = lo.x; i < hi.x && uniform; ++i)
          uniform = cc[std::size_t(i - lo.x) + std::size_t(B) * (std::size_t(j - lo.y) + std::size_t(B) * std::size_t(k - lo.z))] == first;
    if (uniform) {
      brick_class_[std::size_t(q)] = first;
      std::vector<uint8_t>().swap(cc);
    }
  });
  cell_class_.clear();
  uint32_t m = 0;
  for (int64_t q = 0; q < nb; ++q) {
    if (mixed[std::size_t(q)].empty()) continue;
    brick_class_[std::size_t(q)] = 2 + m++;
    cell_class_.insert(cell_class_.end(), mixed[std::size_t(q)].begin(), mixed[std::size_t(q)].end());
  }
}

bool LevelSetField::lattice_in_water(const double x[3]) const {
  int c[3];
  for (int a = 0; a < 3; ++a) c[a] = std::min(std::max(int(x[a]), 0), n_[a] - 2);  // the cell lattice_phi reads
  const int B = brick_;
  const int bx = c[0] / B, by = c[1] / B, bz = c[2] / B;
  const uint32_t bc = brick_class_[std::size_t(bx) + std::size_t(nbricks_.x) * (std::size_t(by) + std::size_t(nbricks_.y) * std::size_t(bz))];
  if (bc < 2) return bc == kWater;
  const uint8_t cc = cell_class_[std::size_t(bc - 2) * std::size_t(B) * std::size_t(B) * std::size_t(B) +
                                 std::size_t(c[0] - bx * B) +
                                 std::size_t(B) * (std::size_t(c[1] - by * B) + std::size_t(B) * std::size_t(c[2] - bz * B))];
  if (cc != kUndecided) return cc == kWater;
  return lattice_phi(x) < 0.0;
}

bool LevelSetField::in_water(const Vec3f& p) const {
  if (empty()) return false;
  double x[3];
  for (int a = 0; a < 3; ++a) {
    x[a] = (double(p[a]) - origin_[a]) / dx_;  // as phi()
    if (!(x[a] >= 0.0 && x[a] <= double(n_[a] - 1))) return false;
  }
  return lattice_in_water(x);
}

double LevelSetField::lattice_phi(const double x[3]) const {
  return interp_ == SurfaceInterpolation::Tricubic ? tricubic_phi(x, nullptr) : trilinear_phi(x);
}

void LevelSetField::cubic_stencil(int a, int c, int idx[4], double m[4][4]) const {
  // Catmull-Rom weights of nodes c-1 .. c+2 as cubics in the local X (Keys 1981, a = -1/2).
  static constexpr double kCr[4][4] = {{0.0, -0.5, 1.0, -0.5}, {1.0, 0.0, -2.5, 1.5}, {0.0, 0.5, 2.0, -1.5},
                                       {0.0, 0.0, -0.5, 0.5}};
  for (int i = 0; i < 4; ++i) {
    idx[i] = c - 1 + i;
    for (int p = 0; p < 4; ++p) m[i][p] = kCr[i][p];
  }
  if (c - 1 < 0) {  // ghost v_{-1} = 2 v_0 - v_1
    for (int p = 0; p < 4; ++p) m[1][p] += 2.0 * m[0][p], m[2][p] -= m[0][p], m[0][p] = 0.0;
    idx[0] = c;
  }
  if (c + 2 > n_[a] - 1) {  // ghost v_{n} = 2 v_{n-1} - v_{n-2}
    for (int p = 0; p < 4; ++p) m[2][p] += 2.0 * m[3][p], m[1][p] -= m[3][p], m[3][p] = 0.0;
    idx[3] = c + 1;
  }
}

void LevelSetField::cubic_cell_hull(const Vec3i& c, double& lo, double& hi) const {
  // Per axis: Bernstein coefficients (r) of each stencil weight (i); a cubic a0 + a1 X +
  // a2 X^2 + a3 X^3 has Bezier ordinates a0, a0 + a1/3, a0 + (2 a1 + a2)/3, a0+a1+a2+a3.
  int idx[3][4];
  double bz[3][4][4];
  for (int a = 0; a < 3; ++a) {
    double m[4][4];
    cubic_stencil(a, c[a], idx[a], m);
    for (int i = 0; i < 4; ++i) {
      bz[a][0][i] = m[i][0];
      bz[a][1][i] = m[i][0] + m[i][1] / 3.0;
      bz[a][2][i] = m[i][0] + (2.0 * m[i][1] + m[i][2]) / 3.0;
      bz[a][3][i] = m[i][0] + m[i][1] + m[i][2] + m[i][3];
    }
  }
  double v[4][4][4], t1[4][4][4], t2[4][4][4];  // [k][j][i]
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) v[k][j][i] = node(idx[0][i], idx[1][j], idx[2][k]);
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 4; ++j)
      for (int r = 0; r < 4; ++r)
        t1[k][j][r] = bz[0][r][0] * v[k][j][0] + bz[0][r][1] * v[k][j][1] + bz[0][r][2] * v[k][j][2] +
                      bz[0][r][3] * v[k][j][3];
  for (int k = 0; k < 4; ++k)
    for (int s = 0; s < 4; ++s)
      for (int r = 0; r < 4; ++r)
        t2[k][s][r] = bz[1][s][0] * t1[k][0][r] + bz[1][s][1] * t1[k][1][r] + bz[1][s][2] * t1[k][2][r] +
                      bz[1][s][3] * t1[k][3][r];
  lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int u = 0; u < 4; ++u)
    for (int s = 0; s < 4; ++s)
      for (int r = 0; r < 4; ++r) {
        const double x = bz[2][u][0] * t2[0][s][r] + bz[2][u][1] * t2[1][s][r] + bz[2][u][2] * t2[2][s][r] +
                         bz[2][u][3] * t2[3][s][r];
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
}

double LevelSetField::tricubic_phi(const double xin[3], double* grad) const {
  int idx[3][4];
  double w[3][4], dw[3][4];
  for (int a = 0; a < 3; ++a) {
    const int c = std::min(std::max(int(xin[a]), 0), n_[a] - 2);
    const double X = xin[a] - c;
    double m[4][4];
    cubic_stencil(a, c, idx[a], m);
    for (int i = 0; i < 4; ++i) {
      w[a][i] = ((m[i][3] * X + m[i][2]) * X + m[i][1]) * X + m[i][0];
      dw[a][i] = (3.0 * m[i][3] * X + 2.0 * m[i][2]) * X + m[i][1];
    }
  }
  double f = 0.0, gx = 0.0, gy = 0.0, gz = 0.0;
  for (int k = 0; k < 4; ++k) {
    double fk = 0.0, gxk = 0.0, gyk = 0.0;
    for (int j = 0; j < 4; ++j) {
      double fj = 0.0, gxj = 0.0;
      for (int i = 0; i < 4; ++i) {
        const double v = node(idx[0][i], idx[1][j], idx[2][k]);
        fj += w[0][i] * v;
        gxj += dw[0][i] * v;
      }
      fk += w[1][j] * fj;
      gxk += w[1][j] * gxj;
      gyk += dw[1][j] * fj;
    }
    f += w[2][k] * fk;
    gx += w[2][k] * gxk;
    gy += w[2][k] * gyk;
    gz += dw[2][k] * fk;
  }
  if (grad) grad[0] = gx, grad[1] = gy, grad[2] = gz;
  return f;
}

double LevelSetField::trilinear_phi(const double xin[3]) const {
  double x[3];
  int c[3];
  for (int a = 0; a < 3; ++a) {
    c[a] = std::min(std::max(int(xin[a]), 0), n_[a] - 2);
    x[a] = xin[a] - c[a];
  }
  const auto lerp = [](double a, double b, double t) { return a + (b - a) * t; };
  const int i = c[0], j = c[1], k = c[2];
  return lerp(lerp(lerp(node(i, j, k), node(i + 1, j, k), x[0]), lerp(node(i, j + 1, k), node(i + 1, j + 1, k), x[0]), x[1]),
              lerp(lerp(node(i, j, k + 1), node(i + 1, j, k + 1), x[0]),
                   lerp(node(i, j + 1, k + 1), node(i + 1, j + 1, k + 1), x[0]), x[1]),
              x[2]);
}

double LevelSetField::phi(const Vec3f& p) const {
  if (empty()) return std::numeric_limits<double>::infinity();
  double x[3];
  for (int a = 0; a < 3; ++a) {
    x[a] = (double(p[a]) - origin_[a]) / dx_;
    if (!(x[a] >= 0.0 && x[a] <= double(n_[a] - 1))) return std::numeric_limits<double>::infinity();
  }
  return lattice_phi(x);
}

Vec3f LevelSetField::node_gradient(int i, int j, int k) const {
  const int idx[3] = {i, j, k};
  Vec3f g;
  for (int a = 0; a < 3; ++a) {
    int lo[3] = {i, j, k}, hi[3] = {i, j, k};
    lo[a] = std::max(idx[a] - 1, 0);
    hi[a] = std::min(idx[a] + 1, n_[a] - 1);
    g[a] = float((node(hi[0], hi[1], hi[2]) - node(lo[0], lo[1], lo[2])) / double(hi[a] - lo[a]));
  }
  return g;
}

Vec3f LevelSetField::cubic_gradient(const Vec3f& p) const {
  double x[3], g[3];
  for (int a = 0; a < 3; ++a) x[a] = std::clamp((double(p[a]) - origin_[a]) / dx_, 0.0, double(n_[a] - 1));
  tricubic_phi(x, g);
  return Vec3f(float(g[0]), float(g[1]), float(g[2]));
}

Vec3f LevelSetField::gradient(const Vec3f& p) const {
  if (empty()) return {};
  if (interp_ == SurfaceInterpolation::Tricubic) return cubic_gradient(p);
  double x[3];
  int c[3];
  for (int a = 0; a < 3; ++a) {
    x[a] = std::clamp((double(p[a]) - origin_[a]) / dx_, 0.0, double(n_[a] - 1));
    c[a] = std::min(int(x[a]), n_[a] - 2);
    x[a] -= c[a];
  }
  Vec3f g;
  for (int n = 0; n < 8; ++n) {
    const int ox = n & 1, oy = (n >> 1) & 1, oz = (n >> 2) & 1;
    const double w = (ox ? x[0] : 1.0 - x[0]) * (oy ? x[1] : 1.0 - x[1]) * (oz ? x[2] : 1.0 - x[2]);
    g += node_gradient(c[0] + ox, c[1] + oy, c[2] + oz) * float(w);
  }
  return g;
}

std::vector<LevelSetBrick> LevelSetField::surface_bricks() const {
  std::vector<LevelSetBrick> out;
  if (empty()) return out;
  const Vec3i cells = n_ - Vec3i(1, 1, 1);
  const Vec3i nb((cells.x + brick_ - 1) / brick_, (cells.y + brick_ - 1) / brick_, (cells.z + brick_ - 1) / brick_);
  for (int bk = 0; bk < nb.z; ++bk)
    for (int bj = 0; bj < nb.y; ++bj)
      for (int bi = 0; bi < nb.x; ++bi) {
        LevelSetBrick b;
        b.lo = Vec3i(bi * brick_, bj * brick_, bk * brick_);
        b.hi = Vec3i(std::min(b.lo.x + brick_, cells.x), std::min(b.lo.y + brick_, cells.y),
                     std::min(b.lo.z + brick_, cells.z));
        if (interp_ == SurfaceInterpolation::Tricubic) {
          // Every node the brick's cell stencils read, and the weight bound around them.
          double vmin = std::numeric_limits<double>::infinity(), vmax = -vmin;
          for (int k = std::max(b.lo.z - 1, 0); k <= std::min(b.hi.z + 1, n_.z - 1); ++k)
            for (int j = std::max(b.lo.y - 1, 0); j <= std::min(b.hi.y + 1, n_.y - 1); ++j)
              for (int i = std::max(b.lo.x - 1, 0); i <= std::min(b.hi.x + 1, n_.x - 1); ++i) {
                const double v = node(i, j, k);
                vmin = std::min(vmin, v);
                vmax = std::max(vmax, v);
              }
          const double mid = 0.5 * (vmin + vmax), half = 0.5 * (vmax - vmin) * kTricubicWeightBound;
          const bool on_box = b.lo.x == 0 || b.lo.y == 0 || b.lo.z == 0 || b.hi.x == cells.x || b.hi.y == cells.y ||
                              b.hi.z == cells.z;
          if (mid - half < 0.0 && (mid + half >= 0.0 || on_box)) out.push_back(b);
          continue;
        }
        bool neg = false, nonneg = false;
        for (int k = b.lo.z; k <= b.hi.z && !(neg && nonneg); ++k)
          for (int j = b.lo.y; j <= b.hi.y; ++j)
            for (int i = b.lo.x; i <= b.hi.x; ++i) {
              const double v = node(i, j, k);
              neg |= v < 0.0;
              nonneg |= v >= 0.0;
            }
        bool cap = false;  // a water node on a lattice-box face of the brick
        for (int a = 0; a < 3 && !cap && !(neg && nonneg); ++a)
          for (int side = 0; side < 2 && !cap; ++side) {
            const int face = side ? b.hi[a] : b.lo[a];
            if (face != (side ? n_[a] - 1 : 0)) continue;
            const int u = (a + 1) % 3, v = (a + 2) % 3;
            for (int q = b.lo[v]; q <= b.hi[v] && !cap; ++q)
              for (int p = b.lo[u]; p <= b.hi[u] && !cap; ++p) {
                int idx[3];
                idx[a] = face, idx[u] = p, idx[v] = q;
                cap = node(idx[0], idx[1], idx[2]) < 0.0;
              }
          }
        if ((neg && nonneg) || cap) out.push_back(b);
      }
  if (interp_ != SurfaceInterpolation::Tricubic) return out;
  // Tricubic candidates (weight bound above) -> per-cell mask from the Bezier hull (exact
  // bound of the tricubic over a cell: convex hull of its control net). A brick stays if
  // a cell straddles 0, or it lies on the lattice box and a cell reaches below 0 (a cap).
  std::vector<char> keep(out.size(), 0);
  parallel_for(int64_t(out.size()), [&](int64_t q) {
    LevelSetBrick& b = out[std::size_t(q)];
    const Vec3i n = b.hi - b.lo;
    b.cell_mask.assign((std::size_t(n.volume()) + 63) / 64, 0);
    const bool on_box = b.lo.x == 0 || b.lo.y == 0 || b.lo.z == 0 || b.hi.x == cells.x || b.hi.y == cells.y ||
                        b.hi.z == cells.z;
    bool any = false, below = false;
    for (int k = 0; k < n.z; ++k)
      for (int j = 0; j < n.y; ++j)
        for (int i = 0; i < n.x; ++i) {
          // Cheap bound first (the 64 stencil nodes and the weight bound), then the hull.
          const Vec3i c = b.lo + Vec3i(i, j, k);
          double vmin = std::numeric_limits<double>::infinity(), vmax = -vmin;
          for (int kk = std::max(c.z - 1, 0); kk <= std::min(c.z + 2, n_.z - 1); ++kk)
            for (int jj = std::max(c.y - 1, 0); jj <= std::min(c.y + 2, n_.y - 1); ++jj)
              for (int ii = std::max(c.x - 1, 0); ii <= std::min(c.x + 2, n_.x - 1); ++ii) {
                const double v = node(ii, jj, kk);
                vmin = std::min(vmin, v);
                vmax = std::max(vmax, v);
              }
          const double mid = 0.5 * (vmin + vmax), half = 0.5 * (vmax - vmin) * kTricubicWeightBound;
          if (!(mid - half < 0.0)) continue;
          double lo = mid - half, hi = mid + half;
          if (hi >= 0.0) cubic_cell_hull(c, lo, hi);
          below |= lo < 0.0;
          if (lo < 0.0 && hi >= 0.0) {
            const std::size_t bit = std::size_t(i + n.x * (j + n.y * k));
            b.cell_mask[bit >> 6] |= uint64_t(1) << (bit & 63);
            any = true;
          }
        }
    keep[std::size_t(q)] = any || (on_box && below);
  });
  std::vector<LevelSetBrick> kept;
  for (std::size_t q = 0; q < out.size(); ++q)
    if (keep[q]) kept.push_back(std::move(out[q]));
  return kept;
}

void LevelSetField::brick_box(const LevelSetBrick& b, Vec3f& lo, Vec3f& hi) const {
  for (int a = 0; a < 3; ++a) {
    lo[a] = float(origin_[a] + double(b.lo[a]) * dx_);
    hi[a] = float(origin_[a] + double(b.hi[a]) * dx_);
  }
}

}  // namespace bubbles::render
