#include "sim/vulkan/sph/sph_bubble_substep.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "sim/core/error.h"
#include "sim/sph/bubble_forces.h"

namespace bubbles::gpu {
namespace {

constexpr double kPi = 3.14159265358979323846;

void split_double(double d, uint& lo, uint& hi) {
  uint64_t bits = 0;
  std::memcpy(&bits, &d, sizeof bits);
  lo = uint(bits & 0xffffffffu);
  hi = uint(bits >> 32);
}

uint32_t groups1d(uint64_t n) { return std::max<uint32_t>(1, groups_for(n, BUBBLES_LOCAL_1D)); }

}  // namespace

DeviceVorticity::DeviceVorticity(Context& ctx, const GridDesc& g) {
  Stream s(ctx);
  for (auto& c : comp) {
    c = DeviceField(ctx, g.res);
    s.fill(c.buf, 0u);
  }
  s.submit();
}

void DeviceVorticity::download(std::array<Array3f, 3>& w) const {
  for (int a = 0; a < 3; ++a) comp[size_t(a)].download(w[size_t(a)]);
}

std::array<double, BUBBLES_RCONST_DOUBLES> bubble_radius_constants(float r, const BubblePreset& pr) {
  std::array<double, BUBBLES_RCONST_DOUBLES> c{};
  const DragKEvaluator drag_k(pr);
  c[BUBBLES_RCONST_SHAPE_CD] = drag_k.shape_cd(r);
  if (pr.buoyancy_on && pr.buoyancy_mode == BuoyancyMode::kTerminal) {
    const double u_t = terminal_speed_for_radius(r, pr);
    c[BUBBLES_RCONST_UT] = u_t;
    // bubble_system.cpp's terminal_drag term (float of the double product).
    if (pr.drag_on) c[BUBBLES_RCONST_DRAG_UT] = double(float(drag_k(r, u_t) * double(r) * r * u_t * u_t));
  }
  c[BUBBLES_RCONST_MASS] = double(effective_mass(r, pr));
  c[BUBBLES_RCONST_VOLUME] = double(bubble_volume(r));
  c[BUBBLES_RCONST_DIAMETER] = 2.0 * double(r);
  return c;
}

DeviceBubbleSubstep::DeviceBubbleSubstep(Context& ctx, const GridDesc& g, const BubbleSystemSettings& s)
    : ctx_(ctx),
      g_(g),
      set_(s),
      k_sample_(ctx, "sph_bubble_sample", 10, sizeof(GpuBubblePass)),
      k_vort_(ctx, "sph_bubble_vorticity", 6, sizeof(GpuBubbleBox)),
      k_vort_sample_(ctx, "sph_bubble_vorticity_sample", 8, sizeof(GpuBubblePass)),
      k_integrate_(ctx, "sph_bubble_integrate", 16, sizeof(GpuBubbleIntegrate)),
      k_move_(ctx, "sph_bubble_move", 9, sizeof(GpuBubblePass)),
      k_pop_(ctx, "sph_bubble_pop", 10, sizeof(GpuBubblePass)),
      k_begin_(ctx, "sph_bubble_begin_step", 2, sizeof(GpuBubbleScan)),
      k_max_speed_(ctx, "sph_bubble_max_speed", 5, sizeof(GpuBubbleScan)),
      k_prepare_(ctx, "sph_bubble_reaction_prepare", 13, sizeof(GpuBubbleReaction)),
      k_boxsum_(ctx, "sph_bubble_bin_boxsum", 2, sizeof(GpuBubbleReaction)),
      k_gather_(ctx, "sph_bubble_reaction_gather", 10, sizeof(GpuBubbleReaction)),
      k_apply_(ctx, "sph_bubble_reaction_apply", 2, sizeof(GpuBubbleReaction)),
      k_totals_(ctx, "sph_bubble_sum_totals", 2, sizeof(GpuBubbleScan)),
      k_compact_(ctx, "sph_bubble_compact", 4, sizeof(GpuBubbleScan)),
      k_clamp_(ctx, "sph_bubble_clamp", 6, sizeof(GpuBubblePass)),
      k_gather_order_(ctx, "sph_bubble_gather", 3, sizeof(GpuBubbleScan)),
      bins_(ctx),
      scan_(ctx),
      counters_(ctx, BUBBLES_COUNTERS * sizeof(uint32_t)),
      totals_sum_(ctx, 6 * sizeof(double)),
      dummy_(ctx, 64) {
  const size_t cells = size_t(g.res.volume());
  near_a_ = Buffer(ctx, cells * sizeof(uint32_t));
  near_b_ = Buffer(ctx, cells * sizeof(uint32_t));
  for (int a = 0; a < 3; ++a) impulse_[size_t(a)] = Buffer(ctx, size_t(g.face_res(a).volume()) * sizeof(double));
  Stream st(ctx);
  st.fill(counters_, 0u);
  st.fill(dummy_, 0u);
  st.submit();
  configure_reactions(nullptr);
  reserve(1024);
}

Buffer& DeviceBubbleSubstep::sized(Buffer& b, size_t bytes) {
  bytes = std::max<size_t>(bytes, 16);
  if (!b || b.bytes() < bytes) b = Buffer(ctx_, bytes);
  return b;
}

void DeviceBubbleSubstep::reserve(uint32_t cap) {
  if (cap <= capacity_ && ids_) return;
  const uint32_t want = std::max<uint32_t>({cap, 2 * capacity_, 1024u});
  auto grow = [&](Buffer& b, size_t bytes_per) {
    Buffer nb(ctx_, size_t(want) * bytes_per);
    if (b && capacity_) {
      std::vector<uint8_t> tmp(size_t(capacity_) * bytes_per);
      b.download(tmp.data(), tmp.size());
      nb.upload(tmp.data(), tmp.size());
    }
    b = std::move(nb);
  };
  grow(ids_, sizeof(uint32_t));
  grow(scratch_, BUBBLES_SCRATCH_FLOATS * sizeof(float));
  grow(trail_, sizeof(GpuOwnTrail));
  grow(rconst_, BUBBLES_RCONST_DOUBLES * sizeof(double));
  capacity_ = want;
  const size_t n = want;
  tmp1_ = Buffer(ctx_, n * sizeof(uint32_t));
  tmp_ids_ = Buffer(ctx_, n * sizeof(uint32_t));
  tmp_scratch_ = Buffer(ctx_, n * BUBBLES_SCRATCH_FLOATS * sizeof(float));
  tmp_trail_ = Buffer(ctx_, n * sizeof(GpuOwnTrail));
  tmp_rconst_ = Buffer(ctx_, n * BUBBLES_RCONST_DOUBLES * sizeof(double));
  keep_ = Buffer(ctx_, n * sizeof(uint32_t));
  offset_ = Buffer(ctx_, n * sizeof(uint32_t));
  for (Buffer& c : base_) c = Buffer(ctx_, n * sizeof(float));
  coef_ = Buffer(ctx_, n * 3 * sizeof(double));
  mode_ = Buffer(ctx_, n * 3 * sizeof(uint32_t));
  totals_ = Buffer(ctx_, n * 6 * sizeof(double));
  totals_partial_ = Buffer(ctx_, (n / BUBBLES_REDUCE_CHUNK + 1) * 6 * sizeof(double));
}

void DeviceBubbleSubstep::set_radius_constants(uint32_t first, std::span<const float> radii) {
  if (radii.empty()) return;
  BUBBLES_CHECK_LE(size_t(first) + radii.size(), size_t(capacity_));
  std::vector<double> c(radii.size() * BUBBLES_RCONST_DOUBLES);
  for (size_t k = 0; k < radii.size(); ++k) {
    const auto r = bubble_radius_constants(radii[k], set_.preset);
    std::copy(r.begin(), r.end(), c.begin() + ptrdiff_t(k * BUBBLES_RCONST_DOUBLES));
  }
  rconst_.upload(c.data(), c.size() * sizeof(double), size_t(first) * BUBBLES_RCONST_DOUBLES * sizeof(double));
}

void DeviceBubbleSubstep::upload_bubbles(DeviceBubbles& b, const BubbleParticles& p, std::span<const uint32_t> ids) {
  BUBBLES_CHECK(ids.empty() || ids.size() == p.size());
  b.upload(ctx_, p);
  reserve(b.capacity);
  const size_t n = p.size();
  if (n == 0) return;
  std::vector<uint32_t> id(n);
  for (size_t k = 0; k < n; ++k) id[k] = ids.empty() ? uint32_t(k) : ids[k];
  ids_.upload(id.data(), n * sizeof(uint32_t));
  const std::vector<float> zero_s(n * BUBBLES_SCRATCH_FLOATS, 0.0f);
  scratch_.upload(zero_s.data(), zero_s.size() * sizeof(float));
  const std::vector<GpuOwnTrail> zero_t(n, GpuOwnTrail{});
  trail_.upload(zero_t.data(), n * sizeof(GpuOwnTrail));
  set_radius_constants(0, p.radius);
}

void DeviceBubbleSubstep::begin_grid_step(Stream& s, uint32_t n) {
  if (n == 0) return;
  s.dispatch(k_begin_, {&scratch_, &trail_}, GpuBubbleScan{n, 0, 0, 0}, groups1d(n));
}

void DeviceBubbleSubstep::interpolate_velocity(Stream& s, const DeviceMac& u, const DeviceBubbles& b) {
  if (b.count == 0) return;
  BUBBLES_CHECK_LE(b.capacity, capacity_);
  GpuBubblePass p{};
  p.grid = to_gpu(g_);
  p.n = b.count;
  p.flags = set_.water_feedback ? 1u : 0u;
  const float rho_w = float(set_.preset.fluid.rho_w);
  split_double(1.0 / (double(rho_w) * double(g_.dx) * g_.dx * g_.dx), p.d_lo, p.d_hi);
  s.dispatch(k_sample_,
             {&b[BubbleField::X], &b[BubbleField::Y], &b[BubbleField::Z], &u[0].buf, &u[1].buf, &u[2].buf, &impulse_[0],
              &impulse_[1], &impulse_[2], &scratch_},
             p, groups1d(b.count));
}

void DeviceBubbleSubstep::compute_vorticity(Stream& s, const DeviceMac& u, DeviceVorticity& w, Vec3i lo, Vec3i hi) {
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(lo[a], 0);
    hi[a] = std::min(hi[a], g_.res[a] - 1);
    if (hi[a] < lo[a]) return;
  }
  GpuBubbleBox p{};
  p.grid = to_gpu(g_);
  for (int a = 0; a < 3; ++a) p.lo[a] = lo[a], p.hi[a] = hi[a];
  const Vec3i box = hi - lo + Vec3i{1, 1, 1};
  s.dispatch(k_vort_, {&u[0].buf, &u[1].buf, &u[2].buf, &w.comp[0].buf, &w.comp[1].buf, &w.comp[2].buf}, p,
             groups_for(uint32_t(box.x), BUBBLES_LOCAL_3D_X), groups_for(uint32_t(box.y), BUBBLES_LOCAL_3D_Y),
             groups_for(uint32_t(box.z), BUBBLES_LOCAL_3D_Z));
}

void DeviceBubbleSubstep::compute_vorticity(Stream& s, const DeviceMac& u, DeviceVorticity& w) {
  compute_vorticity(s, u, w, Vec3i{0, 0, 0}, g_.res - Vec3i{1, 1, 1});
}

void DeviceBubbleSubstep::interpolate_vorticity(Stream& s, const DeviceVorticity& w, const DeviceBubbles& b,
                                                Buffer* omega_xyz) {
  if (b.count == 0) return;
  if (omega_xyz) BUBBLES_CHECK_GE(omega_xyz->bytes(), size_t(b.count) * 3 * sizeof(float));
  GpuBubblePass p{};
  p.grid = to_gpu(g_);
  p.n = b.count;
  p.flags = omega_xyz ? 1u : 0u;
  s.dispatch(k_vort_sample_,
             {&b[BubbleField::X], &b[BubbleField::Y], &b[BubbleField::Z], &w.comp[0].buf, &w.comp[1].buf,
              &w.comp[2].buf, &scratch_, omega_xyz ? omega_xyz : &dummy_},
             p, groups1d(b.count));
}

float DeviceBubbleSubstep::max_speed_now(Stream& s, const DeviceBubbles& b) {
  s.fill(counters_, 0u, sizeof(uint32_t), BUBBLES_COUNTER_SMAX * sizeof(uint32_t));
  if (b.count)
    s.dispatch(k_max_speed_, {&b[BubbleField::VX], &b[BubbleField::VY], &b[BubbleField::VZ], &scratch_, &counters_},
               GpuBubbleScan{b.count, 0, 0, 0}, groups1d(b.count));
  s.submit();
  uint32_t bits = 0;
  counters_.download(&bits, sizeof bits, BUBBLES_COUNTER_SMAX * sizeof(uint32_t));
  float v = 0;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

void DeviceBubbleSubstep::integrate(Stream& s, DeviceBubbles& b, float dt, uint64_t step, const Buffer* others) {
  if (b.count == 0) return;
  BUBBLES_CHECK_LE(b.capacity, capacity_);
  const BubblePreset& pr = set_.preset;
  GpuBubbleIntegrate p{};
  p.grid = to_gpu(g_);
  p.n = b.count;
  uint f = 0;
  if (pr.drag_on) f |= BUBBLES_INT_DRAG;
  if (pr.drag_law == DragLaw::kConstant) f |= BUBBLES_INT_DRAG_CONSTANT;
  if (pr.water == WaterKind::kClean) f |= BUBBLES_INT_CLEAN;
  if (pr.lift_on) f |= BUBBLES_INT_LIFT;
  if (pr.buoyancy_on) f |= BUBBLES_INT_BUOYANCY;
  if (pr.buoyancy_mode == BuoyancyMode::kTerminal) f |= BUBBLES_INT_TERMINAL;
  if (pr.disturbance_on) f |= BUBBLES_INT_DISTURBANCE;
  if (set_.water_feedback) f |= BUBBLES_INT_FEEDBACK;
  if (set_.water_feedback && set_.self_induced_correction) f |= BUBBLES_INT_SELF;
  if (set_.max_slip_speed > 0.0f && std::isfinite(set_.max_slip_speed)) f |= BUBBLES_INT_SLIP_CAP;
  if (others != nullptr) f |= BUBBLES_INT_HAVE_OTHERS;
  p.flags = f;
  p.dt = dt;
  p.inv_cell_mass = float(1.0 / (double(pr.fluid.rho_w) * double(g_.dx) * g_.dx * g_.dx));
  p.k_lift = pr.lift_k();
  p.slip_max = set_.max_slip_speed;
  p.k_t = pr.terminal_rate;
  p.dist_accel = pr.disturbance_accel;
  p.drho = float(pr.fluid.rho_w) - float(pr.fluid.rho_a);
  p.drag_k = pr.drag_k;
  const Vec3f up = normalize(-pr.fluid.gravity);
  for (int a = 0; a < 3; ++a) p.up[a] = up[a], p.gravity[a] = pr.fluid.gravity[a];
  p.seed_lo = uint(set_.seed & 0xffffffffu);
  p.seed_hi = uint(set_.seed >> 32);
  p.step_lo = uint(step & 0xffffffffu);
  p.step_hi = uint(step >> 32);
  split_double(pr.fluid.rho_w / pr.fluid.mu_w, p.re_lo, p.re_hi);
  split_double(0.5 * pr.fluid.rho_w * kPi, p.kcd_lo, p.kcd_hi);
  s.dispatch(k_integrate_,
             {&b[BubbleField::X], &b[BubbleField::Y], &b[BubbleField::Z], &b[BubbleField::VX], &b[BubbleField::VY],
              &b[BubbleField::VZ], &b[BubbleField::Radius], &b[BubbleField::FX], &b[BubbleField::FY],
              &b[BubbleField::FZ], &scratch_, &trail_, &rconst_, &ids_, others ? others : &dummy_, &counters_},
             p, groups1d(b.count));
}

void DeviceBubbleSubstep::move(Stream& s, DeviceBubbles& b, const DeviceSolids& solid, float dt) {
  if (b.count == 0) return;
  GpuBubblePass p{};
  p.grid = to_gpu(g_);
  p.n = b.count;
  p.dt = dt;
  p.flags = solid.solid.count() == size_t(g_.res.volume()) ? 1u : 0u;
  s.dispatch(k_move_,
             {&b[BubbleField::X], &b[BubbleField::Y], &b[BubbleField::Z], &b[BubbleField::VX], &b[BubbleField::VY],
              &b[BubbleField::VZ], &b[BubbleField::Radius], p.flags ? &solid.solid.buf : &dummy_, &counters_},
             p, groups1d(b.count));
}

void DeviceBubbleSubstep::configure_reactions(const SolidBoundary* solid) {
  masked_ = solid != nullptr;
  for (int a = 0; a < 3; ++a) {
    const Vec3i fr = g_.face_res(a);
    if (!masked_) {
      mask_[size_t(a)] = Buffer();
      continue;
    }
    std::vector<uint32_t> m(size_t(fr.volume()));
    for (int k = 0; k < fr.z; ++k)
      for (int j = 0; j < fr.y; ++j)
        for (int i = 0; i < fr.x; ++i)
          m[size_t(i) + size_t(fr.x) * (size_t(j) + size_t(fr.y) * size_t(k))] = solid->face_blocked(g_, a, i, j, k) ? 1u : 0u;
    mask_[size_t(a)] = Buffer::from<uint32_t>(ctx_, m);
  }
  Stream s(ctx_);
  reset_reactions(s);
  s.submit();
}

void DeviceBubbleSubstep::reset_reactions(Stream& s) {
  for (Buffer& j : impulse_) s.fill(j, 0u);
  s.fill(totals_sum_, 0u);
  s.fill(counters_, 0u);
}

void DeviceBubbleSubstep::bin(Stream& s, const DeviceBubbles& b) {
  // Bubbles by the simulation cell of their stencil base: SPH-PAIR's counting sort over
  // the base cells' centres (floor((centre - o) / dx) is the cell index exactly), sorted
  // ascending within a cell (crowded cells included).
  const uint32_t cells = uint32_t(g_.res.volume());
  bins_.build(s, base_[0], base_[1], base_[2], b.count, g_.origin, g_.dx, g_.res);
  // Neighbourhood counts (3x3x3 box sum, separable): starts -> a (x) -> b (y) -> a (z).
  GpuBubbleReaction op{};
  op.grid = to_gpu(g_);
  op.n = cells;
  const Buffer* src[3] = {&bins_.cell_start, &near_a_, &near_b_};
  Buffer* dst[3] = {&near_a_, &near_b_, &near_a_};
  for (int a = 0; a < 3; ++a) {
    op.axis = a;
    op.masked = a == 0 ? 1u : 0u;  // pass 1 reads counts as cell_start differences
    s.dispatch(k_boxsum_, {src[a], dst[a]}, op, groups1d(cells));
  }
}

void DeviceBubbleSubstep::add_reaction_impulses(Stream& s, const DeviceBubbles& b, float dt) {
  if (b.count == 0) return;
  GpuBubbleReaction op{};
  op.grid = to_gpu(g_);
  op.n = b.count;
  op.masked = masked_ ? 1u : 0u;
  op.stride = BUBBLES_SCRATCH_FLOATS;
  op.offset = BUBBLES_SCRATCH_J;
  op.dt = dt;
  const Buffer* m[3];
  for (int a = 0; a < 3; ++a) m[a] = masked_ ? &mask_[size_t(a)] : &dummy_;
  s.dispatch(k_prepare_,
             {&b[BubbleField::X], &b[BubbleField::Y], &b[BubbleField::Z], &scratch_, m[0], m[1], m[2], &base_[0],
              &base_[1], &base_[2], &coef_, &mode_, &totals_},
             op, groups1d(b.count));
  // Totals: chunk partials, then added to the running sums (fixed trees, double).
  const uint32_t chunks = std::max<uint32_t>(1, (b.count + BUBBLES_REDUCE_CHUNK - 1) / BUBBLES_REDUCE_CHUNK);
  s.dispatch(k_totals_, {&totals_, &totals_partial_}, GpuBubbleScan{b.count, 0, 0, 0}, chunks);
  s.dispatch(k_totals_, {&totals_partial_, &totals_sum_}, GpuBubbleScan{chunks, 0, 1, 0}, 1);
  bin(s, b);
  for (int a = 0; a < 3; ++a) {
    const uint32_t faces = uint32_t(g_.face_res(a).volume());
    op.n = faces;
    op.axis = a;
    s.dispatch(k_gather_,
               {&b[BubbleField::X], &b[BubbleField::Y], &b[BubbleField::Z], m[a], &coef_, &mode_, &bins_.cell_start,
                &bins_.sorted, &impulse_[size_t(a)], &near_a_},
               op, groups1d(faces));
  }
}

void DeviceBubbleSubstep::apply_reactions(Stream& s, DeviceMac& accel, float dt_grid, float rho) {
  GpuBubbleReaction op{};
  op.grid = to_gpu(g_);
  split_double(1.0 / (double(rho) * double(g_.cell_volume()) * double(dt_grid)), op.d_lo, op.d_hi);
  for (int a = 0; a < 3; ++a) {
    op.n = uint32_t(g_.face_res(a).volume());
    op.axis = a;
    s.dispatch(k_apply_, {&impulse_[size_t(a)], &accel[a].buf}, op, groups1d(op.n));
  }
}

std::array<double, 6> DeviceBubbleSubstep::reaction_totals(Stream& s) {
  s.submit();
  std::array<double, 6> t{};
  totals_sum_.download(t.data(), sizeof t);
  return t;
}

void DeviceBubbleSubstep::flag_popped(Stream& s, const DeviceBubbles& b, const DeviceField& phi) {
  if (b.count == 0) return;
  GpuBubblePass p{};
  p.grid = to_gpu(g_);
  p.n = b.count;
  s.dispatch(k_pop_,
             {&b[BubbleField::X], &b[BubbleField::Y], &b[BubbleField::Z], &b[BubbleField::VX], &b[BubbleField::VY],
              &b[BubbleField::VZ], &rconst_, &phi.buf, &scratch_, &keep_},
             p, groups1d(b.count));
}

void DeviceBubbleSubstep::compact_buffer(Stream& s, Buffer& data, Buffer& tmp, uint32_t n, uint32_t stride) {
  s.dispatch(k_compact_, {&keep_, &offset_, &data, &tmp}, GpuBubbleScan{n, stride, 0, 0}, groups1d(n));
  std::swap(data, tmp);  // the recorded commands keep their handles; later ones see the compacted data
}

uint32_t DeviceBubbleSubstep::remove_flagged(Stream& s, DeviceBubbles& b) {
  if (b.count == 0) return 0;
  const uint32_t n = b.count;
  // offset = exclusive scan of keep (the same scan as the neighbour grid's).
  s.copy(keep_, offset_, size_t(n) * sizeof(uint32_t));
  scan_.exclusive(s, offset_, n);
  // tmp1_ must match the DeviceBubbles buffers' size to be swapped with them.
  if (tmp1_.bytes() != b.field[0].bytes()) tmp1_ = Buffer(ctx_, b.field[0].bytes());
  for (Buffer& f : b.field) compact_buffer(s, f, tmp1_, n, 1);
  compact_buffer(s, ids_, tmp_ids_, n, 1);
  compact_buffer(s, scratch_, tmp_scratch_, n, BUBBLES_SCRATCH_FLOATS);
  compact_buffer(s, trail_, tmp_trail_, n, BUBBLES_TRAIL_WORDS);
  compact_buffer(s, rconst_, tmp_rconst_, n, 2 * BUBBLES_RCONST_DOUBLES);
  s.submit();
  uint32_t c[BUBBLES_COUNTERS] = {};
  counters_.download(c, sizeof c);
  uint32_t last_offset = 0, last_keep = 0;  // kept = offset[n-1] + keep[n-1]
  offset_.download(&last_offset, sizeof last_offset, size_t(n - 1) * sizeof(uint32_t));
  keep_.download(&last_keep, sizeof last_keep, size_t(n - 1) * sizeof(uint32_t));
  b.count = last_offset + last_keep;
  if (c[BUBBLES_COUNTER_NONFINITE] != 0)
    throw NumericalError("bubbles (device): " + std::to_string(c[BUBBLES_COUNTER_NONFINITE]) +
                         " non-finite bubble states after a move");
  return n - b.count;
}

void DeviceBubbleSubstep::append_bubbles(DeviceBubbles& b, const BubbleParticles& p, std::span<const uint32_t> ids) {
  const size_t k = p.size();
  BUBBLES_CHECK_EQ(ids.size(), k);
  if (k == 0) return;
  const uint32_t first = b.count;
  b.reserve(ctx_, uint32_t(first + k));
  reserve(b.capacity);
  const std::vector<float>* src[kBubbleFields] = {&p.x,  &p.y,      &p.z,    &p.vx,       &p.vy, &p.vz, &p.radius,
                                                   &p.mass, &p.density, &p.pressure, &p.fx, &p.fy, &p.fz};
  for (int f = 0; f < kBubbleFields; ++f)
    b.field[size_t(f)].upload(src[f]->data(), k * sizeof(float), size_t(first) * sizeof(float));
  ids_.upload(ids.data(), k * sizeof(uint32_t), size_t(first) * sizeof(uint32_t));
  const std::vector<float> zero_s(k * BUBBLES_SCRATCH_FLOATS, 0.0f);
  scratch_.upload(zero_s.data(), zero_s.size() * sizeof(float), size_t(first) * BUBBLES_SCRATCH_FLOATS * sizeof(float));
  const std::vector<GpuOwnTrail> zero_t(k, GpuOwnTrail{});
  trail_.upload(zero_t.data(), k * sizeof(GpuOwnTrail), size_t(first) * sizeof(GpuOwnTrail));
  b.count = uint32_t(first + k);
  set_radius_constants(first, p.radius);
}

void DeviceBubbleSubstep::clamp_and_flag_solid(Stream& s, DeviceBubbles& b, const DeviceSolids& solid) {
  if (b.count == 0) return;
  GpuBubblePass p{};
  p.grid = to_gpu(g_);
  p.n = b.count;
  p.flags = solid.solid.count() == size_t(g_.res.volume()) ? 1u : 0u;
  s.dispatch(k_clamp_,
             {&b[BubbleField::X], &b[BubbleField::Y], &b[BubbleField::Z], &b[BubbleField::Radius],
              p.flags ? &solid.solid.buf : &dummy_, &keep_},
             p, groups1d(b.count));
}

void DeviceBubbleSubstep::gather_buffer(Stream& s, const Buffer& order, Buffer& data, Buffer& tmp, uint32_t n,
                                        uint32_t stride) {
  s.dispatch(k_gather_order_, {&order, &data, &tmp}, GpuBubbleScan{n, stride, 0, 0}, groups1d(n));
  std::swap(data, tmp);  // as compact_buffer: later commands see the reordered data
}

void DeviceBubbleSubstep::reorder(Stream& s, DeviceBubbles& b, const Buffer& order) {
  if (b.count == 0) return;
  const uint32_t n = b.count;
  if (tmp1_.bytes() != b.field[0].bytes()) tmp1_ = Buffer(ctx_, b.field[0].bytes());
  for (Buffer& f : b.field) gather_buffer(s, order, f, tmp1_, n, 1);
  gather_buffer(s, order, ids_, tmp_ids_, n, 1);
  gather_buffer(s, order, scratch_, tmp_scratch_, n, BUBBLES_SCRATCH_FLOATS);
  gather_buffer(s, order, trail_, tmp_trail_, n, BUBBLES_TRAIL_WORDS);
  gather_buffer(s, order, rconst_, tmp_rconst_, n, 2 * BUBBLES_RCONST_DOUBLES);
}

}  // namespace bubbles::gpu
