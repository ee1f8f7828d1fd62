#include "sim/vulkan/levelset/device_particle_level_set.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "sim/core/error.h"
#include "sim/levelset/level_set.h"

namespace bubbles::gpu {

DeviceParticleLevelSet::DeviceParticleLevelSet(Context& ctx, const ParticleLevelSet& host)
    : ctx_(ctx),
      grid_(host.grid()),
      pls_(host.params()),
      prefix_(ctx),
      binning_(ctx),
      advect_(ctx, "levelset_pls_advect", 7, sizeof(GpuPlsParams)),
      compact_(ctx, "levelset_pls_compact", 13, sizeof(GpuPlsParams)),
      escape_flags_(ctx, "levelset_pls_escape_flags", 7, sizeof(GpuPlsParams)),
      correct_keys_(ctx, "levelset_pls_correct_keys", 7, sizeof(GpuPlsParams)),
      correct_gather_(ctx, "levelset_pls_correct_gather", 8, sizeof(GpuPlsParams)),
      adjust_radii_(ctx, "levelset_pls_adjust_radii", 6, sizeof(GpuPlsParams)),
      reseed_keys_(ctx, "levelset_pls_reseed_keys", 8, sizeof(GpuPlsReseedParams)),
      reseed_trim_(ctx, "levelset_pls_reseed_trim", 7, sizeof(GpuPlsReseedParams)),
      reseed_seed_(ctx, "levelset_pls_reseed_seed", 8, sizeof(GpuPlsReseedParams)),
      reseed_append_(ctx, "levelset_pls_reseed_append", 12, sizeof(GpuPlsReseedParams)),
      reseed_cell_keys_(ctx, "levelset_pls_reseed_cell_keys", 5, sizeof(GpuPlsReseedParams)),
      reseed_gather_(ctx, "levelset_pls_reseed_gather", 12, sizeof(GpuPlsReseedParams)) {
  ppc_ = host.particles_per_cell();
  upload(host);
}

DeviceParticleLevelSet::Soa DeviceParticleLevelSet::allocate_soa(uint32_t capacity) const {
  const size_t bytes = size_t(std::max<uint32_t>(capacity, 1)) * 4;
  Soa v;
  v.x = Buffer(ctx_, bytes);
  v.y = Buffer(ctx_, bytes);
  v.z = Buffer(ctx_, bytes);
  v.r = Buffer(ctx_, bytes);
  v.s = Buffer(ctx_, bytes);
  return v;
}

void DeviceParticleLevelSet::allocate_scratch() {
  flags_ = Buffer(ctx_, size_t(capacity_) * 4);
  keys_ = Buffer(ctx_, size_t(capacity_) * 4);
  scan_ = Buffer(ctx_, (size_t(capacity_) + 1) * 4);
  escaped_ = Buffer(ctx_, size_t(capacity_) * sizeof(GpuEscapedParticle));
}

void DeviceParticleLevelSet::upload(const ParticleLevelSet& host) {
  BUBBLES_CHECK(host.grid().res == grid_.res);
  const ParticleLevelSet::State& st = host.state();
  BUBBLES_CHECK_LT(st.x.size(), size_t(1) << 32);
  n_ = uint32_t(st.x.size());
  seed_ = st.seed;
  generation_ = st.generation;
  if (n_ > capacity_ || !a_.x) {
    capacity_ = std::max<uint32_t>(n_, 1);
    a_ = allocate_soa(capacity_);
    b_ = allocate_soa(capacity_);
    allocate_scratch();
  }
  if (n_ == 0) return;
  const size_t bytes = size_t(n_) * 4;
  a_.x.upload(st.x.data(), bytes);
  a_.y.upload(st.y.data(), bytes);
  a_.z.upload(st.z.data(), bytes);
  a_.r.upload(st.radius.data(), bytes);
  std::vector<int32_t> sg(st.sign.begin(), st.sign.end());
  a_.s.upload(sg.data(), bytes);
}

void DeviceParticleLevelSet::download(ParticleLevelSet& host) const {
  ParticleLevelSet::State st;
  st.seed = seed_;
  st.generation = generation_;
  st.x.resize(n_);
  st.y.resize(n_);
  st.z.resize(n_);
  st.radius.resize(n_);
  st.sign.resize(n_);
  if (n_ > 0) {
    const size_t bytes = size_t(n_) * 4;
    a_.x.download(st.x.data(), bytes);
    a_.y.download(st.y.data(), bytes);
    a_.z.download(st.z.data(), bytes);
    a_.r.download(st.radius.data(), bytes);
    std::vector<int32_t> sg(n_);
    a_.s.download(sg.data(), bytes);
    for (size_t q = 0; q < sg.size(); ++q) st.sign[q] = int8_t(sg[q]);
  }
  host.restore(std::move(st));
}

GpuPlsParams DeviceParticleLevelSet::params() const {
  GpuPlsParams p{};
  p.grid = to_gpu(grid_);
  p.n = n_;
  const bool act[3] = {axis_active(grid_.res, 0), axis_active(grid_.res, 1), axis_active(grid_.res, 2)};
  p.active_x = act[0];
  p.active_y = act[1];
  p.active_z = act[2];
  p.keep_x = act[0] ? 1.0f : 0.0f;
  p.keep_y = act[1] ? 1.0f : 0.0f;
  p.keep_z = act[2] ? 1.0f : 0.0f;
  p.r_min = pls_.r_min_cells * grid_.dx;
  p.r_max = pls_.r_max_cells * grid_.dx;
  p.factor = pls_.escape_factor;
  return p;
}

GpuPlsReseedParams DeviceParticleLevelSet::reseed_params() const {
  GpuPlsReseedParams p{};
  p.grid = to_gpu(grid_);
  p.cells = uint32_t(size_t(grid_.res.x) * size_t(grid_.res.y) * size_t(grid_.res.z));
  int dims = 0;
  int* act[3] = {&p.active_x, &p.active_y, &p.active_z};
  for (int a = 0; a < 3; ++a) {
    *act[a] = axis_active(grid_.res, a) ? 1 : 0;
    dims += *act[a];
  }
  p.ppc = ppc_;
  p.iterations = pls_.attraction_iterations;
  const uint64_t rng_seed = pls_rng_seed(seed_, generation_);
  p.seed_lo = uint32_t(rng_seed & 0xffffffffu);
  p.seed_hi = uint32_t(rng_seed >> 32);
  // The CPU's constants, computed as ParticleLevelSet computes them.
  const float h = grid_.dx;
  p.half_diag = 0.5f * h * std::sqrt(float(std::max(dims, 1)));
  p.far = pls_.band_cells * h + p.half_diag;
  p.b_min = pls_.r_min_cells * h;
  p.b_max = pls_.band_cells * h;
  p.r_min = pls_.r_min_cells * h;
  p.r_max = pls_.r_max_cells * h;
  return p;
}

uint32_t DeviceParticleLevelSet::groups() const {
  const uint32_t g = groups_for(n_, BUBBLES_LOCAL_1D);
  BUBBLES_CHECK_LE(g, ctx_.limits().maxComputeWorkGroupCount[0]);
  return g;
}

uint32_t DeviceParticleLevelSet::read_word(const Buffer& b, uint32_t index) const {
  uint32_t w = 0;
  b.download(&w, 4, size_t(index) * 4);
  return w;
}

void DeviceParticleLevelSet::advect(Stream& s, const DeviceMac& vel, float dt) {
  if (n_ == 0) return;
  GpuPlsParams p = params();
  p.dt = dt;
  s.dispatch(advect_, {&a_.x, &a_.y, &a_.z, &vel[0].buf, &vel[1].buf, &vel[2].buf, &flags_}, p, groups());
  if (!pls_.drop_particles_leaving_domain) return;
  prefix_.exclusive_with_total(s, flags_, scan_, n_);
  s.submit();
  const uint32_t kept = read_word(scan_, n_);
  if (kept == n_) return;
  // Stable compaction into b_ (recorded; the caller's next submit runs it).
  p.flag = 0;
  s.dispatch(compact_,
             {&a_.x, &a_.y, &a_.z, &a_.r, &a_.s, &b_.x, &b_.y, &b_.z, &b_.r, &b_.s, &flags_, &scan_, &escaped_}, p,
             groups());
  std::swap(a_, b_);
  n_ = kept;
}

int DeviceParticleLevelSet::correct(Stream& s, DeviceField& phi) {
  BUBBLES_CHECK(phi.res == grid_.res);
  if (n_ == 0) return 0;
  GpuPlsParams p = params();
  p.flag = pls_.air_particles_correct ? 1 : 0;
  s.dispatch(correct_keys_, {&a_.x, &a_.y, &a_.z, &a_.r, &a_.s, &phi.buf, &keys_}, p, groups());
  binning_.build(s, keys_, n_, phi.count_u32());
  const Vec3i r = grid_.res;
  s.dispatch(correct_gather_, {&phi.buf, &binning_.start(), &binning_.sorted(), &a_.x, &a_.y, &a_.z, &a_.r, &a_.s},
             p, groups_for(uint64_t(r.x), BUBBLES_LOCAL_3D_X), groups_for(uint64_t(r.y), BUBBLES_LOCAL_3D_Y),
             groups_for(uint64_t(r.z), BUBBLES_LOCAL_3D_Z));
  s.submit();
  return int(read_word(binning_.start(), phi.count_u32()));
}

void DeviceParticleLevelSet::adjust_radii(Stream& s, const DeviceField& phi) {
  BUBBLES_CHECK(phi.res == grid_.res);
  if (n_ == 0) return;
  s.dispatch(adjust_radii_, {&a_.x, &a_.y, &a_.z, &a_.r, &a_.s, &phi.buf}, params(), groups());
}

uint32_t DeviceParticleLevelSet::count_escaped(Stream& s, const DeviceField& phi) {
  BUBBLES_CHECK(phi.res == grid_.res);
  if (n_ == 0) return 0;
  GpuPlsParams p = params();
  p.sign = 0;
  s.dispatch(escape_flags_, {&a_.x, &a_.y, &a_.z, &a_.r, &a_.s, &phi.buf, &flags_}, p, groups());
  prefix_.exclusive_with_total(s, flags_, scan_, n_);
  s.submit();
  return read_word(scan_, n_);
}

std::vector<EscapedParticle> DeviceParticleLevelSet::take_escaped(Stream& s, const DeviceField& phi, int sign) {
  BUBBLES_CHECK(phi.res == grid_.res);
  std::vector<EscapedParticle> out;
  if (n_ == 0) return out;
  GpuPlsParams p = params();
  p.sign = sign;
  s.dispatch(escape_flags_, {&a_.x, &a_.y, &a_.z, &a_.r, &a_.s, &phi.buf, &flags_}, p, groups());
  prefix_.exclusive_with_total(s, flags_, scan_, n_);
  p.flag = 1;
  s.dispatch(compact_,
             {&a_.x, &a_.y, &a_.z, &a_.r, &a_.s, &b_.x, &b_.y, &b_.z, &b_.r, &b_.s, &flags_, &scan_, &escaped_}, p,
             groups());
  s.submit();
  const uint32_t count = read_word(scan_, n_);
  if (count == 0) return out;
  std::vector<GpuEscapedParticle> e(count);
  escaped_.download(e.data(), e.size() * sizeof(GpuEscapedParticle));
  out.reserve(count);
  for (const GpuEscapedParticle& q : e) out.push_back({Vec3f(q.x, q.y, q.z), q.radius, q.sign});
  std::swap(a_, b_);
  n_ -= count;
  return out;
}

void DeviceParticleLevelSet::reseed(Stream& s, const DeviceField& phi) {
  BUBBLES_CHECK(phi.res == grid_.res);
  const uint32_t cells = phi.count_u32();
  BUBBLES_CHECK_LT(uint64_t(cells), uint64_t(1) << 31);  // buckets 2*cell + 1 fit a uint
  const uint32_t buckets = 2 * cells;
  ++generation_;  // as ParticleLevelSet::reseed, before the new particles draw
  GpuPlsReseedParams p = reseed_params();

  // 1. s*phi per particle; far ones dropped; the others binned by cell (bins = cells, as
  //    correct() bins; the trim splits each cell by sign into the CPU's buckets).
  ensure_capacity(ctx_, sphi_, size_t(n_) * 4, retired_);
  ensure_capacity(ctx_, need_, size_t(buckets) * 4, retired_);
  ensure_capacity(ctx_, offset_, (size_t(buckets) + 1) * 4, retired_);
  p.n = n_;
  dispatch_1d(s, reseed_keys_, {&a_.x, &a_.y, &a_.z, &a_.s, &phi.buf, &sphi_, &flags_, &keys_}, p, n_);
  binning_.build(s, keys_, n_, cells);
  // 2. Per cell and sign: trim the over-full (keep flags), count what the under-full need.
  p.n = cells;
  dispatch_1d(s, reseed_trim_, {&phi.buf, &binning_.start(), &binning_.sorted(), &sphi_, &a_.s, &flags_, &need_}, p,
              cells);
  prefix_.exclusive_with_total(s, flags_, scan_, n_);
  prefix_.exclusive_with_total(s, need_, offset_, buckets);
  s.submit();
  const uint32_t kept = n_ > 0 ? read_word(scan_, n_) : 0;
  const uint32_t total = read_word(offset_, buckets);
  BUBBLES_CHECK_LT(uint64_t(kept) + uint64_t(total), uint64_t(1) << 32);
  const uint32_t bound = kept + total;

  // The kept particles go to `tmp`, the new ones after them, and the sort by cell to
  // `dst`: b_ and a_, or new larger buffers that replace both once the work has run.
  Soa grown_a, grown_b;
  Soa* tmp = &b_;
  Soa* dst = &a_;
  uint32_t grown_capacity = 0;
  if (bound > capacity_) {
    grown_capacity = uint32_t(std::min<uint64_t>(uint64_t(bound) + bound / 2, 0xffffffffu));
    grown_a = allocate_soa(grown_capacity);
    grown_b = allocate_soa(grown_capacity);
    tmp = &grown_b;
    dst = &grown_a;
  }
  // 3. Stable compaction of the kept particles (levelset_pls_compact, keep mode).
  if (n_ > 0) {
    GpuPlsParams cp = params();
    cp.flag = 0;
    s.dispatch(compact_,
               {&a_.x, &a_.y, &a_.z, &a_.r, &a_.s, &tmp->x, &tmp->y, &tmp->z, &tmp->r, &tmp->s, &flags_, &scan_,
                &escaped_},
               cp, groups());
  }
  // 4. New particles, slot by slot; the placed ones appended in slot order.
  for (Buffer* b : {&cand_.x, &cand_.y, &cand_.z, &cand_.r, &cand_.s, &placed_})
    ensure_capacity(ctx_, *b, size_t(total) * 4, retired_);
  ensure_capacity(ctx_, placed_scan_, (size_t(total) + 1) * 4, retired_);
  ensure_capacity(ctx_, cell_keys_, size_t(bound) * 4, retired_);
  p.kept = kept;
  p.total = total;
  p.n = total;
  dispatch_1d(s, reseed_seed_, {&phi.buf, &offset_, &cand_.x, &cand_.y, &cand_.z, &cand_.r, &cand_.s, &placed_}, p,
              total);
  prefix_.exclusive_with_total(s, placed_, placed_scan_, total);
  dispatch_1d(s, reseed_append_,
              {&cand_.x, &cand_.y, &cand_.z, &cand_.r, &cand_.s, &placed_, &placed_scan_, &tmp->x, &tmp->y, &tmp->z,
               &tmp->r, &tmp->s},
              p, total);
  // 5. Stable order by holding cell (ParticleLevelSet::sort_by_cell).
  p.n = bound;
  dispatch_1d(s, reseed_cell_keys_, {&tmp->x, &tmp->y, &tmp->z, &placed_scan_, &cell_keys_}, p, bound);
  binning_.build(s, cell_keys_, bound, cells);
  dispatch_1d(s, reseed_gather_,
              {&binning_.start(), &binning_.sorted(), &tmp->x, &tmp->y, &tmp->z, &tmp->r, &tmp->s, &dst->x, &dst->y,
               &dst->z, &dst->r, &dst->s},
              p, bound);
  s.submit();
  n_ = read_word(binning_.start(), cells);
  if (grown_capacity > 0) {
    a_ = std::move(grown_a);
    b_ = std::move(grown_b);
    capacity_ = grown_capacity;
    allocate_scratch();
  }
}

}  // namespace bubbles::gpu
