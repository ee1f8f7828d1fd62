#include "sim/vulkan/pressure/device_multigrid.h"

#include <algorithm>

#include "sim/core/error.h"

namespace bubbles::gpu {

DeviceMultigrid::DeviceMultigrid(Context& ctx)
    : ctx_(ctx),
      coarse_type_(ctx, "pressure_mg_coarse_type", 2, sizeof(GpuPoissonTransfer)),
      coarse_diag_(ctx, "pressure_mg_coarse_diag", 2, sizeof(GpuPoissonTransfer)),
      fold_(ctx, "pressure_mg_fold", 3, sizeof(GpuPoissonTransfer)),
      factor_(ctx, "pressure_mg_coarsest_factor", 6, sizeof(GpuCoarsest)),
      solve_(ctx, "pressure_mg_coarsest_solve", 5, sizeof(GpuCoarsest)),
      smooth_(ctx, "pressure_mg_smooth", 3, sizeof(GpuPoissonLevel)),
      residual_(ctx, "pressure_mg_residual", 4, sizeof(GpuPoissonLevel)),
      restrict_(ctx, "pressure_mg_restrict", 4, sizeof(GpuPoissonTransfer)),
      prolong_(ctx, "pressure_mg_prolong", 4, sizeof(GpuPoissonTransfer)) {}

void DeviceMultigrid::resize(Stream& s, Vec3i res, const std::array<bool, 6>& open, const MultigridSettings& m) {
  BUBBLES_CHECK_GT(res.volume(), 0);
  BUBBLES_CHECK_GE(m.sweeps, 1);
  BUBBLES_CHECK_GE(m.coarsest_max_dim, 2);
  open_ = open;
  settings_ = m;
  // Same hierarchy as MultigridPreconditioner::resize.
  std::vector<Vec3i> sizes{res};
  while (std::max({sizes.back().x, sizes.back().y, sizes.back().z}) > m.coarsest_max_dim) {
    const Vec3i f = sizes.back();
    sizes.push_back({f.x > 1 ? (f.x + 1) / 2 : 1, f.y > 1 ? (f.y + 1) / 2 : 1, f.z > 1 ? (f.z + 1) / 2 : 1});
  }
  const bool same = levels_.size() == sizes.size() && levels_.front().layout.res == res;
  if (!same) {
    levels_.clear();
    levels_.resize(sizes.size());
  }
  for (size_t l = 0; l < sizes.size(); ++l) {
    DeviceLevel& L = levels_[l];
    if (!same) {
      L.layout = PaddedLayout(sizes[l]);
      const size_t n = size_t(L.layout.count);
      L.type = Buffer(ctx_, n * 4);
      L.diag = Buffer(ctx_, n * 4);
      L.x = Buffer(ctx_, n * 4);
      L.b = Buffer(ctx_, n * 4);
      s.fill(L.type, uint32_t(BUBBLES_POISSON_NEUMANN));
      s.fill(L.diag, 0u);
      s.fill(L.x, 0u);
      s.fill(L.b, 0u);
      if (l + 1 < sizes.size()) {
        L.res = Buffer(ctx_, n * 4);
        L.fold = Buffer(ctx_, n * 4);
        s.fill(L.res, 0u);
        s.fill(L.fold, 0u);
      }
    }
    if (l == 0) {
      L.off = 1.0f;
      L.axis_coef = {1.0f, 1.0f, 1.0f};
    } else {
      const DeviceLevel& F = levels_[l - 1];
      L.off = F.off * 0.25f;
      for (size_t a = 0; a < 3; ++a) L.axis_coef[a] = F.axis_coef[a] * (F.coarsened[a] ? 0.25f : 1.0f);
    }
    for (int a = 0; a < 3; ++a) L.coarsened[size_t(a)] = l + 1 < sizes.size() && sizes[l][a] > 1;
  }
  const uint32_t cap = uint32_t(levels_.back().layout.cells());
  BUBBLES_CHECK_LE(cap, 4096u);
  if (cap != capacity_) {
    capacity_ = cap;
    cells_ = Buffer(ctx_, size_t(cap) * 4);
    chol_ = Buffer(ctx_, size_t(cap) * cap * 8);
    inv_ = Buffer(ctx_, size_t(cap) * cap * 8);
    count_ = Buffer(ctx_, 4);
    s.fill(count_, 0u);
  }
  // Traffic model of MultigridPreconditioner::resize (constant coefficients) plus the
  // dense coarsest solve at its largest (every coarsest cell fluid).
  const int nu = m.sweeps;
  double bytes = 12.0 * double(levels_[0].layout.cells());
  for (size_t l = 0; l + 1 < levels_.size(); ++l) {
    const double n = double(levels_[l].layout.cells()), nc = double(levels_[l + 1].layout.cells());
    const int colour_sweeps = (2 * nu - 1) + 2 * nu;
    bytes += 12.0 * n + 16.0 * n * colour_sweeps + 16.0 * n + 8.0 * n + 8.0 * nc + 16.0 * n + 4.0 * nc;
  }
  bytes_per_apply_ = bytes + 8.0 * double(cap) * cap + 16.0 * double(cap);
}

GpuPoissonLevel DeviceMultigrid::level_push(int l, int colour) const {
  const DeviceLevel& L = levels_[size_t(l)];
  GpuPoissonLevel p{};
  p.nx = L.layout.res.x;
  p.ny = L.layout.res.y;
  p.nz = L.layout.res.z;
  p.colour = colour;
  p.cx = L.coarsened[0];
  p.cy = L.coarsened[1];
  p.cz = L.coarsened[2];
  p.off = L.off;
  p.ax = L.axis_coef[0];
  p.ay = L.axis_coef[1];
  p.az = L.axis_coef[2];
  for (int w = 0; w < 6; ++w) p.open[w] = open_[size_t(w)];
  return p;
}

GpuPoissonTransfer DeviceMultigrid::transfer_push(int l) const {
  const DeviceLevel& F = levels_[size_t(l)];
  const DeviceLevel& C = levels_[size_t(l + 1)];
  GpuPoissonTransfer t{};
  t.fnx = F.layout.res.x;
  t.fny = F.layout.res.y;
  t.fnz = F.layout.res.z;
  t.cnx = C.layout.res.x;
  t.cny = C.layout.res.y;
  t.cnz = C.layout.res.z;
  t.cx = F.coarsened[0];
  t.cy = F.coarsened[1];
  t.cz = F.coarsened[2];
  t.ax = C.axis_coef[0];
  t.ay = C.axis_coef[1];
  t.az = C.axis_coef[2];
  for (int w = 0; w < 6; ++w) t.open[w] = open_[size_t(w)];
  return t;
}

void DeviceMultigrid::build(Stream& s, Buffer& status) {
  BUBBLES_CHECK(!levels_.empty());
  for (size_t l = 1; l < levels_.size(); ++l) {
    const GpuPoissonTransfer t = transfer_push(int(l - 1));
    DeviceLevel& F = levels_[l - 1];
    DeviceLevel& C = levels_[l];
    const Vec3i cr = C.layout.res, fr = F.layout.res;
    auto gp = groups_3d(cr.x + 2, cr.y + 2, cr.z + 2);
    s.dispatch(coarse_type_, {&F.type, &C.type}, t, gp[0], gp[1], gp[2]);
    auto gc = groups_3d(cr.x, cr.y, cr.z);
    s.dispatch(coarse_diag_, {&C.type, &C.diag}, t, gc[0], gc[1], gc[2]);
    auto gf = groups_3d(fr.x, fr.y, fr.z);
    s.dispatch(fold_, {&F.diag, &C.type, &F.fold}, t, gf[0], gf[1], gf[2]);
  }
  const DeviceLevel& C = levels_.back();
  const GpuCoarsest p{C.layout.res.x, C.layout.res.y, C.layout.res.z, 0, C.off, capacity_, 0, 0};
  s.dispatch(factor_, {&C.diag, &cells_, &chol_, &inv_, &status, &count_}, p, 1);
}

void DeviceMultigrid::smooth(Stream& s, int l, int colour) {
  DeviceLevel& L = levels_[size_t(l)];
  const Vec3i r = L.layout.res;
  const GpuPoissonLevel p = level_push(l, colour);
  auto g = groups_3d(colour == 2 ? r.x : (r.x + 1) / 2, r.y, r.z);
  s.dispatch(smooth_, {&L.x, &L.b, &L.diag}, p, g[0], g[1], g[2]);
}

void DeviceMultigrid::residual(Stream& s, int l) {
  DeviceLevel& L = levels_[size_t(l)];
  const Vec3i r = L.layout.res;
  auto g = groups_3d(r.x, r.y, r.z);
  s.dispatch(residual_, {&L.x, &L.b, &L.diag, &L.res}, level_push(l, 0), g[0], g[1], g[2]);
}

void DeviceMultigrid::restrict_residual(Stream& s, int l) {
  DeviceLevel& F = levels_[size_t(l)];
  DeviceLevel& C = levels_[size_t(l + 1)];
  const Vec3i r = C.layout.res;
  auto g = groups_3d(r.x, r.y, r.z);
  s.dispatch(restrict_, {&F.res, &F.fold, &C.diag, &C.b}, transfer_push(l), g[0], g[1], g[2]);
}

void DeviceMultigrid::prolong_add(Stream& s, int l) {
  DeviceLevel& F = levels_[size_t(l)];
  DeviceLevel& C = levels_[size_t(l + 1)];
  const Vec3i r = F.layout.res;
  auto g = groups_3d(r.x, r.y, r.z);
  s.dispatch(prolong_, {&C.x, &F.diag, &F.fold, &F.x}, transfer_push(l), g[0], g[1], g[2]);
}

void DeviceMultigrid::solve_coarsest(Stream& s) {
  DeviceLevel& C = levels_.back();
  s.fill(C.x, 0u);
  const GpuCoarsest p{C.layout.res.x, C.layout.res.y, C.layout.res.z, 0, C.off, capacity_, 0, 0};
  s.dispatch(solve_, {&C.b, &cells_, &inv_, &count_, &C.x}, p, groups_for(capacity_, 64));
}

void DeviceMultigrid::apply(Stream& s) {
  // MultigridPreconditioner::vcycle, unrolled: down with (red, black)^nu from zero, the
  // coarsest solve, up with (black, red)^nu after each correction.
  const int last = level_count() - 1;
  for (int l = 0; l < last; ++l) {
    smooth(s, l, 2);
    smooth(s, l, 1);
    for (int k = 1; k < settings_.sweeps; ++k) {
      smooth(s, l, 0);
      smooth(s, l, 1);
    }
    residual(s, l);
    restrict_residual(s, l);
  }
  solve_coarsest(s);
  for (int l = last - 1; l >= 0; --l) {
    prolong_add(s, l);
    for (int k = 0; k < settings_.sweeps; ++k) {
      smooth(s, l, 1);
      smooth(s, l, 0);
    }
  }
}

}  // namespace bubbles::gpu
