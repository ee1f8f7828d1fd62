#include "sim/vulkan/sph/sph_bubble_system.h"

#include <algorithm>
#include <cstring>

#include "sim/core/error.h"
#include "sim/vulkan/sph/sph_pair.h"

namespace bubbles::gpu {
namespace {

uint32_t groups1d(uint64_t n) { return std::max<uint32_t>(1, groups_for(n, BUBBLES_LOCAL_1D)); }

/// Inverse of sph_bubble_bounds.comp's order_key.
float from_order_key(uint32_t k) {
  const uint32_t u = (k & 0x80000000u) != 0u ? (k & 0x7fffffffu) : ~k;
  float f = 0;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

}  // namespace

DeviceBubbleSystem::DeviceBubbleSystem(Context& ctx, const GridDesc& g, const SolidBoundary& solid, BubbleSystem& host)
    : ctx_(ctx),
      g_(g),
      solid_(solid),
      host_(host),
      set_(host.settings()),
      sub_(ctx, g, host.settings()),
      ngrid_(ctx),
      w_(ctx, g),
      k_bounds_(ctx, "sph_bubble_bounds", 5, sizeof(GpuBubbleScan)),
      bounds_(ctx, 8 * sizeof(uint32_t)),
      capped_(ctx, 16) {
  sub_.configure_reactions(&solid_);
  sub_.upload_bubbles(b_, host.particles(), host.ids());
  if (!b_.field[0]) b_.reserve(ctx_, 1024);
  sub_.reserve(b_.capacity);
  ensure_capacity();
}

void DeviceBubbleSystem::ensure_capacity() {
  const size_t cap = std::max<size_t>(b_.capacity, 1);
  if (!others_ || others_.bytes() < cap * sizeof(uint32_t)) others_ = Buffer(ctx_, cap * sizeof(uint32_t));
  if (!omega_xyz_ || omega_xyz_.bytes() < cap * 3 * sizeof(float)) omega_xyz_ = Buffer(ctx_, cap * 3 * sizeof(float));
}

void DeviceBubbleSystem::append(const DetachedBubbles& d) {
  if (d.particles.empty()) return;
  sub_.append_bubbles(b_, d.particles, d.ids);
  ensure_capacity();
}

size_t DeviceBubbleSystem::add_escaped(const std::vector<EscapedParticle>& escaped) {
  const DetachedBubbles d = host_.escaped_detached(escaped, b_.count);
  append(d);
  return d.particles.size();
}

void DeviceBubbleSystem::record_bounds(Stream& s) {
  const uint32_t init[8] = {~0u, ~0u, ~0u, ~0u, 0u, 0u, 0u, 0u};
  s.fill(bounds_, init[0], 4 * sizeof(uint32_t), 0);
  s.fill(bounds_, init[4], 4 * sizeof(uint32_t), 4 * sizeof(uint32_t));
  s.dispatch(k_bounds_, {&b_[BubbleField::X], &b_[BubbleField::Y], &b_[BubbleField::Z], &b_[BubbleField::Radius], &bounds_},
             GpuBubbleScan{b_.count, 0, 0, 0}, groups1d(b_.count));
}

DeviceBubbleSystem::Bounds DeviceBubbleSystem::read_bounds() const {
  uint32_t k[8] = {};
  bounds_.download(k, sizeof k);
  Bounds bd;
  for (int a = 0; a < 3; ++a) bd.lo[a] = from_order_key(k[a]), bd.hi[a] = from_order_key(k[4 + a]);
  bd.r_min = from_order_key(k[3]);
  bd.r_max = from_order_key(k[7]);
  return bd;
}

void DeviceBubbleSystem::build_neighbors(Stream& s, const Bounds& bd) {
  const BubbleNeighborLattice l = bubble_neighbor_lattice(g_, bd.lo, bd.hi, bd.r_max, set_.sph);
  ngrid_.build(s, b_, l.lo, l.cell, l.dims);
}

BubbleStepStats DeviceBubbleSystem::advance(Stream& s, const DeviceSolids& solids, const DeviceMac& u,
                                            const DeviceField& phi, float dt_grid, DeviceMac& external_accel,
                                            float rho_water) {
  BUBBLES_CHECK(dt_grid > 0.0f);
  BUBBLES_CHECK(rho_water > 0.0f);
  BUBBLES_CHECK(phi.count() == 0 || phi.count() == size_t(g_.res.volume()));
  s.submit();  // earlier recorded work (u, phi) runs before the synchronous appends
  BubbleStepStats st;

  // 1. Emission on the host (sequential RNG), appended on the device.
  {
    const DetachedBubbles d = host_.emit_detached(g_, solid_, dt_grid, b_.count);
    st.refused_cap = d.refused_cap;
    st.refused_solid = d.refused_solid;
    st.emitted = d.particles.size();
    append(d);
  }
  sub_.reset_reactions(s);  // zero impulses, totals, counters (once per grid step, §3.3)

  // 2. Bubbles added from outside: clamp into the domain, drop those in obstacles.
  if (b_.count > 0) {
    sub_.clamp_and_flag_solid(s, b_, solids);
    st.removed_in_solid += sub_.remove_flagged(s, b_);
  }
  // 3. Storage in the neighbour grid's cell order, once per grid step (ids, trails follow).
  if (b_.count > 1) {
    record_bounds(s);
    s.submit();
    build_neighbors(s, read_bounds());
    sub_.reorder(s, b_, ngrid_.sorted);
    s.submit();
  }
  sub_.begin_grid_step(s, b_.count);
  const BubblePreset& pr = set_.preset;
  const bool need_omega = pr.lift_on || set_.sph.vorticity_on;
  if (need_omega) sub_.compute_vorticity(s, u, w_);

  // 4. Substeps (BubbleSystem::advance's loop).
  const uint64_t step0 = host_.substep_counter();
  double remaining = double(dt_grid);
  st.dt_sub_min = dt_grid;
  while (remaining > 0.0 && st.substeps < set_.max_substeps && b_.count > 0) {
    record_bounds(s);
    sub_.interpolate_velocity(s, u, b_);
    const double s_max = double(sub_.max_speed_now(s, b_));  // submits: bounds are ready too
    const Bounds bd = read_bounds();
    build_neighbors(s, bd);
    double dt = std::min(remaining, double(dt_grid) / set_.min_substeps);
    if (s_max > 0.0) dt = std::min(dt, double(set_.cfl) * double(bd.r_min) / s_max);
    dt = std::max(dt, remaining / double(set_.max_substeps - st.substeps));
    if (remaining - dt < 1e-6 * double(dt_grid)) dt = remaining;  // no sliver substeps

    if (need_omega) sub_.interpolate_vorticity(s, w_, b_, set_.sph.vorticity_on ? &omega_xyz_ : nullptr);
    const float rad = sph_interaction_radius_for(bd.r_max, set_.sph);
    sph_forces_sorted(s, b_, ngrid_, set_.sph.vorticity_on ? &omega_xyz_ : nullptr, set_.sph, ForceWrite::kOverwrite,
                      rad, &others_, capped_);
    sub_.integrate(s, b_, float(dt), step0 + uint64_t(st.substeps), &others_);
    sub_.add_reaction_impulses(s, b_, 1.0f);
    sub_.move(s, b_, solids, float(dt));
    if (phi.count() != 0) {
      sub_.flag_popped(s, b_, phi);
      sub_.add_reaction_impulses(s, b_, 1.0f);
      st.popped += sub_.remove_flagged(s, b_);  // submits; throws on non-finite states
    } else {
      s.submit();
      uint32_t c[BUBBLES_COUNTERS] = {};
      sub_.counters().download(c, sizeof c);
      if (c[BUBBLES_COUNTER_NONFINITE] != 0) throw NumericalError("bubbles (device): non-finite bubble state");
    }
    uint32_t capped = 0;
    capped_.download(&capped, sizeof capped);
    st.neighbor_capped += capped;
    remaining -= dt;
    st.substeps += 1;
    st.dt_sub_min = std::min(st.dt_sub_min, float(dt));
  }

  // 5. Reactions to the grid, once per grid step (§3.3), and the step's counts.
  sub_.apply_reactions(s, external_accel, dt_grid, rho_water);
  const std::array<double, 6> tot = sub_.reaction_totals(s);  // submits
  for (size_t a = 0; a < 3; ++a) st.impulse_to_grid[a] = tot[a] - tot[3 + a];
  uint32_t c[BUBBLES_COUNTERS] = {};
  sub_.counters().download(c, sizeof c);
  st.slip_capped = c[BUBBLES_COUNTER_SLIP];
  st.bubbles = b_.count;
  host_.finish_detached_step(dt_grid, st.substeps, st.neighbor_capped, st.slip_capped);
  return st;
}

void DeviceBubbleSystem::download(BubbleParticles& p, std::vector<uint32_t>& ids) const {
  b_.download(p);
  ids.resize(b_.count);
  if (b_.count) sub_.ids().download(ids.data(), ids.size() * sizeof(uint32_t));
}

void DeviceBubbleSystem::download(BubbleSystem& host) const {
  BubbleParticles p;
  std::vector<uint32_t> ids;
  download(p, ids);
  host.restore_particles(p, ids);
}

}  // namespace bubbles::gpu
