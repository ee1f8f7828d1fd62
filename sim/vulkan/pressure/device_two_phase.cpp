#include "sim/vulkan/pressure/device_two_phase.h"
#include "sim/vulkan/pressure/enclosed_regions.h"
#include "sim/vulkan/pressure/device_surface_tension.h"
#include "sim/vulkan/pressure/projection_setup.h"

#include "sim/core/error.h"

namespace bubbles::gpu {

DeviceTwoPhaseProjection::DeviceTwoPhaseProjection(Context& ctx, const GridDesc& g)
    : ctx_(ctx),
      g_(g),
      layout_(g.res),
      mg_(ctx),
      cg_(ctx, g.res),
      classify_(ctx, "pressure_tp_classify", 3, sizeof(GpuProjectionSetup)),
      zero_blocked_(ctx, "pressure_zero_blocked", 2, sizeof(GpuProjectionSetup)),
      coef_k_(ctx, "pressure_tp_coef", 3, sizeof(GpuTwoPhaseOp)),
      assemble_(ctx, "pressure_tp_assemble", 12, sizeof(GpuProjectionSetup)),
      coarse_coef_(ctx, "pressure_tp_coarse_coef", 2, sizeof(GpuTwoPhaseOp)),
      coarse_diag_(ctx, "pressure_tp_coarse_diag", 5, sizeof(GpuTwoPhaseOp)),
      factor_(ctx, "pressure_tp_coarsest_factor", 9, sizeof(GpuCoarsest)),
      solve_(ctx, "pressure_mg_coarsest_solve", 5, sizeof(GpuCoarsest)),
      smooth_(ctx, "pressure_tp_smooth", 6, sizeof(GpuTwoPhaseOp)),
      residual_(ctx, "pressure_tp_residual", 7, sizeof(GpuTwoPhaseOp)),
      apply_(ctx, "pressure_tp_cg_apply", 8, sizeof(GpuCgOp)),
      velocity_(ctx, "pressure_tp_velocity", 7, sizeof(GpuProjectionSetup)),
      to_pa_(ctx, "pressure_to_pa", 2, sizeof(GpuCgOp)) {
  const size_t n = size_t(layout_.count);
  kind_ = Buffer(ctx, n * 4);
  excess_ = Buffer(ctx, n * 4);
  Stream s(ctx);
  for (Buffer* b : {&kind_, &excess_}) s.fill(*b, 0u);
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
  mg_.build(s, cg_.status());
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
  s.dispatch(factor_, {&C.diag, &cells_, &chol_, &inv_, &cg_.status(), &count_, &c[0], &c[1], &c[2]}, p, 1);
}

ProjectionResult DeviceTwoPhaseProjection::project(Stream& s, const DeviceSolids& solids, const DeviceField& phi,
                                                   const DeviceField& kappa, float dt, DeviceMac& vel,
                                                   const ProjectionSettings& ps,
                                                   const MultigridSettings& mgs, Buffer& x, DeviceField& pressure,
                                                   std::array<DeviceMask, 3>& valid) {
  BUBBLES_CHECK_GT(dt, 0.0f);
  BUBBLES_CHECK_GT(ps.density, 0.0f);
  BUBBLES_CHECK_GT(ps.air_density, 0.0f);
  BUBBLES_CHECK(phi.res == g_.res);
  BUBBLES_CHECK(kappa.res == g_.res);
  const int before = mg_.level_count();
  mg_.resize(s, g_.res, projection_open_walls(g_, solids), mgs);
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

  const GpuProjectionSetup setup = projection_setup(g_, solids, surface_tension_scale(ps, dt, g_.dx));
  const Vec3i res = g_.res;
  const auto gi = groups_3d(res.x, res.y, res.z);
  const GpuCgOp base = cg_.op(0);
  Buffer& r = cg_.r();

  // Classification, blocked faces, face coefficients and eq. (P3).
  s.fill(cg_.status(), 0u);
  auto gp = groups_3d(res.x + 2, res.y + 2, res.z + 2);
  s.dispatch(classify_, {&solids.solid.buf, &kind_, &mg_.level(0).type}, setup, gp[0], gp[1], gp[2]);
  GpuTwoPhaseOp cop = level_op(0);
  cop.rho_water = ps.density;
  cop.rho_air = ps.air_density;
  for_each_face_axis(g_, setup, [&](int a, const GpuProjectionSetup& sa, std::array<uint32_t, 3> gf) {
    s.dispatch(zero_blocked_, {&kind_, &vel[a].buf}, sa, gf[0], gf[1], gf[2]);
    GpuTwoPhaseOp oa = cop;
    oa.axis = a;
    s.dispatch(coef_k_, {&kind_, &phi.buf, &coef_[0][size_t(a)]}, oa, gf[0], gf[1], gf[2]);
  });
  auto& c0 = coef_[0];
  s.dispatch(assemble_,
             {&kind_, &c0[0], &c0[1], &c0[2], &vel[0].buf, &vel[1].buf, &vel[2].buf, &mg_.level(0).diag, &excess_, &r,
              &phi.buf, &kappa.buf},
             setup, gi[0], gi[1], gi[2]);
  // PressureProjection::pin_enclosed_regions: in two-phase only open ghosts count as air,
  // so a closed tank is one region pinned at its first unknown cell.
  regions_ = pin_enclosed_regions_on_host(s, layout_, kind_, r, mg_.level(0), cg_.label());
  build(s);
  // Preconditioned CG (DeviceCg) with the difference-form A of eq. (P3) and the
  // variable-coefficient V-cycle.
  Buffer& diag = mg_.level(0).diag;
  const ProjectionResult result = cg_.solve(
      s, ps, regions_, x, mg_.level(0).b, mg_.level(0).x,
      [&](Stream& st) {
        st.dispatch(apply_, {&cg_.p(), &diag, &c0[0], &c0[1], &c0[2], &excess_, &cg_.q(), &cg_.partial()}, base, gi[0],
                    gi[1], gi[2]);
      },
      [&](Stream& st) { apply(st); });
  for_each_face_axis(g_, setup, [&](int a, const GpuProjectionSetup& sa, std::array<uint32_t, 3> gf) {
    s.dispatch(velocity_, {&kind_, &c0[size_t(a)], &x, &vel[a].buf, &valid[size_t(a)].buf, &phi.buf, &kappa.buf}, sa,
               gf[0], gf[1], gf[2]);
  });
  GpuCgOp pa = base;
  pa.scale = ps.density * g_.dx / dt;
  s.dispatch(to_pa_, {&x, &pressure.buf}, pa, gi[0], gi[1], gi[2]);
  return result;
}

}  // namespace bubbles::gpu
