#include "sim/vulkan/levelset/device_particle_level_set.h"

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
      adjust_radii_(ctx, "levelset_pls_adjust_radii", 6, sizeof(GpuPlsParams)) {
  upload(host);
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
    for (Soa* v : {&a_, &b_}) {
      v->x = Buffer(ctx_, size_t(capacity_) * 4);
      v->y = Buffer(ctx_, size_t(capacity_) * 4);
      v->z = Buffer(ctx_, size_t(capacity_) * 4);
      v->r = Buffer(ctx_, size_t(capacity_) * 4);
      v->s = Buffer(ctx_, size_t(capacity_) * 4);
    }
    flags_ = Buffer(ctx_, size_t(capacity_) * 4);
    keys_ = Buffer(ctx_, size_t(capacity_) * 4);
    scan_ = Buffer(ctx_, (size_t(capacity_) + 1) * 4);
    escaped_ = Buffer(ctx_, size_t(capacity_) * sizeof(GpuEscapedParticle));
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

}  // namespace bubbles::gpu
