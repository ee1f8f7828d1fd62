#include "sim/vulkan/pressure/device_two_phase.h"
#include "sim/vulkan/pressure/enclosed_regions.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/core/error.h"

namespace bubbles::gpu {

DeviceTwoPhaseProjection::DeviceTwoPhaseProjection(Context& ctx, const GridDesc& g)
    : ctx_(ctx),
      g_(g),
      layout_(g.res),
      mg_(ctx),
      classify_(ctx, "pressure_tp_classify", 3, sizeof(GpuProjectionSetup)),
      zero_blocked_(ctx, "pressure_zero_blocked", 2, sizeof(GpuProjectionSetup)),
      coef_k_(ctx, "pressure_tp_coef", 3, sizeof(GpuTwoPhaseOp)),
      assemble_(ctx, "pressure_tp_assemble", 10, sizeof(GpuProjectionSetup)),
      coarse_coef_(ctx, "pressure_tp_coarse_coef", 2, sizeof(GpuTwoPhaseOp)),
      coarse_diag_(ctx, "pressure_tp_coarse_diag", 5, sizeof(GpuTwoPhaseOp)),
      factor_(ctx, "pressure_tp_coarsest_factor", 9, sizeof(GpuCoarsest)),
      solve_(ctx, "pressure_mg_coarsest_solve", 5, sizeof(GpuCoarsest)),
      smooth_(ctx, "pressure_tp_smooth", 6, sizeof(GpuTwoPhaseOp)),
      residual_(ctx, "pressure_tp_residual", 7, sizeof(GpuTwoPhaseOp)),
      bmax_(ctx, "pressure_bmax", 2, sizeof(GpuCgOp)),
      copy_rhs_(ctx, "pressure_mg_copy_rhs", 2, sizeof(GpuCgOp)),
      apply_(ctx, "pressure_tp_cg_apply", 8, sizeof(GpuCgOp)),
      update_(ctx, "pressure_cg_update", 6, sizeof(GpuCgOp)),
      zr_(ctx, "pressure_cg_zr", 4, sizeof(GpuCgOp)),
      direction_(ctx, "pressure_cg_direction", 3, sizeof(GpuCgOp)),
      final_(ctx, "pressure_reduce_final", 2, sizeof(GpuCgOp)),
      velocity_(ctx, "pressure_tp_velocity", 5, sizeof(GpuProjectionSetup)),
      to_pa_(ctx, "pressure_to_pa", 2, sizeof(GpuCgOp)),
      region_sum_(ctx, "pressure_region_sum", 3, sizeof(GpuCgOp)) {
  const size_t n = size_t(layout_.count);
  kind_ = Buffer(ctx, n * 4);
  excess_ = Buffer(ctx, n * 4);
  label_ = Buffer(ctx, n * 4);
  r_ = Buffer(ctx, n * 8);
  p_ = Buffer(ctx, n * 8);
  q_ = Buffer(ctx, n * 8);
  const auto gr = groups_3d(g.res.x, g.res.y, g.res.z);
  partial_ = Buffer(ctx, size_t(gr[0]) * gr[1] * gr[2] * 8);
  status_ = Buffer(ctx, BUBBLES_CG_SLOTS * 8);
  Stream s(ctx);
  for (Buffer* b : {&kind_, &excess_, &r_, &p_, &q_}) s.fill(*b, 0u);
  s.submit();
}

GpuTwoPhaseOp DeviceTwoPhaseProjection::level_op(int l) const {
  const DeviceLevel& F = mg_.level(l);
  GpuTwoPhaseOp op{};
  op.fnx = F.layout.res.x;
  op.fny = F.layout.res.y;
  op.fnz = F.layout.res.z;
  if (l + 1 < mg_.level_count()) {
    const DeviceLevel& C = mg_.level(l + 1);
    op.cnx = C.layout.res.x;
    op.cny = C.layout.res.y;
    op.cnz = C.layout.res.z;
  }
  op.cx = F.coarsened[0];
  op.cy = F.coarsened[1];
  op.cz = F.coarsened[2];
  return op;
}

void DeviceTwoPhaseProjection::smooth(Stream& s, int l, int colour) {
  DeviceLevel& L = mg_.level(l);
  const Vec3i r = L.layout.res;
  GpuTwoPhaseOp op = level_op(l);
  op.colour = colour;
  auto g = groups_3d(colour == 2 ? r.x : (r.x + 1) / 2, r.y, r.z);
  auto& c = coef_[size_t(l)];
  s.dispatch(smooth_, {&L.x, &L.b, &L.diag, &c[0], &c[1], &c[2]}, op, g[0], g[1], g[2]);
}

void DeviceTwoPhaseProjection::residual(Stream& s, int l) {
  DeviceLevel& L = mg_.level(l);
  const Vec3i r = L.layout.res;
  auto g = groups_3d(r.x, r.y, r.z);
  auto& c = coef_[size_t(l)];
  s.dispatch(residual_, {&L.x, &L.b, &L.diag, &c[0], &c[1], &c[2], &L.res}, level_op(l), g[0], g[1], g[2]);
}

void DeviceTwoPhaseProjection::solve_coarsest(Stream& s) {
  DeviceLevel& C = mg_.level(mg_.level_count() - 1);
  s.fill(C.x, 0u);
  const GpuCoarsest p{C.layout.res.x, C.layout.res.y, C.layout.res.z, 1, C.off, capacity_, 0, 0};
  s.dispatch(solve_, {&C.b, &cells_, &inv_, &count_, &C.x}, p, groups_for(capacity_, 64));
}

void DeviceTwoPhaseProjection::apply(Stream& s) {
  // MultigridPreconditioner::vcycle (variable coefficients), unrolled.
  const int last = mg_.level_count() - 1;
  const int nu = mg_.sweeps();
  for (int l = 0; l < last; ++l) {
    smooth(s, l, 2);
    smooth(s, l, 1);
    for (int k = 1; k < nu; ++k) {
      smooth(s, l, 0);
      smooth(s, l, 1);
    }
    residual(s, l);
    mg_.restrict_residual(s, l);
  }
  solve_coarsest(s);
  for (int l = last - 1; l >= 0; --l) {
    mg_.prolong_add(s, l);
    for (int k = 0; k < nu; ++k) {
      smooth(s, l, 1);
      smooth(s, l, 0);
    }
  }
}

void DeviceTwoPhaseProjection::build(Stream& s) {
  // Coarse types and folds from DeviceMultigrid::build (they do not depend on the
  // coefficients; its constant diagonals and factor are overwritten / unused), then the
  // variable coarse coefficients and diagonals level by level and the variable factor.
  // Caveat: the folds read the constant coarse diagonals' zero pattern, equal to the
  // variable one unless a coarse fluid cell's every non-Neumann face has only blocked
  // fine faces (none in an obstacle-free tank).
  mg_.build(s, status_);
  for (int l = 1; l < mg_.level_count(); ++l) {
    const GpuTwoPhaseOp op = level_op(l - 1);
    const Vec3i cr = mg_.level(l).layout.res;
    for (int a = 0; a < 3; ++a) {
      GpuTwoPhaseOp oa = op;
      oa.axis = a;
      const Vec3i o = axis_offset(a);
      auto g = groups_3d(cr.x + o.x, cr.y + o.y, cr.z + o.z);
      s.dispatch(coarse_coef_, {&coef_[size_t(l - 1)][size_t(a)], &coef_[size_t(l)][size_t(a)]}, oa, g[0], g[1], g[2]);
    }
    auto gc = groups_3d(cr.x, cr.y, cr.z);
    auto& c = coef_[size_t(l)];
    s.dispatch(coarse_diag_, {&mg_.level(l).type, &c[0], &c[1], &c[2], &mg_.level(l).diag}, op, gc[0], gc[1], gc[2]);
  }
  const int last = mg_.level_count() - 1;
  DeviceLevel& C = mg_.level(last);
  auto& c = coef_[size_t(last)];
  const GpuCoarsest p{C.layout.res.x, C.layout.res.y, C.layout.res.z, 1, C.off, capacity_, 0, 0};
  s.dispatch(factor_, {&C.diag, &cells_, &chol_, &inv_, &status_, &count_, &c[0], &c[1], &c[2]}, p, 1);
}

ProjectionResult DeviceTwoPhaseProjection::project(Stream& s, const DeviceSolids& solids, const DeviceField& phi,
                                                   float dt, DeviceMac& vel, const ProjectionSettings& ps,
                                                   const MultigridSettings& mgs, Buffer& x, DeviceField& pressure,
                                                   std::array<DeviceMask, 3>& valid) {
  if (ps.surface_tension != 0.0f)
    throw std::invalid_argument("DeviceProjection: two-phase surface tension is not on the device");
  BUBBLES_CHECK_GT(dt, 0.0f);
  BUBBLES_CHECK_GT(ps.density, 0.0f);
  BUBBLES_CHECK_GT(ps.air_density, 0.0f);
  BUBBLES_CHECK(phi.res == g_.res);
  const bool slab = g_.res.z == 1;
  std::array<bool, 6> open{};
  for (int w = 0; w < 6; ++w) open[size_t(w)] = solids.walls.type[w] == BUBBLES_WALL_OPEN && !(slab && w >= 4);
  const int before = mg_.level_count();
  mg_.resize(s, g_.res, open, mgs);
  if (mg_.level_count() != before || coef_.empty()) {
    coef_.clear();
    coef_.resize(size_t(mg_.level_count()));
    for (int l = 0; l < mg_.level_count(); ++l)
      for (auto& b : coef_[size_t(l)]) {
        b = Buffer(ctx_, size_t(mg_.level(l).layout.count) * 4);
        s.fill(b, 0u);
      }
    capacity_ = uint32_t(mg_.level(mg_.level_count() - 1).layout.cells());
    cells_ = Buffer(ctx_, size_t(capacity_) * 4);
    chol_ = Buffer(ctx_, size_t(capacity_) * capacity_ * 8);
    inv_ = Buffer(ctx_, size_t(capacity_) * capacity_ * 8);
    count_ = Buffer(ctx_, 4);
    s.fill(count_, 0u);
  }

  GpuProjectionSetup setup{};
  setup.nx = g_.res.x;
  setup.ny = g_.res.y;
  setup.nz = g_.res.z;
  for (int w = 0; w < 6; ++w) setup.walls[w] = solids.walls.type[w];
  setup.slab = slab ? 1 : 0;
  setup.has_solid = 1;
  const Vec3i res = g_.res;
  const auto gi = groups_3d(res.x, res.y, res.z);
  const uint32_t groups = gi[0] * gi[1] * gi[2];
  const GpuCgOp base{res.x, res.y, res.z, 0, 0u, 0.0f, 0, 0};

  // Classification, blocked faces, face coefficients and eq. (P3).
  s.fill(status_, 0u);
  auto gp = groups_3d(res.x + 2, res.y + 2, res.z + 2);
  s.dispatch(classify_, {&solids.solid.buf, &kind_, &mg_.level(0).type}, setup, gp[0], gp[1], gp[2]);
  GpuTwoPhaseOp cop = level_op(0);
  cop.rho_water = ps.density;
  cop.rho_air = ps.air_density;
  for (int a = 0; a < 3; ++a) {
    GpuProjectionSetup sa = setup;
    sa.axis = a;
    const Vec3i fr = g_.face_res(a);
    auto gf = groups_3d(fr.x, fr.y, fr.z);
    s.dispatch(zero_blocked_, {&kind_, &vel[a].buf}, sa, gf[0], gf[1], gf[2]);
    GpuTwoPhaseOp oa = cop;
    oa.axis = a;
    s.dispatch(coef_k_, {&kind_, &phi.buf, &coef_[0][size_t(a)]}, oa, gf[0], gf[1], gf[2]);
  }
  auto& c0 = coef_[0];
  s.dispatch(assemble_,
             {&kind_, &c0[0], &c0[1], &c0[2], &vel[0].buf, &vel[1].buf, &vel[2].buf, &mg_.level(0).diag, &excess_, &r_},
             setup, gi[0], gi[1], gi[2]);
  // PressureProjection::pin_enclosed_regions: in two-phase only open ghosts count as air,
  // so a closed tank is one region pinned at its first unknown cell.
  regions_ = pin_enclosed_regions_on_host(s, layout_, kind_, r_, mg_.level(0), label_);
  build(s);
  s.dispatch(bmax_, {&r_, &partial_}, base, gi[0], gi[1], gi[2]);
  {
    GpuCgOp f = base;
    f.mode = 1;
    f.count = groups;
    f.slot = BUBBLES_CG_BMAX;
    s.dispatch(final_, {&partial_, &status_}, f, 1);
  }
  s.submit();
  double st[BUBBLES_CG_SLOTS];
  status_.download(st, sizeof st);
  const double bmax = st[BUBBLES_CG_BMAX];
  if (!std::isfinite(bmax)) throw NumericalError("pressure projection: non-finite velocity divergence");
  if (st[BUBBLES_CG_FLAGS] != 0.0)
    throw InvariantError("device pressure projection: coarsest multigrid level is not positive definite");

  Buffer& diag = mg_.level(0).diag;
  Buffer& z = mg_.level(0).x;
  GpuCgOp sum = base;
  sum.count = groups;
  ProjectionResult result;
  if (bmax > 0) {
    const double target = double(ps.tolerance) * bmax;
    double rmax = bmax;
    s.dispatch(copy_rhs_, {&r_, &mg_.level(0).b}, base, gi[0], gi[1], gi[2]);
    apply(s);
    GpuCgOp first = base;
    first.mode = 1;
    s.dispatch(zr_, {&z, &r_, &p_, &partial_}, first, gi[0], gi[1], gi[2]);
    sum.mode = 3;
    s.dispatch(final_, {&partial_, &status_}, sum, 1);
    int it = 0;
    bool x_set = false;
    while (it < ps.max_iterations) {
      ++it;
      s.dispatch(apply_, {&p_, &diag, &c0[0], &c0[1], &c0[2], &excess_, &q_, &partial_}, base, gi[0], gi[1], gi[2]);
      sum.mode = 2;
      s.dispatch(final_, {&partial_, &status_}, sum, 1);
      GpuCgOp up = base;
      up.mode = x_set ? 1 : 0;
      s.dispatch(update_, {&p_, &q_, &x, &r_, &status_, &partial_}, up, gi[0], gi[1], gi[2]);
      GpuCgOp mx = base;
      mx.mode = 1;
      mx.count = groups;
      mx.slot = BUBBLES_CG_RMAX;
      s.dispatch(final_, {&partial_, &status_}, mx, 1);
      for (int reg = 0; reg < regions_; ++reg) {
        GpuCgOp op = base;
        op.slot = reg;
        s.dispatch(region_sum_, {&r_, &label_, &partial_}, op, gi[0], gi[1], gi[2]);
        GpuCgOp f = base;
        f.mode = 5;
        f.count = groups;
        s.dispatch(final_, {&partial_, &status_}, f, 1);
      }
      s.submit();
      status_.download(st, sizeof st);
      const double pq = st[BUBBLES_CG_PQ], rz = st[BUBBLES_CG_RZ];
      if (!std::isfinite(pq) || !std::isfinite(rz))
        throw NumericalError("pressure projection: non-finite value in the CG iteration " + std::to_string(it));
      x_set = true;
      if (pq <= 0) break;
      rmax = st[BUBBLES_CG_RMAX];
      if (rmax <= target) break;
      s.dispatch(copy_rhs_, {&r_, &mg_.level(0).b}, base, gi[0], gi[1], gi[2]);
      apply(s);
      s.dispatch(zr_, {&z, &r_, &p_, &partial_}, base, gi[0], gi[1], gi[2]);
      sum.mode = 4;
      s.dispatch(final_, {&partial_, &status_}, sum, 1);
      s.dispatch(direction_, {&z, &p_, &status_}, base, gi[0], gi[1], gi[2]);
    }
    if (!x_set) s.fill(x, 0u);
    result.iterations = it;
    result.residual = rmax / bmax;
    result.converged = rmax <= target;
  } else {
    s.fill(x, 0u);
    result.converged = true;
  }
  for (int a = 0; a < 3; ++a) {
    GpuProjectionSetup sa = setup;
    sa.axis = a;
    const Vec3i fr = g_.face_res(a);
    auto gf = groups_3d(fr.x, fr.y, fr.z);
    s.dispatch(velocity_, {&kind_, &c0[size_t(a)], &x, &vel[a].buf, &valid[size_t(a)].buf}, sa, gf[0], gf[1], gf[2]);
  }
  GpuCgOp pa = base;
  pa.scale = ps.density * g_.dx / dt;
  s.dispatch(to_pa_, {&x, &pressure.buf}, pa, gi[0], gi[1], gi[2]);
  return result;
}

}  // namespace bubbles::gpu
