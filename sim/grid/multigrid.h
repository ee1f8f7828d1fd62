#pragma once
/// Geometric multigrid V-cycle used as the preconditioner of the pressure CG
/// (McAdams, Sifakis & Teran 2010, "A parallel multigrid Poisson solver for fluids
/// simulation on large grids"). The fine operator is the 7-point Poisson matrix of the
/// free-surface projection (ghost-fluid diagonal, pressure_projection.h); coarse levels
/// are re-discretised from coarsened cell types, with Dirichlet and Neumann conditions on
/// every level. Smoothing is red-black Gauss-Seidel with a fixed number of sweeps, black-
/// red after the coarse correction, and the coarsest level is solved exactly, so M^{-1}
/// is one fixed symmetric positive definite operator, as preconditioned CG requires.
/// Transfers: cell-centred trilinear prolongation P, restriction R = P^T / 2^d. Our one
/// addition: the weight P gives to a coarse Neumann (solid) cell is handed to the parent
/// instead (constant extension into solids, not 0), and R applies the transpose. On the
/// half-full test tank this cut the iterations to 1e-5 from 10/13/16 to 7/8/9 at
/// 32^3/64^3/128^3 (docs/performance.md).
///
/// Index space: all arrays here are "padded" cell arrays, one ghost layer on every side
/// (see PaddedLayout). Ghost cells and every non-fluid cell hold 0 in x, b and diag.
#include <array>
#include <cstdint>
#include <vector>
#include "sim/core/parallel.h"
#include "sim/core/vec.h"

namespace bubbles {

/// Cell-centred array layout with one ghost layer per side, x fastest. Interior cell
/// (i,j,k), 0 <= i < res.x, lives at index(i,j,k); i = -1 and i = res.x are ghosts.
struct PaddedLayout {
  Vec3i res{};       ///< interior cells per axis
  int64_t sy = 0;    ///< stride of j (elements)
  int64_t sz = 0;    ///< stride of k (elements)
  int64_t count = 0; ///< total elements, ghosts included

  PaddedLayout() = default;
  explicit PaddedLayout(Vec3i r)
      : res(r), sy(int64_t(r.x) + 2), sz((int64_t(r.x) + 2) * (int64_t(r.y) + 2)),
        count((int64_t(r.x) + 2) * (int64_t(r.y) + 2) * (int64_t(r.z) + 2)) {}
  /// Element index of cell (i,j,k); valid for -1 <= i <= res.x (and likewise j, k).
  int64_t index(int i, int j, int k) const { return int64_t(i + 1) + sy * (j + 1) + sz * (k + 1); }
  /// Number of interior x-rows (res.y * res.z); row r is (j = r % res.y, k = r / res.y).
  int64_t rows() const { return int64_t(res.y) * res.z; }
  /// Index of the first interior cell of row r.
  int64_t row_start(int64_t r) const { return index(0, int(r % res.y), int(r / res.y)); }
  /// Number of interior cells.
  int64_t cells() const { return res.volume(); }
};

/// Calls f(r) for every x-row r in [0, rows) of a ny x nz row grid, in parallel (rows of
/// 4 or more per task through parallel_for_3d). f must write only row r's outputs.
template <class F>
void for_rows(int ny, int nz, F&& f) {
  parallel_for_3d(Vec3i(1, ny, nz), [&](int, int j, int k) { f(int64_t(j) + int64_t(ny) * k); });
}
/// for_rows over the interior rows of a padded layout (row r = (r % res.y, r / res.y)).
template <class F>
void for_rows(const PaddedLayout& l, F&& f) {
  for_rows(l.res.y, l.res.z, f);
}

/// Deterministic sum over interior rows: f(row) returns the row's partial (double);
/// partials are stored per row and added in row order, so the result does not depend
/// on the thread count or scheduling.
template <class F>
double row_sum(const PaddedLayout& l, std::vector<double>& scratch, F&& f) {
  scratch.resize(size_t(l.rows()));
  for_rows(l, [&](int64_t r) { scratch[size_t(r)] = f(r); });
  double s = 0;
  for (double v : scratch) s += v;
  return s;
}

/// Deterministic max over interior rows (same scheme as row_sum; values must be >= 0).
/// A NaN row partial makes the result NaN.
template <class F>
double row_max(const PaddedLayout& l, std::vector<double>& scratch, F&& f) {
  scratch.resize(size_t(l.rows()));
  for_rows(l, [&](int64_t r) { scratch[size_t(r)] = f(r); });
  double m = 0;
  for (double v : scratch) {
    if (v != v) return v;
    m = v > m ? v : m;
  }
  return m;
}

/// Role of a cell in a Poisson level.
enum class PoissonCell : uint8_t {
  Fluid = 0,      ///< unknown
  Dirichlet = 1,  ///< known value 0 (air, open outside, pinned gauge cell)
  Neumann = 2     ///< no flux through its faces (solid, closed wall, padding)
};

/// One level: (A x)_c = diag_c x_c - off * sum_{6 neighbours n} x_n on fluid cells, with
/// x = 0 on every non-fluid cell, so Dirichlet neighbours only add to diag and Neumann
/// neighbours add nothing. Dimensionless (the fine level is dx^2 times the Laplacian).
/// With variable coefficients (div(beta grad p), the two-phase projection) the constant
/// `off` is replaced per face: (A x)_c = diag_c x_c - sum_faces coef_f x_n.
struct PoissonLevel {
  PaddedLayout layout;
  float off = 1.0f;                ///< off-diagonal magnitude: 4^-level (Galerkin scaling)
  bool variable = false;           ///< per-face coefficients in `coef` instead of `off`
  /// Variable coefficients only: coef[a][c] >= 0 is the off-diagonal magnitude of the face
  /// between padded cells c - stride_a and c (stride 1, sy, sz). Faces next to Neumann
  /// cells may hold anything (never read); faces to Dirichlet cells hold the face's
  /// conductance (used when coarsening; the Dirichlet weight itself is in diag).
  std::array<std::vector<float>, 3> coef;
  std::array<float, 3> axis_coef{1.0f, 1.0f, 1.0f};  ///< (dx / H_a)^2 per axis on this level
  std::array<bool, 3> coarsened{}; ///< axes halved when going from this level to the next
  std::vector<uint8_t> type;       ///< PoissonCell per element
  std::vector<float> diag;         ///< diagonal; 0 on non-fluid cells
  std::vector<float> x, b, res;    ///< solution, right-hand side, residual scratch
  /// Per fluid cell: summed trilinear weight of the Neumann cells of the next coarser
  /// level in its interpolation stencil, given to its parent instead (constant extension
  /// into solids rather than 0); restriction applies the transpose.
  std::vector<float> fold;
};

/// V-cycle settings. Same sweep count before and after the coarse correction keeps the
/// cycle symmetric.
struct MultigridSettings {
  int sweeps = 2;            ///< red-black Gauss-Seidel iterations before and after
  int coarsest_max_dim = 4;  ///< coarsen while some axis has more cells than this
};

/// The preconditioner z = M^{-1} r of the pressure CG.
class MultigridPreconditioner {
 public:
  /// Sizes the hierarchy for a fine grid of `res` cells; reallocates only on change.
  /// `open` marks open walls (-x,+x,-y,+y,-z,+z): Dirichlet 0 outside them on every level.
  /// `variable`: per-face coefficients (PoissonLevel::coef) on every level.
  void resize(Vec3i res, const std::array<bool, 6>& open, const MultigridSettings& s = {}, bool variable = false);
  /// The fine level: the caller fills `type` and `diag` (ghosts: Dirichlet outside open
  /// walls, Neumann otherwise), and `coef` when variable, then calls build().
  PoissonLevel& fine() { return levels_.front(); }
  const PoissonLevel& fine() const { return levels_.front(); }
  /// Derives the coarse levels from the fine types (a coarse cell is Dirichlet if any
  /// child is, else fluid if any child is, else Neumann, as McAdams et al. 2010) and
  /// factors the coarsest level (dense Cholesky). Variable coefficients coarsen as the
  /// mean of the fine faces covering each coarse face, times 1/4 (the same Galerkin
  /// scaling as `off`); a Dirichlet ghost outside an open wall weighs twice its face.
  void build();
  /// z = M^{-1} r: one V-cycle from a zero guess. r is a padded fine array, 0 outside
  /// fluid; returns the fine-level solution (padded, float, 0 outside fluid), valid
  /// until the next call.
  const float* apply(const double* r);
  /// Same for a float right-hand side (tests use it to check symmetry).
  const float* apply(const float* r);

  int level_count() const { return int(levels_.size()); }
  const PoissonLevel& level(int l) const { return levels_[size_t(l)]; }
  /// Bytes the last apply() moved under the traffic model of docs/performance.md.
  double bytes_per_apply() const { return bytes_per_apply_; }

  /// V-cycle stages on level l, on the level's own arrays (device parity tests,
  /// tests/vulkan/pressure): one red-black colour pass (0 red, 1 black, 2 the first red
  /// pass from x = 0), res = b - A x, coarse b = R res (l -> l+1), x_l += P x_{l+1}, and
  /// the exact coarsest solve of the coarsest b into its x.
  void stage_smooth(int l, int colour);
  void stage_residual(int l);
  void stage_restrict(int l);
  void stage_prolong(int l);
  void stage_solve_coarsest();
  /// Level l for writing (tests set x and b before a stage).
  PoissonLevel& level_mut(int l) { return levels_[size_t(l)]; }

 private:
  void vcycle(size_t l);
  void build_coarse_level(size_t l);
  void build_coarse_coefficients(size_t l);
  void build_fold(size_t l);
  void factor_coarsest();
  void solve_coarsest();

  std::vector<PoissonLevel> levels_;
  std::array<bool, 6> open_{};
  MultigridSettings settings_;
  std::vector<int64_t> coarse_cells_;  ///< padded indices of the coarsest fluid cells
  std::vector<double> chol_;           ///< lower Cholesky factor, row-major n x n
  std::vector<double> coarse_rhs_;
  double level_bytes_ = 0;      ///< traffic of the level passes (set by resize)
  double bytes_per_apply_ = 0;
};

}  // namespace bubbles
