#include "sim/grid/multigrid.h"

#include <algorithm>
#include <cmath>
#include "sim/core/error.h"

namespace bubbles {
namespace {

constexpr uint8_t kFluid = uint8_t(PoissonCell::Fluid);
constexpr uint8_t kDirichlet = uint8_t(PoissonCell::Dirichlet);
constexpr uint8_t kNeumann = uint8_t(PoissonCell::Neumann);

/// Red-black colour of interior cell (i,j,k): 0 = red ((i+j+k) even), 1 = black.
inline int first_of_colour(int colour, int j, int k) { return (colour + j + k) & 1; }

/// Gauss-Seidel update of one cell: x_c = (b_c + off * sum_n x_n) / diag_c.
inline float gs_cell(const float* x, const float* b, float d, float off, int64_t c, int64_t sy, int64_t sz) {
  const float s = x[c - 1] + x[c + 1] + x[c - sy] + x[c + sy] + x[c - sz] + x[c + sz];
  return (b[c] + off * s) / d;
}

/// Per-face coefficients of a variable level: cx[c] couples c-1 and c, and so on.
struct FaceCoefs {
  const float* cx;
  const float* cy;
  const float* cz;
  explicit FaceCoefs(const PoissonLevel& L) : cx(L.coef[0].data()), cy(L.coef[1].data()), cz(L.coef[2].data()) {}
  /// sum over the 6 faces of coef_f x_n.
  float neighbour_sum(const float* x, int64_t c, int64_t sy, int64_t sz) const {
    return cx[c] * x[c - 1] + cx[c + 1] * x[c + 1] + cy[c] * x[c - sy] + cy[c + sy] * x[c + sy] + cz[c] * x[c - sz] +
           cz[c + sz] * x[c + sz];
  }
};

/// Red-black Gauss-Seidel on one x-row r for one colour (cells of the other colour are
/// only read).
inline void gs_row(PoissonLevel& L, int colour, int64_t r) {
  const PaddedLayout& lay = L.layout;
  float* x = L.x.data();
  const float* b = L.b.data();
  const float* d = L.diag.data();
  const int j = int(r % lay.res.y), k = int(r / lay.res.y);
  const int64_t base = lay.row_start(r);
  if (L.variable) {
    const FaceCoefs f(L);
    for (int i = first_of_colour(colour, j, k); i < lay.res.x; i += 2) {
      const int64_t c = base + i;
      if (d[c] != 0.0f) x[c] = (b[c] + f.neighbour_sum(x, c, lay.sy, lay.sz)) / d[c];
    }
    return;
  }
  for (int i = first_of_colour(colour, j, k); i < lay.res.x; i += 2) {
    const int64_t c = base + i;
    if (d[c] != 0.0f) x[c] = gs_cell(x, b, d[c], L.off, c, lay.sy, lay.sz);
  }
}

/// The first red row update from a zero guess: red fluid cells get b/diag (their
/// neighbours are all black, hence 0), every other cell of the row is set to 0.
inline void gs_first_red_row(PoissonLevel& L, int64_t r) {
  const PaddedLayout& lay = L.layout;
  float* x = L.x.data();
  const float* b = L.b.data();
  const float* d = L.diag.data();
  const int j = int(r % lay.res.y), k = int(r / lay.res.y);
  const int64_t base = lay.row_start(r);
  const int red_parity = first_of_colour(0, j, k);
  for (int i = 0; i < lay.res.x; ++i) {
    const int64_t c = base + i;
    x[c] = ((i & 1) == red_parity && d[c] != 0.0f) ? b[c] / d[c] : 0.0f;
  }
}

/// Planes per block of the fused colour pair, and the level size below which two plain
/// passes are used (the whole level is then cache-resident anyway).
constexpr int kPlaneBlock = 8;
constexpr int64_t kFuseMinCells = 1 << 15;

/// One colour over the whole level, then the other (first_row(r), then second_row(r) for
/// every row r), fused into one pass over memory: blocks of kPlaneBlock z-planes get the
/// first colour, then the second colour runs one plane behind. A second-colour cell reads
/// first-colour neighbours at k-1, k, k+1, all updated by then; a first-colour cell
/// reads second-colour neighbours at k-1 and k+1, not yet updated. Every cell therefore
/// sees exactly the values of the two separate sweeps: the result is bitwise the same,
/// for any thread count.
template <class First, class Second>
void colour_pair(const PaddedLayout& lay, First&& first_row, Second&& second_row) {
  const int ny = lay.res.y, nz = lay.res.z;
  if (lay.cells() < kFuseMinCells || nz < 2 * kPlaneBlock) {
    for_rows(lay, first_row);
    for_rows(lay, second_row);
    return;
  }
  for (int k0 = 0; k0 < nz; k0 += kPlaneBlock) {
    const int k1 = std::min(k0 + kPlaneBlock, nz);
    const int64_t first_base = int64_t(ny) * k0;
    for_rows(ny, k1 - k0, [&](int64_t r) { first_row(first_base + r); });
    const int s0 = std::max(k0 - 1, 0), s1 = k1 == nz ? nz : k1 - 1;
    const int64_t second_base = int64_t(ny) * s0;
    for_rows(ny, s1 - s0, [&](int64_t r) { second_row(second_base + r); });
  }
}

/// res = b - A x on fluid cells, 0 elsewhere.
void residual(PoissonLevel& L) {
  const PaddedLayout& lay = L.layout;
  const float* x = L.x.data();
  const float* b = L.b.data();
  const float* d = L.diag.data();
  float* res = L.res.data();
  const float off = L.off;
  const int nx = lay.res.x;
  const int64_t sy = lay.sy, sz = lay.sz;
  if (L.variable) {
    const FaceCoefs f(L);
    for_rows(lay, [&](int64_t r) {
      const int64_t base = lay.row_start(r);
      for (int i = 0; i < nx; ++i) {
        const int64_t c = base + i;
        res[c] = d[c] != 0.0f ? b[c] - (d[c] * x[c] - f.neighbour_sum(x, c, sy, sz)) : 0.0f;
      }
    });
    return;
  }
  for_rows(lay, [&](int64_t r) {
    const int64_t base = lay.row_start(r);
    for (int i = 0; i < nx; ++i) {
      const int64_t c = base + i;
      const float s = x[c - 1] + x[c + 1] + x[c - sy] + x[c + sy] + x[c - sz] + x[c + sz];
      res[c] = d[c] != 0.0f ? b[c] - (d[c] * x[c] - off * s) : 0.0f;
    }
  });
}

/// Fine indices along one axis that coarse index I gathers from (in range only), with the
/// transposed trilinear weights: children 2I, 2I+1 weigh 3/4, outer cells 2I-1, 2I+2 weigh
/// 1/4 (cell-centred linear interpolation), halved so that each axis sums to one.
struct AxisStencil {
  int n = 0;
  int fine[4]{};
  float w[4]{};
};
AxisStencil restrict_stencil(int I, bool coarsened, int fine_n) {
  AxisStencil s;
  if (!coarsened) {
    s.n = 1;
    s.fine[0] = I;
    s.w[0] = 1.0f;
    return s;
  }
  const int idx[4] = {2 * I - 1, 2 * I, 2 * I + 1, 2 * I + 2};
  const float w[4] = {0.125f, 0.375f, 0.375f, 0.125f};
  for (int q = 0; q < 4; ++q) {
    if (idx[q] < 0 || idx[q] >= fine_n) continue;  // ghost/padding: residual there is 0
    s.fine[s.n] = idx[q];
    s.w[s.n] = w[q];
    ++s.n;
  }
  return s;
}

/// Interpolation stencil along one axis of fine index i: parent (3/4) first, then the
/// parent's neighbour towards i (1/4); a non-coarsened axis has the single weight 1.
/// Coarse indices -1 and n_c are ghosts.
inline int prolong_axis(int i, bool coarsened, int out[2], float w[2]) {
  if (!coarsened) { out[0] = i; w[0] = 1.0f; return 1; }
  const int parent = i >> 1;
  out[0] = parent; w[0] = 0.75f;
  out[1] = (i & 1) ? parent + 1 : parent - 1; w[1] = 0.25f;
  return 2;
}

/// Children of coarse index I along one axis: [first, last] (clipped to the fine size).
inline void child_range(int I, bool coarsened, int fine_n, int& first, int& last) {
  first = coarsened ? 2 * I : I;
  last = coarsened ? std::min(2 * I + 1, fine_n - 1) : I;
}

/// coarse.b = R fine.res with R = P^T / 2^d (d = coarsened axes): a weighted average, so
/// the coarse equation with coefficients 4^-level matches the Galerkin scaling P^T A P.
/// The Neumann fold of prolong_add enters transposed: each child hands fold * res to its
/// parent.
void restrict_residual(const PoissonLevel& F, PoissonLevel& C) {
  const PaddedLayout& fl = F.layout;
  const PaddedLayout& cl = C.layout;
  const float* res = F.res.data();
  float* b = C.b.data();
  const float* cd = C.diag.data();
  const float* fold = F.fold.data();
  const float scale = 1.0f / float((F.coarsened[0] ? 2 : 1) * (F.coarsened[1] ? 2 : 1) * (F.coarsened[2] ? 2 : 1));
  const int ncx = cl.res.x;
  for_rows(cl, [&](int64_t r) {
    const int J = int(r % cl.res.y), K = int(r / cl.res.y);
    const AxisStencil sy = restrict_stencil(J, F.coarsened[1], fl.res.y);
    const AxisStencil sz = restrict_stencil(K, F.coarsened[2], fl.res.z);
    int j0, j1, k0, k1;
    child_range(J, F.coarsened[1], fl.res.y, j0, j1);
    child_range(K, F.coarsened[2], fl.res.z, k0, k1);
    thread_local std::vector<float> acc;
    acc.assign(size_t(ncx), 0.0f);
    float* a = acc.data();
    if (F.coarsened[0]) {
      // Fine x-rows are read at 2I-1 .. 2I+2; index -1 and anything past the row's end
      // land in ghost cells (the next row's leading ghost for odd sizes), which hold 0.
      for (int qz = 0; qz < sz.n; ++qz)
        for (int qy = 0; qy < sy.n; ++qy) {
          const float* fr = res + fl.index(0, sy.fine[qy], sz.fine[qz]);
          const float w = sy.w[qy] * sz.w[qz];
          for (int I = 0; I < ncx; ++I)
            a[I] += w * (0.125f * (fr[2 * I - 1] + fr[2 * I + 2]) + 0.375f * (fr[2 * I] + fr[2 * I + 1]));
        }
      for (int k = k0; k <= k1; ++k)
        for (int j = j0; j <= j1; ++j) {
          const int64_t row = fl.index(0, j, k);
          const float* fr = res + row;
          const float* fo = fold + row;
          for (int I = 0; I < ncx; ++I) a[I] += scale * (fo[2 * I] * fr[2 * I] + fo[2 * I + 1] * fr[2 * I + 1]);
        }
    } else {
      for (int qz = 0; qz < sz.n; ++qz)
        for (int qy = 0; qy < sy.n; ++qy) {
          const float* fr = res + fl.index(0, sy.fine[qy], sz.fine[qz]);
          const float w = sy.w[qy] * sz.w[qz];
          for (int I = 0; I < ncx; ++I) a[I] += w * fr[I];
        }
      for (int k = k0; k <= k1; ++k)
        for (int j = j0; j <= j1; ++j) {
          const int64_t row = fl.index(0, j, k);
          for (int I = 0; I < ncx; ++I) a[I] += scale * fold[row + I] * res[row + I];
        }
    }
    const int64_t base = cl.row_start(r);
    for (int I = 0; I < ncx; ++I) b[base + I] = cd[base + I] != 0.0f ? a[I] : 0.0f;
  });
}

/// fine.x += P coarse.x on fine fluid cells: cell-centred trilinear interpolation, weight
/// 3/4 on the parent and 1/4 on the parent's neighbour towards the child, per axis, plus
/// the Neumann fold (weight of solid coarse cells given to the parent).
void prolong_add(PoissonLevel& F, const PoissonLevel& C) {
  const PaddedLayout& fl = F.layout;
  const PaddedLayout& cl = C.layout;
  float* x = F.x.data();
  const float* fd = F.diag.data();
  const float* xc = C.x.data();
  const float* fold = F.fold.data();
  const int ncx = cl.res.x, nfx = fl.res.x;
  for_rows(fl, [&](int64_t r) {
    const int j = int(r % fl.res.y), k = int(r / fl.res.y);
    int cy[2], cz[2];
    float wy[2], wz[2];
    const int ny = prolong_axis(j, F.coarsened[1], cy, wy), nz = prolong_axis(k, F.coarsened[2], cz, wz);
    // v[I+1] = y-z interpolated coarse row at I = -1 .. ncx (ghost ends hold 0).
    thread_local std::vector<float> v;
    v.assign(size_t(ncx) + 2, 0.0f);
    for (int qz = 0; qz < nz; ++qz)
      for (int qy = 0; qy < ny; ++qy) {
        const float* cr = xc + cl.index(-1, cy[qy], cz[qz]);
        const float w = wy[qy] * wz[qz];
        for (int I = 0; I < ncx + 2; ++I) v[size_t(I)] += w * cr[I];
      }
    const float* parent = xc + cl.index(0, cy[0], cz[0]);
    const int64_t base = fl.row_start(r);
    float* xr = x + base;
    const float* dr = fd + base;
    const float* fo = fold + base;
    const float* vv = v.data() + 1;  // vv[I] for I = -1 .. ncx
    if (F.coarsened[0]) {
      for (int i = 0; i < nfx; ++i) {
        const int I = i >> 1;
        const float val = 0.75f * vv[I] + 0.25f * vv[(i & 1) ? I + 1 : I - 1] + fo[i] * parent[I];
        xr[i] += dr[i] != 0.0f ? val : 0.0f;
      }
    } else {
      for (int i = 0; i < nfx; ++i) xr[i] += dr[i] != 0.0f ? vv[i] + fo[i] * parent[i] : 0.0f;
    }
  });
}

/// Diagonal of a coarse level: the sum of the face weights weight(a, face) (face = the
/// padded index of the face's upper cell) towards fluid and Dirichlet neighbours; a
/// Dirichlet neighbour at its cell centre counts like a fluid one, a Dirichlet ghost
/// outside an open wall sits on the wall (half a cell away: twice the weight), Neumann
/// adds nothing. Non-fluid cells get 0.
template <class Weight>
void coarse_diagonal(PoissonLevel& C, Weight&& weight) {
  const PaddedLayout& cl = C.layout;
  const int64_t stride[3] = {1, cl.sy, cl.sz};
  for_rows(cl, [&](int64_t r) {
    const int J = int(r % cl.res.y), K = int(r / cl.res.y);
    for (int I = 0; I < cl.res.x; ++I) {
      const int64_t c = cl.index(I, J, K);
      if (C.type[size_t(c)] != kFluid) { C.diag[size_t(c)] = 0.0f; continue; }
      const int idx[3] = {I, J, K};
      float d = 0.0f;
      for (int a = 0; a < 3; ++a)
        for (int side = 0; side < 2; ++side) {
          const int64_t nb = c + (side ? stride[a] : -stride[a]);
          if (C.type[size_t(nb)] == kNeumann) continue;
          const bool ghost = side ? idx[a] == cl.res[a] - 1 : idx[a] == 0;
          d += (ghost ? 2.0f : 1.0f) * weight(a, side ? nb : c);
        }
      C.diag[size_t(c)] = d;
    }
  });
}

}  // namespace

void MultigridPreconditioner::resize(Vec3i res, const std::array<bool, 6>& open, const MultigridSettings& s,
                                     bool variable) {
  BUBBLES_CHECK_GT(res.volume(), 0);
  BUBBLES_CHECK_GE(s.sweeps, 1);
  BUBBLES_CHECK_GE(s.coarsest_max_dim, 2);
  open_ = open;
  settings_ = s;
  std::vector<Vec3i> sizes{res};
  while (std::max({sizes.back().x, sizes.back().y, sizes.back().z}) > s.coarsest_max_dim) {
    const Vec3i f = sizes.back();
    sizes.push_back({f.x > 1 ? (f.x + 1) / 2 : 1, f.y > 1 ? (f.y + 1) / 2 : 1, f.z > 1 ? (f.z + 1) / 2 : 1});
  }
  const bool same = levels_.size() == sizes.size() && levels_.front().layout.res == res;
  if (!same) levels_.assign(sizes.size(), PoissonLevel{});
  for (size_t l = 0; l < sizes.size(); ++l) {
    PoissonLevel& L = levels_[l];
    if (!same) {
      L.layout = PaddedLayout(sizes[l]);
      const size_t n = size_t(L.layout.count);
      L.type.assign(n, kNeumann);
      L.diag.assign(n, 0.0f);
      L.x.assign(n, 0.0f);
      L.b.assign(n, 0.0f);
      if (l + 1 < sizes.size()) {
        L.res.assign(n, 0.0f);
        L.fold.assign(n, 0.0f);
      }
    }
    if (l == 0) {
      L.off = 1.0f;
      L.axis_coef = {1.0f, 1.0f, 1.0f};
    } else {
      const PoissonLevel& F = levels_[l - 1];
      L.off = F.off * 0.25f;
      for (int a = 0; a < 3; ++a) L.axis_coef[size_t(a)] = F.axis_coef[size_t(a)] * (F.coarsened[size_t(a)] ? 0.25f : 1.0f);
    }
    for (int a = 0; a < 3; ++a) L.coarsened[size_t(a)] = l + 1 < sizes.size() && sizes[l][a] > 1;
    L.variable = variable;
    for (auto& c : L.coef) {
      if (variable) c.resize(size_t(L.layout.count), 0.0f);
      else std::vector<float>().swap(c);
    }
  }
  // Traffic model (docs/performance.md): each array a kernel touches counted once per
  // pass over the interior cells (4 B per float); stencil neighbours assumed cached.
  const int nu = s.sweeps;
  double bytes = 12.0 * double(levels_[0].layout.cells());  // r (double) -> b (float)
  for (size_t l = 0; l + 1 < levels_.size(); ++l) {
    const double n = double(levels_[l].layout.cells()), nc = double(levels_[l + 1].layout.cells());
    const int colour_sweeps = (2 * nu - 1) + 2 * nu;  // after the first red-from-zero sweep
    const double coef = variable ? 12.0 * n : 0.0;    // variable: 3 face coefficients per pass
    bytes += 12.0 * n + (16.0 * n + coef) * colour_sweeps;  // sweeps: read b, diag, x; write x
    bytes += 16.0 * n + coef;                         // residual: read x, b, diag; write res
    bytes += 8.0 * n + 8.0 * nc;                      // restriction: res, fold; coarse diag, b
    bytes += 16.0 * n + 4.0 * nc;                     // prolongation: x (r/w), diag, fold; coarse x
  }
  level_bytes_ = bytes;
  bytes_per_apply_ = bytes;
}

void MultigridPreconditioner::build() {
  BUBBLES_CHECK(!levels_.empty());
  for (size_t l = 1; l < levels_.size(); ++l) {
    build_coarse_level(l);
    build_fold(l - 1);
  }
  factor_coarsest();
  const size_t n = coarse_cells_.size();
  bytes_per_apply_ = level_bytes_ + 8.0 * double(n * n) + 16.0 * double(n);  // + dense solve
}

void MultigridPreconditioner::build_coarse_level(size_t l) {
  const PoissonLevel& F = levels_[l - 1];
  PoissonLevel& C = levels_[l];
  const PaddedLayout& fl = F.layout;
  const PaddedLayout& cl = C.layout;
  // Ghost layer: Dirichlet outside open walls, Neumann outside closed ones.
  for (int k = -1; k <= cl.res.z; ++k)
    for (int j = -1; j <= cl.res.y; ++j)
      for (int i = -1; i <= cl.res.x; ++i) {
        const int n[3] = {i, j, k};
        for (int a = 0; a < 3; ++a) {
          if (n[a] < 0 || n[a] >= cl.res[a]) {
            const bool open = open_[size_t(2 * a + (n[a] < 0 ? 0 : 1))];
            C.type[size_t(cl.index(i, j, k))] = open ? kDirichlet : kNeumann;
            break;
          }
        }
      }
  // Coarse types from the children (as McAdams et al. 2010): Dirichlet wins, then fluid.
  for_rows(cl, [&](int64_t r) {
    const int J = int(r % cl.res.y), K = int(r / cl.res.y);
    for (int I = 0; I < cl.res.x; ++I) {
      bool any_dirichlet = false, any_fluid = false;
      const int i0 = F.coarsened[0] ? 2 * I : I, j0 = F.coarsened[1] ? 2 * J : J, k0 = F.coarsened[2] ? 2 * K : K;
      const int i1 = F.coarsened[0] ? std::min(2 * I + 1, fl.res.x - 1) : I;
      const int j1 = F.coarsened[1] ? std::min(2 * J + 1, fl.res.y - 1) : J;
      const int k1 = F.coarsened[2] ? std::min(2 * K + 1, fl.res.z - 1) : K;
      for (int k = k0; k <= k1; ++k)
        for (int j = j0; j <= j1; ++j)
          for (int i = i0; i <= i1; ++i) {
            const uint8_t t = F.type[size_t(fl.index(i, j, k))];
            any_dirichlet |= t == kDirichlet;
            any_fluid |= t == kFluid;
          }
      C.type[size_t(cl.index(I, J, K))] = any_dirichlet ? kDirichlet : (any_fluid ? kFluid : kNeumann);
    }
  });
  if (C.variable) {
    build_coarse_coefficients(l);
    return;
  }
  // Coarse operator: 7-point Laplacian with coefficient (dx/H_a)^2 per axis.
  coarse_diagonal(C, [&](int a, int64_t) { return C.axis_coef[size_t(a)]; });
}

void MultigridPreconditioner::build_coarse_coefficients(size_t l) {
  const PoissonLevel& F = levels_[l - 1];
  PoissonLevel& C = levels_[l];
  const PaddedLayout& fl = F.layout;
  const PaddedLayout& cl = C.layout;
  // Face of axis a at coarse (I,J,K) (between coarse cells I-1 and I along a): the mean of
  // the open (non-zero) fine faces on the same plane covering it, times 1/4. Faces on the domain boundary
  // (I = 0 or I = res) are included: their conductance enters the Dirichlet ghost weight.
  for (int a = 0; a < 3; ++a) {
    const Vec3i o = axis_offset(a);
    const Vec3i n = cl.res + o;  // coarse face counts along each axis
    float* cc = C.coef[size_t(a)].data();
    const float* fc = F.coef[size_t(a)].data();
    for_rows(n.y, n.z, [&](int64_t r) {
      const int J = int(r % n.y), K = int(r / n.y);
      for (int I = 0; I < n.x; ++I) {
        const int idx[3] = {I, J, K};
        int lo[3], hi[3];
        for (int b = 0; b < 3; ++b) {
          if (b == a) {
            // The fine face plane: 2I when coarsened (clipped to the fine face count).
            const int f = F.coarsened[size_t(b)] ? std::min(2 * idx[b], fl.res[b]) : idx[b];
            lo[b] = hi[b] = f;
          } else {
            child_range(idx[b], F.coarsened[size_t(b)], fl.res[b], lo[b], hi[b]);
          }
        }
        float sum = 0.0f;
        int count = 0;
        for (int k = lo[2]; k <= hi[2]; ++k)
          for (int j = lo[1]; j <= hi[1]; ++j)
            for (int i = lo[0]; i <= hi[0]; ++i) {
              const float w = fc[fl.index(i, j, k)];
              if (w > 0.0f) sum += w, ++count;  // blocked faces (0) do not thin the mean
            }
        cc[cl.index(I, J, K)] = count ? 0.25f * sum / float(count) : 0.0f;
      }
    });
  }
  coarse_diagonal(C, [&](int a, int64_t face) { return C.coef[size_t(a)][size_t(face)]; });
}

void MultigridPreconditioner::build_fold(size_t l) {
  PoissonLevel& F = levels_[l];
  const PoissonLevel& C = levels_[l + 1];
  const PaddedLayout& fl = F.layout;
  const PaddedLayout& cl = C.layout;
  for_rows(fl, [&](int64_t r) {
    const int j = int(r % fl.res.y), k = int(r / fl.res.y);
    int cy[2], cz[2];
    float wy[2], wz[2];
    const int ny = prolong_axis(j, F.coarsened[1], cy, wy), nz = prolong_axis(k, F.coarsened[2], cz, wz);
    const int64_t base = fl.row_start(r);
    for (int i = 0; i < fl.res.x; ++i) {
      const int64_t c = base + i;
      float folded = 0.0f;
      if (F.diag[size_t(c)] != 0.0f) {
        int cx[2];
        float wx[2];
        const int nx = prolong_axis(i, F.coarsened[0], cx, wx);
        for (int qz = 0; qz < nz; ++qz)
          for (int qy = 0; qy < ny; ++qy)
            for (int qx = 0; qx < nx; ++qx)
              if (C.type[size_t(cl.index(cx[qx], cy[qy], cz[qz]))] == kNeumann) folded += wz[qz] * wy[qy] * wx[qx];
      }
      F.fold[size_t(c)] = folded;
    }
  });
}

void MultigridPreconditioner::factor_coarsest() {
  const PoissonLevel& C = levels_.back();
  const PaddedLayout& cl = C.layout;
  coarse_cells_.clear();
  for (int k = 0; k < cl.res.z; ++k)
    for (int j = 0; j < cl.res.y; ++j)
      for (int i = 0; i < cl.res.x; ++i)
        if (C.diag[size_t(cl.index(i, j, k))] != 0.0f) coarse_cells_.push_back(cl.index(i, j, k));
  const size_t n = coarse_cells_.size();
  BUBBLES_CHECK_LE(n, size_t(4096));
  chol_.assign(n * n, 0.0);
  coarse_rhs_.assign(n, 0.0);
  // Dense A of the coarsest fluid cells (neighbours of a cell appear in index order).
  const int64_t stride[3] = {1, cl.sy, cl.sz};
  for (size_t p = 0; p < n; ++p) {
    chol_[p * n + p] = double(C.diag[size_t(coarse_cells_[p])]);
    for (size_t q = 0; q < p; ++q) {
      const int64_t d = coarse_cells_[p] - coarse_cells_[q];
      for (int a = 0; a < 3; ++a)
        if (d == stride[a])  // q is p's lower neighbour along a: the face at p
          chol_[p * n + q] = -double(C.variable ? C.coef[size_t(a)][size_t(coarse_cells_[p])] : C.off);
    }
  }
  // In-place Cholesky A = L L^T (lower triangle). Every coarse fluid component touches a
  // Dirichlet cell (inherited from the fine level, whose enclosed components are pinned),
  // so A is SPD and every pivot is positive.
  for (size_t p = 0; p < n; ++p) {
    for (size_t q = 0; q <= p; ++q) {
      double s = chol_[p * n + q];
      for (size_t m = 0; m < q; ++m) s -= chol_[p * n + m] * chol_[q * n + m];
      if (p == q) {
        BUBBLES_CHECK_GT(s, 0.0);
        chol_[p * n + p] = std::sqrt(s);
      } else {
        chol_[p * n + q] = s / chol_[q * n + q];
      }
    }
  }
}

void MultigridPreconditioner::solve_coarsest() {
  PoissonLevel& C = levels_.back();
  const size_t n = coarse_cells_.size();
  std::fill(C.x.begin(), C.x.end(), 0.0f);
  if (n == 0) return;
  std::vector<double>& y = coarse_rhs_;
  for (size_t p = 0; p < n; ++p) {  // L y = b
    double s = double(C.b[size_t(coarse_cells_[p])]);
    for (size_t q = 0; q < p; ++q) s -= chol_[p * n + q] * y[q];
    y[p] = s / chol_[p * n + p];
  }
  for (size_t p = n; p-- > 0;) {  // L^T x = y
    double s = y[p];
    for (size_t q = p + 1; q < n; ++q) s -= chol_[q * n + p] * y[q];
    y[p] = s / chol_[p * n + p];
  }
  for (size_t p = 0; p < n; ++p) C.x[size_t(coarse_cells_[p])] = float(y[p]);
}

void MultigridPreconditioner::vcycle(size_t l) {
  if (l + 1 == levels_.size()) {
    solve_coarsest();
    return;
  }
  PoissonLevel& L = levels_[l];
  // Pre-smoothing: (red, black)^nu from x = 0.
  auto red = [&](int64_t r) { gs_row(L, 0, r); };
  auto black = [&](int64_t r) { gs_row(L, 1, r); };
  colour_pair(L.layout, [&](int64_t r) { gs_first_red_row(L, r); }, black);
  for (int s = 1; s < settings_.sweeps; ++s) colour_pair(L.layout, red, black);
  residual(L);
  restrict_residual(L, levels_[l + 1]);
  vcycle(l + 1);
  prolong_add(L, levels_[l + 1]);
  // Post-smoothing: (black, red)^nu, the adjoint order, so the cycle is symmetric.
  for (int s = 0; s < settings_.sweeps; ++s) colour_pair(L.layout, black, red);
}

void MultigridPreconditioner::stage_smooth(int l, int colour) {
  PoissonLevel& L = levels_[size_t(l)];
  if (colour == 2) for_rows(L.layout, [&](int64_t r) { gs_first_red_row(L, r); });
  else for_rows(L.layout, [&](int64_t r) { gs_row(L, colour, r); });
}
void MultigridPreconditioner::stage_residual(int l) { residual(levels_[size_t(l)]); }
void MultigridPreconditioner::stage_restrict(int l) { restrict_residual(levels_[size_t(l)], levels_[size_t(l) + 1]); }
void MultigridPreconditioner::stage_prolong(int l) { prolong_add(levels_[size_t(l)], levels_[size_t(l) + 1]); }
void MultigridPreconditioner::stage_solve_coarsest() { solve_coarsest(); }

template <class T>
static void copy_rhs(PoissonLevel& F, const T* r) {
  const PaddedLayout& lay = F.layout;
  float* b = F.b.data();
  for_rows(lay, [&](int64_t row) {
    const int64_t base = lay.row_start(row);
    for (int i = 0; i < lay.res.x; ++i) b[base + i] = float(r[base + i]);
  });
}

const float* MultigridPreconditioner::apply(const double* r) {
  copy_rhs(levels_.front(), r);
  vcycle(0);
  return levels_.front().x.data();
}

const float* MultigridPreconditioner::apply(const float* r) {
  copy_rhs(levels_.front(), r);
  vcycle(0);
  return levels_.front().x.data();
}

}  // namespace bubbles
