#include "sim/vulkan/pressure/device_projection.h"
#include "sim/vulkan/pressure/enclosed_regions.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/core/error.h"

namespace bubbles::gpu {
DeviceProjection::DeviceProjection(Context& ctx, const GridDesc& g)
    : ctx_(ctx),
      g_(g),
      layout_(g.res),
      mg_(ctx),
      classify_(ctx, "pressure_classify", 4, sizeof(GpuProjectionSetup)),
      zero_blocked_(ctx, "pressure_zero_blocked", 2, sizeof(GpuProjectionSetup)),
      assemble_(ctx, "pressure_assemble", 7, sizeof(GpuProjectionSetup)),
      reach_(ctx, "pressure_reach", 3, sizeof(GpuProjectionSetup)),
      sweep_(ctx, "pressure_reach_sweep", 3, sizeof(GpuProjectionSetup)),
      bmax_(ctx, "pressure_bmax", 2, sizeof(GpuCgOp)),
      copy_rhs_(ctx, "pressure_mg_copy_rhs", 2, sizeof(GpuCgOp)),
      apply_(ctx, "pressure_cg_apply", 4, sizeof(GpuCgOp)),
      update_(ctx, "pressure_cg_update", 6, sizeof(GpuCgOp)),
      zr_(ctx, "pressure_cg_zr", 4, sizeof(GpuCgOp)),
      direction_(ctx, "pressure_cg_direction", 3, sizeof(GpuCgOp)),
      final_(ctx, "pressure_reduce_final", 2, sizeof(GpuCgOp)),
      velocity_(ctx, "pressure_update_velocity", 5, sizeof(GpuProjectionSetup)),
      to_pa_(ctx, "pressure_to_pa", 2, sizeof(GpuCgOp)),
      region_sum_(ctx, "pressure_region_sum", 3, sizeof(GpuCgOp)),
      pressure_(ctx, g.res) {
  if (!ctx.has_float64()) throw VulkanError("DeviceProjection needs 64-bit floats in shaders (shaderFloat64)", VK_ERROR_FEATURE_NOT_PRESENT);
  const size_t n = size_t(layout_.count);
  kind_ = Buffer(ctx, n * 4);
  reached_ = Buffer(ctx, n * 4);
  label_ = Buffer(ctx, n * 4);
  flags_ = Buffer(ctx, 8);
  x_ = Buffer(ctx, n * 8);
  r_ = Buffer(ctx, n * 8);
  p_ = Buffer(ctx, n * 8);
  q_ = Buffer(ctx, n * 8);
  const auto gr = interior_groups();
  partial_ = Buffer(ctx, size_t(gr[0]) * gr[1] * gr[2] * 8);
  status_ = Buffer(ctx, BUBBLES_CG_SLOTS * 8);
  for (int a = 0; a < 3; ++a) face_valid_[size_t(a)] = DeviceMask(ctx, g.face_res(a));
  Stream s(ctx);
  for (Buffer* b : {&kind_, &reached_, &x_, &r_, &p_, &q_, &pressure_.buf}) s.fill(*b, 0u);
  for (auto& m : face_valid_) s.fill(m.buf, 0u);
  s.submit();
}

std::array<uint32_t, 3> DeviceProjection::interior_groups() const {
  return groups_3d(layout_.res.x, layout_.res.y, layout_.res.z);
}

GpuCgOp DeviceProjection::cg_op(int mode) const {
  return GpuCgOp{layout_.res.x, layout_.res.y, layout_.res.z, mode, 0u, 0.0f, 0, 0};
}

void DeviceProjection::record_pinned_residual(Stream& s) {
  const auto gr = interior_groups();
  const uint32_t groups = gr[0] * gr[1] * gr[2];
  for (int reg = 0; reg < regions_; ++reg) {
    GpuCgOp op = cg_op(0);
    op.slot = reg;
    s.dispatch(region_sum_, {&r_, &label_, &partial_}, op, gr[0], gr[1], gr[2]);
    GpuCgOp f = cg_op(5);
    f.count = groups;
    s.dispatch(final_, {&partial_, &status_}, f, 1);
  }
}

void DeviceProjection::apply_matrix(Stream& s, const Buffer& p, Buffer& q) {
  const auto gi = interior_groups();
  s.dispatch(apply_, {&p, &mg_.level(0).diag, &q, &partial_}, cg_op(0), gi[0], gi[1], gi[2]);
}

double DeviceProjection::dot_zr_now(Stream& s) {
  const auto gi = interior_groups();
  s.dispatch(zr_, {&mg_.level(0).x, &r_, &p_, &partial_}, cg_op(0), gi[0], gi[1], gi[2]);
  GpuCgOp f = cg_op(0);
  f.count = gi[0] * gi[1] * gi[2];
  f.slot = BUBBLES_CG_BETA;  // scratch slot
  s.dispatch(final_, {&partial_, &status_}, f, 1);
  s.submit();
  double v = 0;
  status_.download(&v, sizeof v, BUBBLES_CG_BETA * sizeof(double));
  return v;
}

ProjectionResult DeviceProjection::project(Stream& s, const DeviceSolids& solids, const DeviceField& phi, float dt,
                                           DeviceMac& vel, const ProjectionSettings& ps) {
  if (ps.two_phase) {
    if (!two_phase_) two_phase_ = std::make_unique<DeviceTwoPhaseProjection>(ctx_, g_);
    return two_phase_->project(s, solids, phi, dt, vel, ps, mg_settings_, x_, pressure_, face_valid_);
  }
  if (ps.surface_tension != 0.0f)
    throw std::invalid_argument("DeviceProjection: ProjectionSettings::surface_tension must be 0");
  BUBBLES_CHECK_GT(dt, 0.0f);
  BUBBLES_CHECK_GT(ps.density, 0.0f);
  BUBBLES_CHECK(phi.res == g_.res);
  for (int a = 0; a < 3; ++a) BUBBLES_CHECK(vel[a].res == g_.face_res(a));
  BUBBLES_CHECK(solids.solid.res == g_.res);
  const bool slab = g_.res.z == 1;
  std::array<bool, 6> open{};
  for (int w = 0; w < 6; ++w) open[size_t(w)] = solids.walls.type[w] == BUBBLES_WALL_OPEN && !(slab && w >= 4);
  mg_.resize(s, g_.res, open, mg_settings_);

  GpuProjectionSetup setup{};
  setup.nx = g_.res.x;
  setup.ny = g_.res.y;
  setup.nz = g_.res.z;
  for (int w = 0; w < 6; ++w) setup.walls[w] = solids.walls.type[w];
  setup.slab = slab ? 1 : 0;
  setup.has_solid = 1;  // an all-zero mask classifies as no solid
  const Vec3i res = g_.res;
  const auto gi = interior_groups();
  const uint32_t groups = gi[0] * gi[1] * gi[2];

  // Classification, blocked faces, eq. (P1).
  s.fill(status_, 0u);
  auto gp = groups_3d(res.x + 2, res.y + 2, res.z + 2);
  s.dispatch(classify_, {&phi.buf, &solids.solid.buf, &kind_, &mg_.level(0).type}, setup, gp[0], gp[1], gp[2]);
  for (int a = 0; a < 3; ++a) {
    GpuProjectionSetup sa = setup;
    sa.axis = a;
    const Vec3i fr = g_.face_res(a);
    auto gf = groups_3d(fr.x, fr.y, fr.z);
    s.dispatch(zero_blocked_, {&kind_, &vel[a].buf}, sa, gf[0], gf[1], gf[2]);
  }
  s.dispatch(assemble_, {&kind_, &phi.buf, &vel[0].buf, &vel[1].buf, &vel[2].buf, &mg_.level(0).diag, &r_}, setup,
             gi[0], gi[1], gi[2]);
  // Regions without air: device flood fill to its fixpoint (batches of x, y, z line
  // sweeps, one flag read-back each); pinning itself only when some water is unreached.
  {
    GpuProjectionSetup sr = setup;
    sr.axis = 0;
    s.dispatch(reach_, {&kind_, &reached_, &flags_}, sr, gi[0], gi[1], gi[2]);
    regions_ = 0;
    for (;;) {
      s.fill(flags_, 0u);
      for (int axis : {1, 0, 2}) {  // vertical first: a tank's water hangs below its surface
        GpuProjectionSetup sw = setup;
        sw.axis = axis;
        const int b = axis == 0 ? 1 : 0, c = axis == 2 ? 1 : 2;  // as pressure_reach_sweep.comp
        s.dispatch(sweep_, {&kind_, &reached_, &flags_}, sw, groups_for(uint64_t(res[b]), BUBBLES_LOCAL_3D_X),
                   groups_for(uint64_t(res[c]), BUBBLES_LOCAL_3D_Y), 1);
      }
      sr.axis = 2;
      s.dispatch(reach_, {&kind_, &reached_, &flags_}, sr, gi[0], gi[1], gi[2]);
      s.submit();
      uint32_t f[2] = {0, 0};
      flags_.download(f, sizeof f);
      if (f[1] == 0) break;          // every water cell touches air through water
      if (f[0] == 0) {               // fixpoint with unreached water: pin on the host
        regions_ = pin_enclosed_regions_on_host(s, layout_, kind_, r_, mg_.level(0), label_);
        break;
      }
    }
  }
  mg_.build(s, status_);
  s.dispatch(bmax_, {&r_, &partial_}, cg_op(0), gi[0], gi[1], gi[2]);
  {
    GpuCgOp f = cg_op(1);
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

  GpuCgOp sum = cg_op(0);
  sum.count = groups;
  ProjectionResult result;
  if (bmax > 0) {
    const double target = double(ps.tolerance) * bmax;
    double rmax = bmax;
    // z = M^{-1} r, p = z, rz = <z, r>.
    s.dispatch(copy_rhs_, {&r_, &mg_.level(0).b}, cg_op(0), gi[0], gi[1], gi[2]);
    mg_.apply(s);
    s.dispatch(zr_, {&mg_.level(0).x, &r_, &p_, &partial_}, cg_op(1), gi[0], gi[1], gi[2]);
    sum.mode = 3;
    s.dispatch(final_, {&partial_, &status_}, sum, 1);
    int it = 0;
    bool x_set = false;
    while (it < ps.max_iterations) {
      ++it;
      // q = A p, <p, q>, alpha; x += alpha p, r -= alpha q, ||r||_inf (+ pinned).
      s.dispatch(apply_, {&p_, &mg_.level(0).diag, &q_, &partial_}, cg_op(0), gi[0], gi[1], gi[2]);
      sum.mode = 2;
      s.dispatch(final_, {&partial_, &status_}, sum, 1);
      s.dispatch(update_, {&p_, &q_, &x_, &r_, &status_, &partial_}, cg_op(x_set ? 1 : 0), gi[0], gi[1], gi[2]);
      GpuCgOp mx = cg_op(1);
      mx.count = groups;
      mx.slot = BUBBLES_CG_RMAX;
      s.dispatch(final_, {&partial_, &status_}, mx, 1);
      record_pinned_residual(s);
      s.submit();
      status_.download(st, sizeof st);  // the one read-back of this iteration
      const double pq = st[BUBBLES_CG_PQ], rz = st[BUBBLES_CG_RZ];
      if (!std::isfinite(pq) || !std::isfinite(rz))
        throw NumericalError("pressure projection: non-finite value in the CG iteration " + std::to_string(it));
      // The device used alpha = 0 when pq <= 0: x = (x_set ? x : 0), r unchanged.
      x_set = true;
      if (pq <= 0) break;
      rmax = st[BUBBLES_CG_RMAX];
      if (rmax <= target) break;
      // z = M^{-1} r, beta = <z, r>_new / <z, r>, p = z + beta p.
      s.dispatch(copy_rhs_, {&r_, &mg_.level(0).b}, cg_op(0), gi[0], gi[1], gi[2]);
      mg_.apply(s);
      s.dispatch(zr_, {&mg_.level(0).x, &r_, &p_, &partial_}, cg_op(0), gi[0], gi[1], gi[2]);
      sum.mode = 4;
      s.dispatch(final_, {&partial_, &status_}, sum, 1);
      s.dispatch(direction_, {&mg_.level(0).x, &p_, &status_}, cg_op(0), gi[0], gi[1], gi[2]);
    }
    if (!x_set) s.fill(x_, 0u);
    result.iterations = it;
    result.residual = rmax / bmax;
    result.converged = rmax <= target;
  } else {
    s.fill(x_, 0u);
    result.converged = true;
  }
  // Eq. (P2), face_valid, pressure (Pa): recorded, not submitted.
  for (int a = 0; a < 3; ++a) {
    GpuProjectionSetup sa = setup;
    sa.axis = a;
    const Vec3i fr = g_.face_res(a);
    auto gf = groups_3d(fr.x, fr.y, fr.z);
    s.dispatch(velocity_, {&kind_, &phi.buf, &x_, &vel[a].buf, &face_valid_[size_t(a)].buf}, sa, gf[0], gf[1], gf[2]);
  }
  GpuCgOp pa = cg_op(0);
  pa.scale = ps.density * g_.dx / dt;
  s.dispatch(to_pa_, {&x_, &pressure_.buf}, pa, gi[0], gi[1], gi[2]);
  return result;
}

}  // namespace bubbles::gpu
