#include "sim/vulkan/pressure/device_projection.h"
#include "sim/vulkan/pressure/enclosed_regions.h"
#include "sim/vulkan/pressure/projection_setup.h"

#include "sim/core/error.h"

namespace bubbles::gpu {

DeviceProjection::DeviceProjection(Context& ctx, const GridDesc& g)
    : ctx_(ctx),
      g_(g),
      layout_(g.res),
      mg_(ctx),
      cg_(ctx, g.res),
      curvature_(ctx),
      classify_(ctx, "pressure_classify", 4, sizeof(GpuProjectionSetup)),
      zero_blocked_(ctx, "pressure_zero_blocked", 2, sizeof(GpuProjectionSetup)),
      assemble_(ctx, "pressure_assemble", 8, sizeof(GpuProjectionSetup)),
      reach_(ctx, "pressure_reach", 3, sizeof(GpuProjectionSetup)),
      sweep_(ctx, "pressure_reach_sweep", 3, sizeof(GpuProjectionSetup)),
      apply_(ctx, "pressure_cg_apply", 4, sizeof(GpuCgOp)),
      velocity_(ctx, "pressure_update_velocity", 6, sizeof(GpuProjectionSetup)),
      to_pa_(ctx, "pressure_to_pa", 2, sizeof(GpuCgOp)),
      pressure_(ctx, g.res),
      kappa_(ctx, g.res) {
  if (!ctx.has_float64()) throw VulkanError("DeviceProjection needs 64-bit floats in shaders (shaderFloat64)", VK_ERROR_FEATURE_NOT_PRESENT);
  const size_t n = size_t(layout_.count);
  kind_ = Buffer(ctx, n * 4);
  reached_ = Buffer(ctx, n * 4);
  flags_ = Buffer(ctx, 8);
  x_ = Buffer(ctx, n * 8);
  for (int a = 0; a < 3; ++a) face_valid_[size_t(a)] = DeviceMask(ctx, g.face_res(a));
  Stream s(ctx);
  for (Buffer* b : {&kind_, &reached_, &x_, &pressure_.buf, &kappa_.buf}) s.fill(*b, 0u);
  for (auto& m : face_valid_) s.fill(m.buf, 0u);
  s.submit();
}

std::array<uint32_t, 3> DeviceProjection::interior_groups() const {
  return groups_3d(layout_.res.x, layout_.res.y, layout_.res.z);
}

GpuCgOp DeviceProjection::cg_op(int mode) const { return cg_.op(mode); }

void DeviceProjection::apply_matrix(Stream& s, const Buffer& p, Buffer& q) {
  const auto gi = interior_groups();
  s.dispatch(apply_, {&p, &mg_.level(0).diag, &q, &cg_.partial()}, cg_op(0), gi[0], gi[1], gi[2]);
}

double DeviceProjection::dot_zr_now(Stream& s) { return cg_.dot_zr_now(s, mg_.level(0).x); }

ProjectionResult DeviceProjection::project(Stream& s, const DeviceSolids& solids, const DeviceField& phi, float dt,
                                           DeviceMac& vel, const ProjectionSettings& ps) {
  BUBBLES_CHECK_GT(dt, 0.0f);
  BUBBLES_CHECK_GT(ps.density, 0.0f);
  BUBBLES_CHECK(phi.res == g_.res);
  // Surface tension: curvature of phi first (PressureProjection::project, level_set_curvature).
  const double sigma = surface_tension_scale(ps, dt, g_.dx);
  if (sigma != 0.0) curvature_.record(s, g_, phi, kappa_);
  if (ps.two_phase) {
    if (!two_phase_) two_phase_ = std::make_unique<DeviceTwoPhaseProjection>(ctx_, g_);
    return two_phase_->project(s, solids, phi, kappa_, dt, vel, ps, mg_settings_, x_, pressure_, face_valid_);
  }
  for (int a = 0; a < 3; ++a) BUBBLES_CHECK(vel[a].res == g_.face_res(a));
  BUBBLES_CHECK(solids.solid.res == g_.res);
  mg_.resize(s, g_.res, projection_open_walls(g_, solids), mg_settings_);
  const GpuProjectionSetup setup = projection_setup(g_, solids, sigma);
  const Vec3i res = g_.res;
  const auto gi = interior_groups();
  Buffer& r = cg_.r();
  Buffer& status = cg_.status();

  // Classification, blocked faces, eq. (P1).
  s.fill(status, 0u);
  auto gp = groups_3d(res.x + 2, res.y + 2, res.z + 2);
  s.dispatch(classify_, {&phi.buf, &solids.solid.buf, &kind_, &mg_.level(0).type}, setup, gp[0], gp[1], gp[2]);
  for_each_face_axis(g_, setup, [&](int a, const GpuProjectionSetup& sa, std::array<uint32_t, 3> gf) {
    s.dispatch(zero_blocked_, {&kind_, &vel[a].buf}, sa, gf[0], gf[1], gf[2]);
  });
  s.dispatch(assemble_, {&kind_, &phi.buf, &vel[0].buf, &vel[1].buf, &vel[2].buf, &mg_.level(0).diag, &r, &kappa_.buf},
             setup, gi[0], gi[1], gi[2]);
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
        regions_ = pin_enclosed_regions_on_host(s, layout_, kind_, r, mg_.level(0), cg_.label());
        break;
      }
    }
  }
  mg_.build(s, status);
  // Preconditioned CG (DeviceCg) with A of eq. (P1) and the constant-coefficient V-cycle.
  const ProjectionResult result = cg_.solve(
      s, ps, regions_, x_, mg_.level(0).b, mg_.level(0).x, [&](Stream& st) { apply_matrix(st, cg_.p(), cg_.q()); },
      [&](Stream& st) { mg_.apply(st); });
  // Eq. (P2), face_valid, pressure (Pa): recorded, not submitted.
  for_each_face_axis(g_, setup, [&](int a, const GpuProjectionSetup& sa, std::array<uint32_t, 3> gf) {
    s.dispatch(velocity_, {&kind_, &phi.buf, &x_, &vel[a].buf, &face_valid_[size_t(a)].buf, &kappa_.buf}, sa, gf[0],
               gf[1], gf[2]);
  });
  GpuCgOp pa = cg_op(0);
  pa.scale = ps.density * g_.dx / dt;
  s.dispatch(to_pa_, {&x_, &pressure_.buf}, pa, gi[0], gi[1], gi[2]);
  return result;
}

}  // namespace bubbles::gpu
