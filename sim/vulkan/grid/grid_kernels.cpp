#include "sim/vulkan/grid/grid_kernels.h"

#include <algorithm>
#include <cstring>

#include "sim/core/error.h"
#include "sim/vulkan/double_words.h"
#include "sim/levelset/level_set.h"

namespace bubbles::gpu {
namespace {

/// GpuGridReduce::flags bit: sum in the CPU's order (parallel_reduce), bitwise its result.
constexpr uint32_t kCpuOrder = 4u;

GpuGridReduce reduce_op(uint n, uint offset = 0, uint slot = 0, double scale = 1.0) {
  GpuGridReduce r{};
  r.n = n;
  r.offset = offset;
  r.slot = slot;
  split_double(scale, r.scale_lo, r.scale_hi);
  return r;
}

uint32_t chunks(size_t n) { return std::max<uint32_t>(1, groups_for(n, BUBBLES_REDUCE_CHUNK)); }

void dispatch_3d(Stream& s, const Kernel& k, std::initializer_list<const Buffer*> b, const void* push, Vec3i n) {
  s.dispatch(k, b, push, groups_for(uint64_t(n.x), BUBBLES_LOCAL_3D_X), groups_for(uint64_t(n.y), BUBBLES_LOCAL_3D_Y),
             groups_for(uint64_t(n.z), BUBBLES_LOCAL_3D_Z));
}

}  // namespace

GridKernels::GridKernels(Context& ctx, const GridDesc& g)
    : ctx_(ctx),
      grid_(g),
      gg_(to_gpu(g)),
      sl_(ctx, "grid_advect_semi_lagrangian", 5, sizeof(GpuAdvect)),
      mac_(ctx, "grid_advect_maccormack", 7, sizeof(GpuAdvect)),
      enforce_(ctx, "grid_enforce_solid_velocity", 2, sizeof(GpuEnforceSolid)),
      ring_(ctx, "grid_extend_ring", 3, sizeof(GpuExtendRing)),
      known_(ctx, "grid_known_from_solid", 2, sizeof(GpuGridReduce)),
      forces_(ctx, "grid_apply_forces_partials", 4, sizeof(GpuApplyForces)),
      sum_final_(ctx, "grid_reduce_sum_final", 2, sizeof(GpuGridReduce)),
      max_speed_(ctx, "grid_max_speed_partials", 5, sizeof(GpuMaxSpeed)),
      max_final_(ctx, "grid_reduce_max_final", 2, sizeof(GpuGridReduce)),
      nonfinite_(ctx, "grid_count_nonfinite", 2, sizeof(GpuGridReduce)),
      volume_(ctx, "grid_level_set_volume_partials", 3, sizeof(GpuGridReduce)),
      add_scalar_(ctx, "grid_add_scalar", 1, sizeof(GpuVectorOp)),
      source_(ctx, "grid_apply_source", 1, sizeof(GpuSource)),
      phase_faces_(ctx, "grid_phase_faces", 3, sizeof(GpuSource)),
      select_(ctx, "grid_select_faces", 3, sizeof(GpuVectorOp)) {
  size_t most = DeviceField::count_of(g.res);
  for (int a = 0; a < 3; ++a) most = std::max(most, DeviceField::count_of(g.face_res(a)));
  partial_stride_ = chunks(most);
  partials_ = Buffer(ctx, size_t(3) * partial_stride_ * sizeof(double));
  ring_tmp_ = Buffer(ctx, std::max<size_t>(1, most) * sizeof(uint32_t));
  const size_t cells = std::max<size_t>(1, DeviceField::count_of(g.res));
  cell_known_a_ = Buffer(ctx, cells * sizeof(uint32_t));
  cell_known_b_ = Buffer(ctx, cells * sizeof(uint32_t));
}

void GridKernels::advect_one(Stream& s, const DeviceMac& vel, float dt, AdvectionScheme scheme, int axis,
                             const DeviceField& in, DeviceField& out, DeviceField& scratch,
                             const DeviceField* liquid_phi, const OpenBoundaryValue* outside) {
  const Vec3i n = axis < 0 ? grid_.res : grid_.face_res(axis);
  BUBBLES_CHECK(in.res == n && out.res == n);
  GpuAdvect p{};
  p.grid = gg_;
  p.axis = axis;
  p.dt = dt;
  if (outside) {
    p.use_outside = 1;
    p.outside_value = outside->value;
    for (int w = 0; w < 6; ++w) p.outside_walls.type[w] = int(outside->walls[size_t(w)]);
  }
  p.surface_band = kMacCormackSurfaceBand;
  if (scheme == AdvectionScheme::SemiLagrangian) {
    dispatch_3d(s, sl_, {&vel[0].buf, &vel[1].buf, &vel[2].buf, &in.buf, &out.buf}, &p, n);
    return;
  }
  BUBBLES_CHECK(scratch.res == n);
  // Selle et al. 2008, eqs. 5-7: forward step into scratch, then the corrected, clamped value.
  dispatch_3d(s, sl_, {&vel[0].buf, &vel[1].buf, &vel[2].buf, &in.buf, &scratch.buf}, &p, n);
  if (liquid_phi) {
    BUBBLES_CHECK(liquid_phi->res == grid_.res);
    p.use_liquid_phi = 1;
  }
  const Buffer* phi = liquid_phi ? &liquid_phi->buf : &in.buf;  // bound but unread without a level set
  dispatch_3d(s, mac_, {&vel[0].buf, &vel[1].buf, &vel[2].buf, &in.buf, &scratch.buf, &out.buf, phi}, &p, n);
}

void GridKernels::advect_velocity(Stream& s, const DeviceMac& vel, float dt, AdvectionScheme scheme,
                                  const DeviceMac& in, DeviceMac& out, DeviceMac& scratch,
                                  const DeviceField* liquid_phi) {
  for (int a = 0; a < 3; ++a) advect_one(s, vel, dt, scheme, a, in[a], out[a], scratch[a], liquid_phi, nullptr);
}

void GridKernels::advect_cell_field(Stream& s, const DeviceMac& vel, float dt, AdvectionScheme scheme,
                                    const DeviceField& in, DeviceField& out, DeviceField& scratch,
                                    const OpenBoundaryValue* outside) {
  advect_one(s, vel, dt, scheme, -1, in, out, scratch, nullptr, outside);
}

void GridKernels::enforce_solid_velocity(Stream& s, const DeviceSolids& solids, DeviceMac& u) {
  BUBBLES_CHECK(solids.solid.res == grid_.res);
  for (int a = 0; a < 3; ++a) {
    BUBBLES_CHECK(u[a].res == grid_.face_res(a));
    GpuEnforceSolid p{};
    p.grid = gg_;
    p.walls = solids.walls;
    p.axis = a;
    dispatch_3d(s, enforce_, {&u[a].buf, &solids.solid.buf}, &p, u[a].res);
  }
}

void GridKernels::extend_rings(Stream& s, DeviceField& f, Buffer& known, Buffer& other, int layers,
                               bool zero_unreached, bool result_in_known) {
  GpuExtendRing p{f.res.x, f.res.y, f.res.z, 0};
  Buffer* src = &known;
  Buffer* dst = &other;
  // Extend by rings (Bridson 2015 §4.4): ring l reads the mask after ring l-1 and writes
  // the next one (ping-pong); the last ring also zeroes what stays unreached.
  for (int l = 0; l < std::max(layers, zero_unreached ? 1 : 0); ++l) {
    p.mode = (l < layers ? BUBBLES_GRID_RING_EXTEND : 0u) |
             (zero_unreached && l == std::max(layers, 1) - 1 ? BUBBLES_GRID_RING_ZERO_UNREACHED : 0u);
    dispatch_3d(s, ring_, {&f.buf, src, dst}, &p, f.res);
    std::swap(src, dst);
  }
  // After an odd number of rings the mask lies in `other` (a zero-only pass leaves it unchanged).
  if (result_in_known && layers % 2 == 1) s.copy(other, known, f.count() * sizeof(uint32_t));
}

void GridKernels::extrapolate_velocity(Stream& s, DeviceMac& u, std::array<DeviceMask, 3>& valid, int layers) {
  for (int a = 0; a < 3; ++a) {
    BUBBLES_CHECK(u[a].res == grid_.face_res(a) && valid[size_t(a)].res == u[a].res);
    extend_rings(s, u[a], valid[size_t(a)].buf, ring_tmp_, layers, /*zero_unreached=*/true, /*result_in_known=*/true);
  }
}

void GridKernels::extrapolate_into_solids(Stream& s, const DeviceSolids& solids, DeviceField& field, int layers) {
  BUBBLES_CHECK(field.res == grid_.res && solids.solid.res == grid_.res);
  if (layers <= 0) return;
  const GpuGridReduce op = reduce_op(field.count_u32());
  s.dispatch(known_, {&solids.solid.buf, &cell_known_a_}, op, groups_for(field.count(), BUBBLES_LOCAL_1D));
  extend_rings(s, field, cell_known_a_, cell_known_b_, layers, /*zero_unreached=*/false, /*result_in_known=*/false);
}

void GridKernels::sum_final(Stream& s, uint32_t partials, uint32_t offset, uint32_t slot, double scale, Buffer& out,
                            uint32_t flags) {
  GpuGridReduce op = reduce_op(partials, offset, slot, scale);
  op.flags = flags;
  s.dispatch(sum_final_, {&partials_, &out}, op, 1);
}

void GridKernels::apply_forces(Stream& s, DeviceMac& u, DeviceMac& ext, Vec3f gravity, float dt, double face_mass,
                               float max_accel, Buffer& impulse3, Buffer& capped) {
  BUBBLES_CHECK(impulse3.bytes() >= 3 * sizeof(double) && capped.bytes() >= sizeof(uint32_t));
  s.fill(capped, 0u, sizeof(uint32_t));
  for (int a = 0; a < 3; ++a) {
    BUBBLES_CHECK(u[a].res == grid_.face_res(a) && ext[a].res == u[a].res);
    const uint32_t groups = chunks(u[a].count());
    GpuApplyForces op{};
    op.red = reduce_op(u[a].count_u32(), uint(a) * partial_stride_, 0, face_mass);
    op.red.a = dt;
    op.red.b = gravity[a];
    op.max_accel = max_accel;
    s.dispatch(forces_, {&u[a].buf, &ext[a].buf, &partials_, &capped}, op, groups);
    sum_final(s, groups, uint(a) * partial_stride_, uint(a), 1.0, impulse3);
  }
}

void GridKernels::max_speed(Stream& s, const DeviceMac& u, const DeviceField& phi, float near, Buffer& out) {
  BUBBLES_CHECK(phi.res == grid_.res && out.bytes() >= sizeof(double));
  GpuMaxSpeed p{};
  p.grid = gg_;
  p.red = reduce_op(phi.count_u32());
  p.red.a = near;
  const uint32_t groups = chunks(phi.count());
  s.dispatch(max_speed_, {&u[0].buf, &u[1].buf, &u[2].buf, &phi.buf, &partials_}, p, groups);
  s.dispatch(max_final_, {&partials_, &out}, reduce_op(groups), 1);
}

void GridKernels::count_nonfinite(Stream& s, const DeviceField& f, Buffer& out) {
  BUBBLES_CHECK(out.bytes() >= sizeof(uint32_t));
  s.fill(out, 0u, sizeof(uint32_t));
  s.dispatch(nonfinite_, {&f.buf, &out}, reduce_op(f.count_u32()), chunks(f.count()));
}

void GridKernels::count_nonfinite(Stream& s, const DeviceMac& u, Buffer& out) {
  BUBBLES_CHECK(out.bytes() >= sizeof(uint32_t));
  s.fill(out, 0u, sizeof(uint32_t));
  for (int a = 0; a < 3; ++a) s.dispatch(nonfinite_, {&u[a].buf, &out}, reduce_op(u[a].count_u32()), chunks(u[a].count()));
}

void GridKernels::level_set_volume(Stream& s, const DeviceField& phi, const DeviceMask* solid, Buffer& out,
                                   uint32_t slot) {
  BUBBLES_CHECK(out.bytes() >= (slot + 1) * sizeof(double));
  if (solid) BUBBLES_CHECK(solid->res == phi.res);
  GpuGridReduce op = reduce_op(phi.count_u32());
  op.a = kHeavisideHalfWidthCells * grid_.dx;
  op.flags = (solid ? 1u : 0u) | kCpuOrder;
  const uint32_t groups = chunks(phi.count());
  s.dispatch(volume_, {&phi.buf, solid ? &solid->buf : &phi.buf, &partials_}, op, groups);
  sum_final(s, groups, 0, slot, double(grid_.cell_volume()), out, kCpuOrder);
}

void GridKernels::interface_area(Stream& s, const DeviceField& phi, const DeviceMask* solid, Buffer& out,
                                 uint32_t slot) {
  BUBBLES_CHECK(out.bytes() >= (slot + 1) * sizeof(double));
  if (solid) BUBBLES_CHECK(solid->res == phi.res);
  GpuGridReduce op = reduce_op(phi.count_u32(), partial_stride_);
  op.a = kHeavisideHalfWidthCells * grid_.dx;
  op.b = grid_.cell_volume();  // per element, as the CPU multiplies
  op.flags = (solid ? 1u : 0u) | 2u | kCpuOrder;
  const uint32_t groups = chunks(phi.count());
  s.dispatch(volume_, {&phi.buf, solid ? &solid->buf : &phi.buf, &partials_}, op, groups);
  sum_final(s, groups, partial_stride_, slot, 1.0, out, kCpuOrder);
}

struct GridKernels::TwoPhaseScratch {
  DeviceMac side_vel, side_out, scratch;
  std::array<DeviceMask, 3> keep, side;
  DeviceField neg_phi;
  TwoPhaseScratch(Context& ctx, const GridDesc& g)
      : side_vel(ctx, g), side_out(ctx, g), scratch(ctx, g), neg_phi(ctx, g.res) {
    for (int a = 0; a < 3; ++a) {
      keep[size_t(a)] = DeviceMask(ctx, g.face_res(a));
      side[size_t(a)] = DeviceMask(ctx, g.face_res(a));
    }
  }
};

GridKernels::~GridKernels() = default;

void GridKernels::advect_two_phase_velocity(Stream& s, const DeviceMac& vel, float dt, AdvectionScheme scheme,
                                            const DeviceField& phi, const DeviceSolids& solids, DeviceMac& out) {
  if (!two_phase_) two_phase_ = std::make_unique<TwoPhaseScratch>(ctx_, grid_);
  TwoPhaseScratch& t = *two_phase_;
  // -phi once: MacCormack's fallback band seen from the air.
  s.dispatch(select_, {&phi.buf, &phi.buf, &t.neg_phi.buf}, GpuVectorOp{phi.count_u32(), 0.0f, 1.0f, 0},
             groups_for(phi.count(), BUBBLES_LOCAL_1D));
  for (int liquid = 1; liquid >= 0; --liquid) {
    GpuSource p{};
    p.grid = gg_;
    p.kind = liquid;
    for (int a = 0; a < 3; ++a) {
      s.copy(vel[a].buf, t.side_vel[a].buf);
      p.axis = a;
      s.dispatch(phase_faces_, {&phi.buf, &t.keep[size_t(a)].buf, &t.side[size_t(a)].buf}, p,
                 groups_for(vel[a].count(), BUBBLES_LOCAL_1D));
    }
    extrapolate_velocity(s, t.side_vel, t.side, kTwoPhaseSideLayers);
    enforce_solid_velocity(s, solids, t.side_vel);
    advect_velocity(s, vel, dt, scheme, t.side_vel, t.side_out, t.scratch, liquid ? &phi : &t.neg_phi);
    for (int a = 0; a < 3; ++a)
      s.dispatch(select_, {&t.side_out[a].buf, &t.keep[size_t(a)].buf, &out[a].buf},
                 GpuVectorOp{out[a].count_u32(), 0.0f, 0.0f, 0}, groups_for(out[a].count(), BUBBLES_LOCAL_1D));
  }
}

void GridKernels::add_scalar(Stream& s, DeviceField& f, float shift) {
  s.dispatch(add_scalar_, {&f.buf}, GpuVectorOp{f.count_u32(), shift, 0.0f, 0}, groups_for(f.count(), BUBBLES_LOCAL_1D));
}

void GridKernels::apply_source(Stream& s, const Shape& region, Vec3f velocity, DeviceField& phi, DeviceMac& u) {
  GpuSource p{};
  p.grid = gg_;
  p.kind = region.kind == Shape::Kind::Sphere ? BUBBLES_SHAPE_SPHERE
                                              : (region.kind == Shape::Kind::Capsule ? BUBBLES_SHAPE_CAPSULE : BUBBLES_SHAPE_BOX);
  p.ax = region.a.x, p.ay = region.a.y, p.az = region.a.z;
  p.bx = region.b.x, p.by = region.b.y, p.bz = region.b.z;
  p.radius = region.radius;
  p.axis = -1;
  s.dispatch(source_, {&phi.buf}, p, groups_for(phi.count(), BUBBLES_LOCAL_1D));
  for (int a = 0; a < 3; ++a) {
    p.axis = a;
    p.value = velocity[a];
    s.dispatch(source_, {&u[a].buf}, p, groups_for(u[a].count(), BUBBLES_LOCAL_1D));
  }
}

}  // namespace bubbles::gpu
