#include "sim/grid/pressure_projection.h"

#include <cmath>
#include <limits>
#include <string>
#include "sim/core/error.h"
#include "sim/core/parallel.h"
#include "sim/grid/curvature.h"
#include "sim/grid/two_phase.h"

namespace bubbles {
namespace {

/// What a padded cell is to the projection.
enum CellKind : uint8_t {
  kWater = 0,   ///< unknown pressure
  kAir = 1,     ///< p = 0 at the ghost-fluid interface
  kSolid = 2,   ///< obstacle cell, or outside a closed wall: faces blocked
  kPinned = 3,  ///< water cell holding the gauge p = 0 of a region without air
  kOpen = 4     ///< outside an open wall: p = 0 on the wall plane
};

/// Multigrid role of each kind: only water is an unknown.
inline uint8_t poisson_role(uint8_t kind) {
  return kind == kWater ? uint8_t(PoissonCell::Fluid)
                        : (kind == kSolid ? uint8_t(PoissonCell::Neumann) : uint8_t(PoissonCell::Dirichlet));
}

/// Ghost-fluid weight 1/theta of the face between water cell value phi_w and a non-water
/// neighbour of kind k with level set phi_n (0 for a blocked face).
inline float face_weight(uint8_t k, float phi_w, float phi_n) {
  switch (k) {
    case kWater: return 1.0f;
    case kAir: return 1.0f / ghost_fluid_theta(phi_w, phi_n);
    case kOpen: return 1.0f / kOpenWallTheta;
    case kPinned: return 1.0f;  // a water cell whose pressure is the gauge 0: theta = 1
    default: return 0.0f;
  }
}

/// Net outflow (m/s) of cell (i,j,k): the sum over its faces of the outward velocity.
inline double net_outflow(const MacVelocity& u, int i, int j, int k) {
  return double(u[0](i + 1, j, k)) - u[0](i, j, k) + double(u[1](i, j + 1, k)) - u[1](i, j, k) +
         double(u[2](i, j, k + 1)) - u[2](i, j, k);
}

/// Calls f(a, i, j, k, c0, c1) for every face (i,j,k) of every axis a, in parallel over
/// rows of faces: c0 and c1 are the padded indices of the cells below and above it
/// along a (ghost cells at the domain border).
template <class F>
void for_each_face(const GridDesc& g, const PaddedLayout& l, F&& f) {
  const int64_t stride[3] = {1, l.sy, l.sz};
  for (int a = 0; a < 3; ++a) {
    const Vec3i fr = g.face_res(a);
    for_rows(fr.y, fr.z, [&](int64_t r) {
      const int j = int(r % fr.y), k = int(r / fr.y);
      for (int i = 0; i < fr.x; ++i) {
        const int64_t c1 = l.index(i, j, k);
        f(a, i, j, k, c1 - stride[a], c1);
      }
    });
  }
}

/// Calls f(c, i, j, k) for every interior unknown (kWater) cell of a padded layout, in
/// parallel over rows; every other interior cell gets diag = 0 and b = 0.
template <class F>
void for_each_unknown(const PaddedLayout& l, const std::vector<uint8_t>& kind, float* diag, double* b, F&& f) {
  for_rows(l, [&](int64_t r) {
    const int j = int(r % l.res.y), k = int(r / l.res.y);
    const int64_t base = l.row_start(r);
    for (int i = 0; i < l.res.x; ++i) {
      const int64_t c = base + i;
      if (kind[size_t(c)] != kWater) {
        diag[c] = 0.0f;
        b[c] = 0.0;
        continue;
      }
      f(c, i, j, k);
    }
  });
}

// Traffic model (bytes per interior cell and pass, docs/performance.md): every array a
// kernel reads or writes counted once; flags 1 B, float 4 B, double 8 B.
constexpr double kSetupBytesPerCell =
    6 +   // classify: phi, solid -> kind
    3 +   // zero blocked faces: kind per axis
    2 +   // multigrid roles: kind -> type
    29 +  // assemble: kind, phi, u (3 axes) -> diag, b
    4 +   // flood fill of regions without air: reached flags, kind
    8 +   // ||b||_inf
    9 +   // multigrid build: fine type, diag -> fold
    38 +  // velocity update: u (r/w, 3 axes), valid, x, kind
    12;   // pressure: x -> p
constexpr double kCgStepBytesPerCell = 20 + 48;      // q = A p with <p,q>; x, r update
constexpr double kCgDirectionBytesPerCell = 12 + 20;  // <z,r>; p = z + beta p
}  // namespace

void PressureProjection::classify(const GridDesc& g, const SolidBoundary& solids, const Array3f& phi, bool slab) {
  const PaddedLayout& l = layout_;
  // Ghost layer: open walls are air at the wall plane, closed walls block (a slab's z
  // walls always block so the 2D problem stays 2D).
  for (int k = -1; k <= l.res.z; ++k)
    for (int j = -1; j <= l.res.y; ++j)
      for (int i = -1; i <= l.res.x; ++i) {
        const int n[3] = {i, j, k};
        for (int a = 0; a < 3; ++a) {
          if (n[a] < 0 || n[a] >= l.res[a]) {
            const bool open = solids.walls[size_t(wall_index(a, n[a] < 0 ? 0 : 1))] == WallType::Open && !(slab && a == 2);
            kind_[size_t(l.index(i, j, k))] = open ? kOpen : kSolid;
            break;
          }
        }
      }
  const bool has_solid = solids.solid.count() != 0;
  if (has_solid) BUBBLES_CHECK(solids.solid.size() == g.res);
  // Two-phase: air is solved too, so every open cell is an unknown.
  const bool all = two_phase_;
  for_rows(l, [&](int64_t r) {
    const int j = int(r % l.res.y), k = int(r / l.res.y);
    const int64_t base = l.row_start(r);
    for (int i = 0; i < l.res.x; ++i) {
      const bool solid = has_solid && solids.solid(i, j, k) != 0;
      kind_[size_t(base + i)] = solid ? kSolid : ((all || phi(i, j, k) < 0.0f) ? kWater : kAir);
    }
  });
  // Multigrid roles of every padded cell, ghosts included (pinning later edits them).
  uint8_t* role = mg_.fine().type.data();
  for (int64_t c = 0; c < l.count; ++c) role[c] = poisson_role(kind_[size_t(c)]);
}

double PressureProjection::jump(float phi0, float phi1, float kappa0, float kappa1) const {
  if (sigma_scale_ == 0 || (phi0 < 0.0f) == (phi1 < 0.0f)) return 0.0;
  const float t = phi0 / (phi0 - phi1);  // crossing, in cell widths from cell 0
  const double kappa = double(kappa0) + double(t) * (double(kappa1) - double(kappa0));
  // p_water - p_air = sigma kappa: water -> air drops by sigma kappa, air -> water gains it.
  return (phi0 < 0.0f ? -1.0 : 1.0) * sigma_scale_ * kappa;
}

double PressureProjection::surface_value(float phi_w, float phi_a, float kappa_w, float kappa_a) const {
  if (sigma_scale_ == 0) return 0.0;
  const float t = ghost_fluid_theta(phi_w, phi_a);
  return sigma_scale_ * (double(kappa_w) + double(t) * (double(kappa_a) - double(kappa_w)));
}

void PressureProjection::zero_blocked_faces(const GridDesc& g, MacVelocity& u) {
  // Blocked faces carry the static solid's velocity, 0 (no-through flow).
  for_each_face(g, layout_, [&](int a, int i, int j, int k, int64_t c0, int64_t c1) {
    if (kind_[size_t(c0)] == kSolid || kind_[size_t(c1)] == kSolid) u[a](i, j, k) = 0.0f;
  });
}

void PressureProjection::assemble_two_phase(const GridDesc& g, const Array3f& phi, MacVelocity& u) {
  const PaddedLayout& l = layout_;
  const int64_t stride[3] = {1, l.sy, l.sz};
  zero_blocked_faces(g, u);
  PoissonLevel& F = mg_.fine();
  const PhaseProperties m{rho_water_, rho_air_, 0.0f, 0.0f};
  // Face coefficients w_f of eq. (P3) on every face of the padded grid that has an
  // interior cell on one side: 0 next to a solid, the face's own conductance (one cell's
  // density) towards an open ghost.
  for_each_face(g, l, [&](int a, int i, int j, int k, int64_t c0, int64_t c1) {
    const uint8_t k0 = kind_[size_t(c0)], k1 = kind_[size_t(c1)];
    float w = 0.0f;
    if (k0 != kSolid && k1 != kSolid) {
      const Vec3i o = axis_offset(a);
      const bool in0 = k0 != kOpen, in1 = k1 != kOpen;  // interior cells
      const float p0 = in0 ? phi(i - o.x, j - o.y, k - o.z) : phi(i, j, k);
      const float p1 = in1 ? phi(i, j, k) : p0;
      w = rho_water_ / face_density(p0, p1, m);
    }
    F.coef[size_t(a)][size_t(c1)] = w;
  });
  // Eq. (P3): diagonal, right side with the jumps.
  float* diag = F.diag.data();
  double* b = r_.data();
  const float* cf[3] = {F.coef[0].data(), F.coef[1].data(), F.coef[2].data()};
  const bool st = sigma_scale_ != 0;
  for_each_unknown(l, kind_, diag, b, [&](int64_t c, int i, int j, int k) {
    const int idx[3] = {i, j, k};
    float d = 0.0f, e = 0.0f;
    double jumps = 0.0;
    for (int a = 0; a < 3; ++a)
      for (int side = 0; side < 2; ++side) {
        const int64_t nb = c + (side ? stride[a] : -stride[a]);
        const uint8_t kn = kind_[size_t(nb)];
        if (kn == kSolid) continue;
        const float w = cf[a][side ? nb : c];
        if (kn == kOpen) {
          d += w / kOpenWallTheta;
          e += w * (1.0f / kOpenWallTheta - 1.0f);
          continue;
        }
        d += w;
        if (st) {
          int q[3] = {idx[0], idx[1], idx[2]};
          q[a] += side ? 1 : -1;
          jumps += double(w) * jump(phi(i, j, k), phi(q[0], q[1], q[2]), kappa_(i, j, k), kappa_(q[0], q[1], q[2]));
        }
      }
    diag[c] = d;
    excess_[size_t(c)] = e;
    b[c] = -net_outflow(u, i, j, k) - jumps;
  });
}

void PressureProjection::assemble(const GridDesc& g, const Array3f& phi, MacVelocity& u) {
  const PaddedLayout& l = layout_;
  const int64_t stride[3] = {1, l.sy, l.sz};
  zero_blocked_faces(g, u);
  // Eq. (P1): diagonal sum of face weights, right side minus the net outflow (m/s).
  PoissonLevel& F = mg_.fine();
  float* diag = F.diag.data();
  double* b = r_.data();
  for_each_unknown(l, kind_, diag, b, [&](int64_t c, int i, int j, int k) {
    const float phi_c = phi(i, j, k);
    const int idx[3] = {i, j, k};
    float d = 0.0f;
    double dirichlet = 0.0;  // sum of w x_I over air faces (surface tension)
    for (int a = 0; a < 3; ++a)
      for (int side = 0; side < 2; ++side) {
        const int64_t nb = c + (side ? stride[a] : -stride[a]);
        const uint8_t kn = kind_[size_t(nb)];
        float phi_n = 0.0f;
        int q[3] = {idx[0], idx[1], idx[2]};
        if (kn == kAir) {
          q[a] += side ? 1 : -1;
          phi_n = phi(q[0], q[1], q[2]);
        }
        const float w = face_weight(kn, phi_c, phi_n);
        d += w;
        if (kn == kAir && sigma_scale_ != 0)
          dirichlet += double(w) * surface_value(phi_c, phi_n, kappa_(i, j, k), kappa_(q[0], q[1], q[2]));
      }
    diag[c] = d;
    b[c] = -net_outflow(u, i, j, k) + dirichlet;
  });
}

void PressureProjection::pin_enclosed_regions() {
  // Flood fill from water cells that touch air or an open wall; water left unreached
  // forms regions whose system is singular (pure Neumann). Serial: O(cells), a few % of
  // one projection.
  const PaddedLayout& l = layout_;
  const int64_t nbr[6] = {-1, 1, -l.sy, l.sy, -l.sz, l.sz};
  reached_.assign(size_t(l.count), 0);
  queue_.clear();
  for (int64_t r = 0; r < l.rows(); ++r) {
    const int64_t base = l.row_start(r);
    for (int i = 0; i < l.res.x; ++i) {
      const int64_t c = base + i;
      if (kind_[size_t(c)] != kWater) continue;
      for (int64_t o : nbr) {
        const uint8_t kn = kind_[size_t(c + o)];
        if (kn == kAir || kn == kOpen) {
          reached_[size_t(c)] = 1;
          queue_.push_back(c);
          break;
        }
      }
    }
  }
  auto flood = [&](size_t head) {
    for (; head < queue_.size(); ++head) {
      const int64_t c = queue_[head];
      for (int64_t o : nbr) {
        const int64_t n = c + o;
        if (kind_[size_t(n)] == kWater && !reached_[size_t(n)]) {
          reached_[size_t(n)] = 1;
          queue_.push_back(n);
        }
      }
    }
  };
  flood(0);
  PoissonLevel& F = mg_.fine();
  enclosed_.clear();
  for (int64_t r = 0; r < l.rows(); ++r) {
    const int64_t base = l.row_start(r);
    for (int i = 0; i < l.res.x; ++i) {
      const int64_t seed = base + i;
      if (kind_[size_t(seed)] != kWater || reached_[size_t(seed)]) continue;
      const size_t first = queue_.size();
      reached_[size_t(seed)] = 1;
      queue_.push_back(seed);
      flood(first);
      // Compatibility: sum of the right side over a closed region must vanish (the
      // columns of its matrix sum to zero); remove the mean, then fix the gauge at the
      // seed. With sum b = 0 the seed's equation holds once all others do.
      double sum = 0;
      for (size_t q = first; q < queue_.size(); ++q) sum += r_[size_t(queue_[q])];
      const double mean = sum / double(queue_.size() - first);
      for (size_t q = first; q < queue_.size(); ++q) r_[size_t(queue_[q])] -= mean;
      kind_[size_t(seed)] = kPinned;
      F.type[size_t(seed)] = uint8_t(PoissonCell::Dirichlet);
      F.diag[size_t(seed)] = 0.0f;
      r_[size_t(seed)] = 0.0;
      enclosed_.push_back({first, queue_.size()});
    }
  }
}

double PressureProjection::pinned_residual() const {
  // The pinned cell's equation is not in the system; with a compatible right side its
  // residual is minus the sum of the region's other residuals (the region's columns sum
  // to zero), so it is checked like every other cell's.
  double m = 0;
  for (const auto& [first, end] : enclosed_) {
    double sum = 0;
    for (size_t q = first + 1; q < end; ++q) sum += r_[size_t(queue_[q])];
    m = std::max(m, std::abs(sum));
  }
  return m;
}

void PressureProjection::update_velocity(const GridDesc& g, const Array3f& phi, MacVelocity& u) {
  // Eq. (P2): u -= dt/rho grad p, with the ghost-fluid theta on faces to air.
  const double* x = x_.data();
  for_each_face(g, layout_, [&](int a, int i, int j, int k, int64_t c0, int64_t c1) {
    const Vec3i o = axis_offset(a);
    Array3f& ua = u[a];
    const uint8_t k0 = kind_[size_t(c0)], k1 = kind_[size_t(c1)];
    uint8_t set = 0;
    if (k0 == kSolid || k1 == kSolid) {
      set = 0;  // blocked: already 0
    } else if (k0 == kWater && k1 == kWater) {
      ua(i, j, k) -= float(x[c1] - x[c0]);
      set = 1;
    } else if (k0 == kWater) {
      const float phi_w = phi(i - o.x, j - o.y, k - o.z);
      const float phi_n = k1 == kAir ? phi(i, j, k) : 0.0f;
      const float w = face_weight(k1, phi_w, phi_n);
      const double xi = (k1 == kAir && sigma_scale_ != 0)
                            ? surface_value(phi_w, phi_n, kappa_(i - o.x, j - o.y, k - o.z), kappa_(i, j, k))
                            : 0.0;
      ua(i, j, k) -= float((xi - x[c0]) * w);
      set = 1;
    } else if (k1 == kWater) {
      const float phi_w = phi(i, j, k);
      const float phi_n = k0 == kAir ? phi(i - o.x, j - o.y, k - o.z) : 0.0f;
      const float w = face_weight(k0, phi_w, phi_n);
      const double xi = (k0 == kAir && sigma_scale_ != 0)
                            ? surface_value(phi_w, phi_n, kappa_(i, j, k), kappa_(i - o.x, j - o.y, k - o.z))
                            : 0.0;
      ua(i, j, k) -= float((x[c1] - xi) * w);
      set = 1;
    }
    face_valid_[size_t(a)](i, j, k) = set;
  });
}

void PressureProjection::update_velocity_two_phase(const GridDesc& g, const Array3f& phi, MacVelocity& u) {
  // Eq. (P3) update: u -= w_f (x_n - x_c - J) on every face between open cells; the open
  // ghost holds p = 0 on the wall plane (weight w / theta_open).
  const double* x = x_.data();
  const bool st = sigma_scale_ != 0;
  for_each_face(g, layout_, [&](int a, int i, int j, int k, int64_t c0, int64_t c1) {
    const uint8_t k0 = kind_[size_t(c0)], k1 = kind_[size_t(c1)];
    Array3u8& valid = face_valid_[size_t(a)];
    if (k0 == kSolid || k1 == kSolid) {
      valid(i, j, k) = 0;
      return;
    }
    const double w = mg_.fine().coef[size_t(a)][size_t(c1)];
    double dx = 0.0;  // x_1 - x_0 - J_{0->1}
    if (k0 == kOpen) {
      dx = x[c1] / kOpenWallTheta;
    } else if (k1 == kOpen) {
      dx = -x[c0] / kOpenWallTheta;
    } else {
      dx = x[c1] - x[c0];
      if (st) {
        const Vec3i o = axis_offset(a);
        dx -= jump(phi(i - o.x, j - o.y, k - o.z), phi(i, j, k), kappa_(i - o.x, j - o.y, k - o.z), kappa_(i, j, k));
      }
    }
    u[a](i, j, k) -= float(w * dx);
    valid(i, j, k) = 1;
  });
}

ProjectionResult PressureProjection::project(const GridDesc& g, const SolidBoundary& solids, const Array3f& phi,
                                             float dt, MacVelocity& u, const ProjectionSettings& s) {
  BUBBLES_CHECK_GT(dt, 0.0f);
  BUBBLES_CHECK_GT(s.density, 0.0f);
  BUBBLES_CHECK(phi.size() == g.res);
  for (int a = 0; a < 3; ++a) BUBBLES_CHECK(u[a].size() == g.face_res(a));
  const bool slab = g.res.z == 1;

  // Storage (reallocated only when the resolution changes).
  if (layout_.res != g.res) {
    layout_ = PaddedLayout(g.res);
    const size_t n = size_t(layout_.count);
    kind_.assign(n, kSolid);
    x_.assign(n, 0.0);
    r_.assign(n, 0.0);
    p_.assign(n, 0.0);
    q_.assign(n, 0.0);
    pressure_.resize(g.res, 0.0f);
    excess_.assign(n, 0.0f);
    for (int a = 0; a < 3; ++a) face_valid_[size_t(a)].resize(g.face_res(a), 0);
  }
  std::array<bool, 6> open{};
  for (int w = 0; w < 6; ++w) open[size_t(w)] = solids.walls[size_t(w)] == WallType::Open && !(slab && w >= 4);
  two_phase_ = s.two_phase;
  rho_water_ = s.density;
  rho_air_ = s.air_density;
  if (two_phase_) BUBBLES_CHECK_GT(s.air_density, 0.0f);
  mg_.resize(g.res, open, mg_settings_, two_phase_);
  sigma_scale_ = s.surface_tension > 0 ? double(s.surface_tension) * dt / (double(s.density) * g.dx) : 0.0;
  if (sigma_scale_ != 0) level_set_curvature(g, phi, kappa_);

  const PaddedLayout& l = layout_;
  const double cells = double(l.cells());
  classify(g, solids, phi, slab);
  if (two_phase_) assemble_two_phase(g, phi, u);
  else assemble(g, phi, u);
  pin_enclosed_regions();
  mg_.build();
  // x and p need no clearing: their ghosts are never written, the first iteration sets
  // x = alpha p and p = z on every interior cell.
  // Two-phase: the face coefficients are written once, read by the update and by every
  // CG matrix product (3 floats per cell).
  const double coef_bytes = two_phase_ ? 12.0 * cells : 0.0;
  bytes_ = kSetupBytesPerCell * cells + 2.0 * coef_bytes;

  const int nx = l.res.x;
  const int64_t sy = l.sy, sz = l.sz;
  double* x = x_.data();
  double* r = r_.data();
  double* p = p_.data();
  double* q = q_.data();
  const float* diag = mg_.fine().diag.data();
  const float* cx = mg_.fine().coef[0].data();  // two-phase face coefficients
  const float* cy = mg_.fine().coef[1].data();
  const float* cz = mg_.fine().coef[2].data();

  ProjectionResult result;
  const double bmax = row_max(l, rows_, [&](int64_t row) {
    const int64_t base = l.row_start(row);
    double m = 0, sum = 0;
    for (int i = 0; i < nx; ++i) {
      m = std::max(m, std::abs(r[base + i]));
      sum += r[base + i];  // NaN or inf anywhere in the row shows up here
    }
    return std::isfinite(sum) ? m : std::numeric_limits<double>::quiet_NaN();
  });
  bytes_ += 8.0 * cells;
  if (!std::isfinite(bmax)) throw NumericalError("pressure projection: non-finite velocity divergence");

  // Preconditioned CG (Saad 2003, Alg. 9.1) with M^{-1} the multigrid V-cycle.
  double rz = 0;
  if (bmax > 0) {
    const double target = double(s.tolerance) * bmax;
    double rmax = bmax;
    const float* z = mg_.apply(r);
    rz = row_sum(l, rows_, [&](int64_t row) {
      const int64_t base = l.row_start(row);
      double acc = 0;
      for (int i = 0; i < nx; ++i) {
        p[base + i] = z[base + i];
        acc += double(z[base + i]) * r[base + i];
      }
      return acc;
    });
    bytes_ += mg_.bytes_per_apply() + 20.0 * cells;
    int it = 0;
    bool x_set = false;  // x holds the previous solve until the first update
    while (it < s.max_iterations) {
      ++it;
      // q = A p and <p, q>.
      const double pq = row_sum(l, rows_, [&](int64_t row) {
        const int64_t base = l.row_start(row);
        double acc = 0;
        if (two_phase_) {
          // In difference form, sum_f w_f (p_c - p_n) + excess_c p_c: the float diagonal
          // (the sum of up to six coefficients spanning 1..1000) is off by ~1e-7 of
          // itself, which times the large hydrostatic pressure level breaks the balance
          // of a fluid at rest; differences keep each row summing to its Dirichlet part.
          const float* ex = excess_.data();
          for (int i = 0; i < nx; ++i) {
            const int64_t c = base + i;
            const double pc = p[c];
            const double s6 = double(cx[c]) * (pc - p[c - 1]) + double(cx[c + 1]) * (pc - p[c + 1]) +
                              double(cy[c]) * (pc - p[c - sy]) + double(cy[c + sy]) * (pc - p[c + sy]) +
                              double(cz[c]) * (pc - p[c - sz]) + double(cz[c + sz]) * (pc - p[c + sz]);
            const double qc = diag[c] != 0.0f ? s6 + double(ex[c]) * pc : 0.0;
            q[c] = qc;
            acc += p[c] * qc;
          }
          return acc;
        }
        for (int i = 0; i < nx; ++i) {
          const int64_t c = base + i;
          const double s6 = p[c - 1] + p[c + 1] + p[c - sy] + p[c + sy] + p[c - sz] + p[c + sz];
          const double qc = diag[c] != 0.0f ? double(diag[c]) * p[c] - s6 : 0.0;
          q[c] = qc;
          acc += p[c] * qc;
        }
        return acc;
      });
      if (!std::isfinite(pq) || !std::isfinite(rz))
        throw NumericalError("pressure projection: non-finite value in the CG iteration " + std::to_string(it));
      if (pq <= 0) break;  // exact convergence (or breakdown): nothing left to reduce
      const double alpha = rz / pq;
      // x += alpha p, r -= alpha q, and ||r||_inf.
      rmax = row_max(l, rows_, [&](int64_t row) {
        const int64_t base = l.row_start(row);
        double m = 0;
        for (int i = 0; i < nx; ++i) {
          const int64_t c = base + i;
          x[c] = (x_set ? x[c] : 0.0) + alpha * p[c];
          r[c] -= alpha * q[c];
          m = std::max(m, std::abs(r[c]));
        }
        return m;
      });
      x_set = true;
      bytes_ += kCgStepBytesPerCell * cells + coef_bytes;
      rmax = std::max(rmax, pinned_residual());
      if (rmax <= target) break;
      z = mg_.apply(r);
      bytes_ += mg_.bytes_per_apply() + kCgDirectionBytesPerCell * cells;
      const double rz_new = row_sum(l, rows_, [&](int64_t row) {
        const int64_t base = l.row_start(row);
        double acc = 0;
        for (int i = 0; i < nx; ++i) acc += double(z[base + i]) * r[base + i];
        return acc;
      });
      const double beta = rz_new / rz;
      rz = rz_new;
      for_rows(l, [&](int64_t row) {
        const int64_t base = l.row_start(row);
        for (int i = 0; i < nx; ++i) p[base + i] = double(z[base + i]) + beta * p[base + i];
      });
    }
    if (!x_set) std::fill(x_.begin(), x_.end(), 0.0);
    result.iterations = it;
    result.residual = rmax / bmax;
    result.converged = rmax <= target;
  } else {
    std::fill(x_.begin(), x_.end(), 0.0);
    result.converged = true;
  }

  if (two_phase_) update_velocity_two_phase(g, phi, u);
  else update_velocity(g, phi, u);
  // Pressure (Pa) = x rho dx / dt.
  const float scale = s.density * g.dx / dt;
  parallel_for_3d(g.res, [&](int i, int j, int k) { pressure_(i, j, k) = float(x[l.index(i, j, k)] * double(scale)); });
  return result;
}

}  // namespace bubbles
