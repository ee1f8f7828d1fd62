#include "sim/sph/bubble_system.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include "sim/core/error.h"
#include "sim/core/parallel.h"
#include "sim/core/state_archive.h"
#include "sim/sph/reaction_feedback.h"

namespace bubbles {
namespace {

/// Cell coordinate along axis a (floor, clamped to [0, res-1]; NaN -> 0) of world x.
int axis_cell(const GridDesc& g, float x, int a) {
  // floor(q) clamped to [0, res - 1] (NaN -> 0) without the floor: floor(q) > 0 iff
  // q >= 1, and for q >= 1 floor(q) < hi iff q < hi (hi an integer) and int(q) = floor(q).
  const float q = (x - g.origin[a]) / g.dx;
  const float hi = float(g.res[a] - 1);
  return !(q >= 1.0f) ? 0 : (q < hi ? int(q) : g.res[a] - 1);
}

Vec3i cell_of(const GridDesc& g, Vec3f x) { return {axis_cell(g, x.x, 0), axis_cell(g, x.y, 1), axis_cell(g, x.z, 2)}; }

/// Distance (m) a bubble centre keeps from walls and obstacle faces: its radius, but at
/// most dx/4 (so it stays inside its cell) and at least dx/1000 (float-safe cell tests).
float wall_margin(const GridDesc& g, float r) { return std::max(std::min(r, 0.25f * g.dx), 1e-3f * g.dx); }

/// Moves a bubble at x (free cell) by v dt, axis by axis (x, y, z). Along each axis the
/// target is clamped into the domain shrunk by the margin, and the cells between the
/// start and the target are walked: the bubble stops margin before the face of the first
/// obstacle cell. A stopped axis has its velocity component set to 0 if it pointed into
/// the wall/obstacle (the solid absorbs the normal momentum). Every intermediate point
/// lies in a free cell, so the end point does (no tunnelling, whatever dt).
Vec3f move_bubble(const GridDesc& g, const SolidBoundary& solid, Vec3f x, Vec3f& v, float r, float dt) {
  const float m = wall_margin(g, r);
  const bool has_solid = solid.solid.count() != 0;
  Vec3i c = cell_of(g, x);
  for (int a = 0; a < 3; ++a) {
    const float lo = g.origin[a] + m, hi = g.origin[a] + float(g.res[a]) * g.dx - m;
    float t = x[a] + v[a] * dt;
    if (!(t >= lo)) {
      t = lo;
      if (!(v[a] >= 0.0f)) v[a] = 0.0f;
    } else if (!(t <= hi)) {
      t = hi;
      if (!(v[a] <= 0.0f)) v[a] = 0.0f;
    }
    if (has_solid) {
      const int ct = axis_cell(g, t, a);
      const int step = ct > c[a] ? 1 : -1;
      while (c[a] != ct) {
        Vec3i next = c;
        next[a] += step;
        if (solid.cell_solid(next.x, next.y, next.z)) {
          const float face = g.origin[a] + float(step > 0 ? c[a] + 1 : c[a]) * g.dx;
          t = face - float(step) * m;
          if (v[a] * float(step) > 0.0f) v[a] = 0.0f;
          break;
        }
        c[a] = next[a];
      }
    }
    x[a] = t;
    c[a] = axis_cell(g, t, a);
  }
  return x;
}

/// Wall-clock laps for BubbleSystem::set_phase_times: lap(name) adds the seconds since
/// the previous lap (or construction) to (*times)[name]; nothing when times is null.
class Laps {
 public:
  explicit Laps(PhaseTimes* times) : times_(times) {}
  void lap(const char* name) {
    if (!times_) return;
    const double s = watch_.seconds();
    (*times_)[name] += s - last_;
    last_ = s;
  }

 private:
  PhaseTimes* times_;
  Stopwatch watch_;
  double last_ = 0.0;
};

bool finite3(Vec3f v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

BubbleSystem::BubbleSystem(BubbleSystemSettings settings) : s_(std::move(settings)) {
  if (!(s_.cfl > 0.0f)) throw InputError("", 0, "bubbles.cfl", "must be > 0");
  if (s_.min_substeps < 1 || s_.max_substeps < s_.min_substeps)
    throw InputError("", 0, "bubbles.substeps", "need 1 <= min_substeps <= max_substeps");
  emitter_rng_.reserve(s_.emitters.size());
  for (size_t e = 0; e < s_.emitters.size(); ++e) {
    const BubbleEmitter& em = s_.emitters[e];
    if (!(em.rate >= 0.0f)) throw InputError("", 0, "bubbles.emitter.rate", "must be >= 0");
    if (!(em.r_min > 0.0f) || !(em.r_max >= em.r_min)) throw InputError("", 0, "bubbles.emitter.radius", "need 0 < r_min <= r_max");
    if (!(em.end > em.start)) throw InputError("", 0, "bubbles.emitter.end", "must be > start");
    // One independent stream per emitter, keyed by (seed, emitter index).
    emitter_rng_.emplace_back(s_.seed, uint64_t(e) + 1);
  }
  emitter_carry_.assign(s_.emitters.size(), 0.0);
}

bool BubbleSystem::add_bubble(Vec3f pos, Vec3f vel, float r) {
  if (!(r > 0.0f)) throw InputError("", 0, "bubbles.radius", "must be > 0");
  if (p_.size() >= s_.max_bubbles) {
    ++refused_total_;
    ++pending_refusals_;
    return false;
  }
  p_.add(pos, vel, r, mass_for_radius(r, float(s_.preset.fluid.rho_a)));
  ids_.push_back(next_id_++);
  return true;
}

size_t BubbleSystem::add_escaped(const std::vector<EscapedParticle>& escaped) {
  size_t added = 0;
  for (const EscapedParticle& e : escaped) {
    if (e.sign <= 0 || !(e.radius > 0.0f)) continue;
    if (add_bubble(e.position, Vec3f{}, e.radius)) ++added;
  }
  return added;
}

std::array<double, 3> BubbleSystem::momentum() const {
  std::array<double, 3> m{};
  for (size_t n = 0; n < p_.size(); ++n) {
    const double me = effective_mass_of(n);
    m[0] += me * p_.vx[n];
    m[1] += me * p_.vy[n];
    m[2] += me * p_.vz[n];
  }
  return m;
}

void BubbleSystem::remove_flagged(size_t* counter) {
  if (std::find(flag_.begin(), flag_.end(), uint8_t(1)) == flag_.end()) return;
  const size_t removed = p_.remove_if(flag_);
  if (removed == 0) return;
  size_t w = 0;
  for (size_t n = 0; n < flag_.size(); ++n)
    if (flag_[n] == 0) ids_[w++] = ids_[n];
  ids_.resize(w);
  if (own_impulse_.size() == flag_.size()) {
    w = 0;
    for (size_t n = 0; n < flag_.size(); ++n)
      if (flag_[n] == 0) own_impulse_[w++] = own_impulse_[n];
    own_impulse_.resize(w);
  }
  if (trail_.size() == flag_.size()) {
    w = 0;
    for (size_t n = 0; n < flag_.size(); ++n)
      if (flag_[n] == 0) trail_[w++] = trail_[n];
    trail_.resize(w);
  }
  if (shape_cd_.size() == flag_.size()) {
    w = 0;
    for (size_t n = 0; n < flag_.size(); ++n)
      if (flag_[n] == 0) shape_cd_[w++] = shape_cd_[n];
    shape_cd_.resize(w);
  }
  if (counter) *counter += removed;
}

void BubbleSystem::emit(const GridDesc& g, const SolidBoundary& solid, float dt, BubbleStepStats& st) {
  emit_into(g, solid, dt, 0, p_, ids_, st);
}

void BubbleSystem::emit_into(const GridDesc& g, const SolidBoundary& solid, float dt, size_t live,
                             BubbleParticles& out, std::vector<uint32_t>& out_ids, BubbleStepStats& st) {
  for (size_t e = 0; e < s_.emitters.size(); ++e) {
    const BubbleEmitter& em = s_.emitters[e];
    // The part of [time_, time_ + dt) inside the emitter's window [start, end).
    const double on = std::max(0.0, std::min(time_ + double(dt), double(em.end)) - std::max(time_, double(em.start)));
    emitter_carry_[e] += double(em.rate) * on;
    const double whole = std::floor(emitter_carry_[e]);
    emitter_carry_[e] -= whole;
    Pcg32& rng = emitter_rng_[e];
    for (int64_t k = 0; k < int64_t(whole); ++k) {
      // Always draw the same four numbers per bubble, refused or not, so that the stream
      // (hence every later bubble) does not depend on the cap or the obstacles.
      const Vec3f pos{rng.uniform(em.lo.x, em.hi.x), rng.uniform(em.lo.y, em.hi.y), rng.uniform(em.lo.z, em.hi.z)};
      const float r = rng.uniform(em.r_min, em.r_max);
      const Vec3i c = cell_of(g, pos);
      if (live + out.size() >= s_.max_bubbles) {
        ++st.refused_cap;
        ++refused_total_;
        continue;
      }
      if (solid.cell_solid(c.x, c.y, c.z)) {
        ++st.refused_solid;
        continue;
      }
      out.add(pos, em.velocity, r, mass_for_radius(r, float(s_.preset.fluid.rho_a)));
      out_ids.push_back(next_id_++);
      ++st.emitted;
    }
  }
}

void BubbleSystem::refresh_radius_range() {
  const int64_t n = int64_t(p_.size());
  // Exact float extremes (max/min are exact in double), as sph_interaction_radius scans.
  r_max_ = float(parallel_max(n, [&](int64_t i) { return p_.radius[size_t(i)]; }));
  r_min_ = float(-parallel_max(n, [&](int64_t i) { return -double(p_.radius[size_t(i)]); },
                              -std::numeric_limits<double>::infinity()));
}

void BubbleSystem::build_neighbors(const GridDesc& g) {
  // Grid over the bubbles' bounding box (not the domain: O(bubbles) cells at most, not
  // O(domain)), on the lattice of cells of edge `cell` anchored at the domain origin;
  // cell >= the interaction radius (3x3x3 queries), grown if the box would need more
  // than 4M cells (queries stay exact, only slower).
  const int64_t n = int64_t(p_.size());
  struct Box {
    Vec3f lo{std::numeric_limits<float>::infinity()}, hi{-std::numeric_limits<float>::infinity()};
  };
  const Box box = parallel_reduce(
      n, Box{},
      [&](int64_t i) {
        const Vec3f x = p_.position(size_t(i));
        return Box{x, x};
      },
      [](const Box& a, const Box& b) {
        Box r;
        for (int c = 0; c < 3; ++c) r.lo[c] = std::min(a.lo[c], b.lo[c]), r.hi[c] = std::max(a.hi[c], b.hi[c]);
        return r;
      });
  box_lo_ = box.lo;
  box_hi_ = box.hi;
  const BubbleNeighborLattice l = bubble_neighbor_lattice(g, box.lo, box.hi, r_max_, s_.sph);
  ngrid_.build(p_, l.lo, l.cell, l.dims);
}

BubbleNeighborLattice bubble_neighbor_lattice(const GridDesc& g, Vec3f box_lo, Vec3f box_hi, float r_max,
                                              const SphForceParams& sph) {
  // (Measured: cells of R/2 or R/3 scan fewer candidates but cost more rows; R is fastest.)
  float cell = std::max(sph_interaction_radius_for(r_max, sph), 1e-6f * g.dx);
  Vec3f lo, hi;
  Vec3i dims;
  for (;;) {
    for (int a = 0; a < 3; ++a) {
      // Snap to the lattice (clamped into the domain; positions are inside it).
      const float l = clampv(box_lo[a], g.origin[a], g.origin[a] + g.extent()[a]);
      lo[a] = g.origin[a] + std::floor((l - g.origin[a]) / cell) * cell;
      hi[a] = std::max(box_hi[a], lo[a]);
    }
    dims = neighbor_grid_dims_for_box(lo, hi, cell);
    for (int a = 0; a < 3; ++a) dims[a] += 1;  // the box's far face may round onto a new cell
    if (dims.volume() <= (int64_t(1) << 22)) break;
    cell *= 1.5f;
  }
  return {lo, cell, dims};
}

DetachedBubbles BubbleSystem::emit_detached(const GridDesc& g, const SolidBoundary& solid, float dt_grid,
                                            size_t live) {
  DetachedBubbles d;
  BubbleStepStats st;
  st.refused_cap = pending_refusals_;
  pending_refusals_ = 0;
  emit_into(g, solid, dt_grid, live, d.particles, d.ids, st);
  d.refused_cap = st.refused_cap;
  d.refused_solid = st.refused_solid;
  return d;
}

DetachedBubbles BubbleSystem::escaped_detached(const std::vector<EscapedParticle>& escaped, size_t live) {
  DetachedBubbles d;
  for (const EscapedParticle& e : escaped) {
    if (e.sign <= 0 || !(e.radius > 0.0f)) continue;
    if (live + d.particles.size() >= s_.max_bubbles) {  // add_bubble's refusal
      ++refused_total_;
      ++pending_refusals_;
      ++d.refused_cap;
      continue;
    }
    d.particles.add(e.position, Vec3f{}, e.radius, mass_for_radius(e.radius, float(s_.preset.fluid.rho_a)));
    d.ids.push_back(next_id_++);
  }
  return d;
}

void BubbleSystem::finish_detached_step(float dt_grid, int substeps, size_t neighbor_capped, size_t slip_capped) {
  time_ += double(dt_grid);
  step_ += uint64_t(substeps);
  neighbor_capped_total_ += neighbor_capped;
  slip_capped_total_ += slip_capped;
}

void BubbleSystem::restore_particles(const BubbleParticles& p, std::span<const uint32_t> ids) {
  BUBBLES_CHECK_EQ(ids.size(), p.size());
  p_ = p;
  ids_.assign(ids.begin(), ids.end());
  trail_.assign(p_.size(), OwnTrail{});
  own_impulse_.clear();
  shape_cd_.clear();
  refresh_radius_range();
}

void BubbleSystem::ensure_vorticity(const GridDesc& g, const MacVelocity& u) {
  // Cells a trilinear sample in the bubbles' box reads (+1 cell of slack each side), see
  // compute_vorticity(lo, hi); extended (with 2 more cells of room) when bubbles left it.
  const Vec3f clo = g.to_cell_space(box_lo_), chi = g.to_cell_space(box_hi_);
  Vec3i need_lo, need_hi;
  for (int a = 0; a < 3; ++a) {
    need_lo[a] = std::max(0, int(std::floor(std::max(clo[a], -1.0f))) - 1);
    need_hi[a] = std::min(g.res[a] - 1, int(std::floor(std::min(chi[a], float(g.res[a])))) + 2);
  }
  bool inside = omega_valid_;
  for (int a = 0; a < 3 && inside; ++a) inside = need_lo[a] >= omega_lo_[a] && need_hi[a] <= omega_hi_[a];
  if (inside) return;
  for (int a = 0; a < 3; ++a) {
    need_lo[a] = std::max(0, need_lo[a] - 2);
    need_hi[a] = std::min(g.res[a] - 1, need_hi[a] + 2);
    if (omega_valid_) need_lo[a] = std::min(need_lo[a], omega_lo_[a]), need_hi[a] = std::max(need_hi[a], omega_hi_[a]);
  }
  compute_vorticity(g, u, omega_grid_, need_lo, need_hi);
  omega_lo_ = need_lo;
  omega_hi_ = need_hi;
  omega_valid_ = true;
}

void BubbleSystem::configure_reactions(const GridDesc& g, const SolidBoundary& solid) {
  // The accumulator caches the blocked faces; rebuild them only when the grid or the solid
  // changed (comparing the obstacle mask is far cheaper than classifying every face).
  const bool same = acc_configured_ && acc_grid_.res == g.res && acc_grid_.dx == g.dx && acc_grid_.origin == g.origin &&
                    acc_walls_ == solid.walls && acc_solid_.size() == solid.solid.size() &&
                    acc_solid_.count() == solid.solid.count() &&
                    std::equal(acc_solid_.data(), acc_solid_.data() + acc_solid_.count(), solid.solid.data());
  if (same) {
    acc_.reset();
    return;
  }
  acc_.configure(g, &solid);
  acc_grid_ = g;
  acc_walls_ = solid.walls;
  acc_solid_ = solid.solid;
  acc_configured_ = true;
}

BubbleStepStats BubbleSystem::advance(const GridDesc& g, const SolidBoundary& solid, const MacVelocity& u,
                                      const Array3f& phi, float dt_grid, MacVelocity& external_accel, float rho_water) {
  BUBBLES_CHECK(dt_grid > 0.0f);
  BUBBLES_CHECK(rho_water > 0.0f);
  BUBBLES_CHECK(phi.count() == 0 || phi.size() == g.res);
  Laps laps(times_);
  BubbleStepStats st;
  st.refused_cap = pending_refusals_;
  pending_refusals_ = 0;
  configure_reactions(g, solid);  // zeroes the accumulator (once per grid step, §3.3)

  emit(g, solid, dt_grid, st);
  trail_.resize(p_.size());  // bubbles added since the last step start with an empty trail

  // Bubbles added from outside: clamp into the domain, drop those inside obstacles.
  flag_.assign(p_.size(), 0);
  parallel_for(int64_t(p_.size()), [&](int64_t i) {
    const size_t k = size_t(i);
    Vec3f x = p_.position(k);
    const float m = wall_margin(g, p_.radius[k]);
    for (int a = 0; a < 3; ++a) x[a] = clampv(x[a], g.origin[a] + m, g.origin[a] + float(g.res[a]) * g.dx - m);
    p_.set_position(k, x);
    const Vec3i c = cell_of(g, x);
    flag_[k] = solid.cell_solid(c.x, c.y, c.z) ? 1 : 0;
  });
  remove_flagged(&st.removed_in_solid);
  refresh_radius_range();
  // Store the bubbles cell by cell (the neighbour grid's order), once per grid step: every
  // per-bubble pass of the substeps then streams through memory and reads nearby grid
  // faces. ids() follow (the bubbles' identity); indices are not stable across advance().
  if (p_.size() > 1) {
    build_neighbors(g);
    const std::span<const uint32_t> order = ngrid_.sorted_indices();
    p_.reorder(order);
    id_tmp_.resize(ids_.size());
    parallel_for(int64_t(ids_.size()), [&](int64_t i) { id_tmp_[size_t(i)] = ids_[order[size_t(i)]]; });
    ids_.swap(id_tmp_);
    trail_tmp_.resize(trail_.size());
    parallel_for(int64_t(trail_.size()), [&](int64_t i) { trail_tmp_[size_t(i)] = trail_[order[size_t(i)]]; });
    trail_.swap(trail_tmp_);
  }
  for (OwnTrail& tr : trail_) begin_trail_step(tr);
  own_impulse_.assign(p_.size(), Vec3f{});  // each bubble's own reaction this grid step (feedback)
  {
    // The drag law's shape branch depends on the radius only (bubble_forces.h): once per
    // grid step instead of once per substep (it costs a pow and a sqrt).
    const DragKEvaluator drag_k(s_.preset);
    shape_cd_.resize(p_.size());
    parallel_for(int64_t(p_.size()), [&](int64_t i) { shape_cd_[size_t(i)] = drag_k.shape_cd(p_.radius[size_t(i)]); });
  }
  omega_valid_ = false;  // u changed: the vorticity is recomputed (once per grid step, lazily by box)
  laps.lap("bubbles.step_setup");

  double remaining = double(dt_grid);
  st.dt_sub_min = dt_grid;
  while (remaining > 0.0 && st.substeps < s_.max_substeps && !p_.empty()) {
    laps = Laps(times_);
    // Neighbour grid at the substep's start positions; its cell order also orders the
    // grid reads below (identical results, better locality).
    build_neighbors(g);
    laps.lap("bubbles.sub_neighbors");
    // CFL: the fastest bubble (own speed or the water's) moves at most cfl * r_min.
    sample_water(g, u, float(s_.preset.fluid.rho_w));
    const int64_t n = int64_t(p_.size());
    const double s_max = parallel_max(n, [&](int64_t i) {
      return std::max(length(p_.velocity(size_t(i))), length(u_at_[size_t(i)]));
    });
    const double r_min = double(r_min_);
    double dt = std::min(remaining, double(dt_grid) / s_.min_substeps);
    if (s_max > 0.0) dt = std::min(dt, double(s_.cfl) * r_min / s_max);
    dt = std::max(dt, remaining / double(s_.max_substeps - st.substeps));
    if (remaining - dt < 1e-6 * double(dt_grid)) dt = remaining;  // no sliver substeps
    laps.lap("bubbles.sub_sample_water_cfl");  // u, omega and the feedback at every bubble
    substep(g, solid, phi, float(dt), st);
    laps = Laps(times_);
    remaining -= dt;
    st.substeps += 1;
    st.dt_sub_min = std::min(st.dt_sub_min, float(dt));
  }

  acc_.apply_to(external_accel, dt_grid, rho_water);  // once per grid step (§3.3)
  for (int a = 0; a < 3; ++a)
    st.impulse_to_grid[size_t(a)] = acc_.particle_impulse()[size_t(a)] - acc_.dropped_impulse()[size_t(a)];
  st.bubbles = p_.size();
  neighbor_capped_total_ += st.neighbor_capped;
  slip_capped_total_ += st.slip_capped;
  time_ += double(dt_grid);
  laps.lap("bubbles.step_apply");
  return st;
}

void BubbleSystem::sample_water(const GridDesc& g, const MacVelocity& u, float rho_w) {
  // u at every bubble, the vorticity (when lift or vorticity confinement needs it) and,
  // with the water feedback on, the velocity change the reactions accumulated so far this
  // grid step cause there (the accumulator is only written after the integration, so
  // sampling it here, at the substep's start positions, is what the integration would
  // sample): one stencil per axis, the grid read once per bubble, in one pass.
  const size_t n = p_.size();
  u_at_.resize(n);
  const std::span<const uint32_t> order = ngrid_.sorted_indices();
  BUBBLES_CHECK_EQ(order.size(), n);
  const bool need_omega = s_.preset.lift_on || s_.sph.vorticity_on;
  if (need_omega) {
    ensure_vorticity(g, u);
    w_at_.resize(n);
  }
  const bool feedback = s_.water_feedback;
  if (feedback) {
    du_at_.resize(n);
    inv_own_at_.resize(n);
  }
  // Before the first deposit of a grid step every face impulse is +0, so du is +0: the
  // face impulses are not read then (same result).
  const bool any_impulse = feedback && acc_.deposited();
  const std::vector<double>* J[3] = {&acc_.face_impulse(0), &acc_.face_impulse(1), &acc_.face_impulse(2)};
  const double inv_mass = 1.0 / (double(rho_w) * double(g.dx) * g.dx * g.dx);
  parallel_for(int64_t(n), [&](int64_t q) {
    const uint32_t k = order[size_t(q)];
    const Vec3f x = p_.position(k);
    if (!feedback) u_at_[k] = sample_velocity_with_feedback(g, u, nullptr, 0.0, x, nullptr, nullptr);
    else if (any_impulse) u_at_[k] = sample_velocity_with_feedback(g, u, J, inv_mass, x, &du_at_[k], &inv_own_at_[k]);
    else {
      u_at_[k] = sample_velocity_with_feedback(g, u, nullptr, inv_mass, x, nullptr, &inv_own_at_[k]);
      du_at_[k] = Vec3f{};
    }
    if (need_omega) w_at_[k] = sample_vorticity_cell_space(omega_grid_, g.to_cell_space(x));
  });
}

void BubbleSystem::substep(const GridDesc& g, const SolidBoundary& solid, const Array3f& phi,
                           float dt, BubbleStepStats& st) {
  const BubblePreset& pr = s_.preset;
  const size_t n = p_.size();
  const int64_t ni = int64_t(n);
  Laps laps(times_);

  // SPH density + pair forces (eqs. 3, 4, 7, 8) -> p_.f (overwrite), in the neighbour
  // grid's slot order; the same sweep counts each bubble's neighbours for the lone test.
  const float rad = sph_interaction_radius_for(r_max_, s_.sph);
  others_.resize(n);
  st.neighbor_capped += compute_sph_forces_sorted(
      p_, ngrid_, s_.sph.vorticity_on ? std::span<const Vec3f>(w_at_) : std::span<const Vec3f>(), s_.sph,
      ForceWrite::kOverwrite, sph_work_, rad, others_);
  laps.lap("bubbles.sub_sph");

  // Non-exchanged forces: buoyancy (§4.4) and the disturbance (§4.3) of lone bubbles (no
  // other bubble within the interaction radius), added to the pair forces in the
  // integration pass below (add_bubble_coupling_forces' per-bubble body, fused). Drag and
  // lift are taken there too (drag implicitly), so this force runs without them.
  BubblePreset pb = pr;
  pb.drag_on = false;
  pb.lift_on = false;
  const BubbleCouplingForce non_exchanged(pb);
  const Vec3f up = normalize(-pr.fluid.gravity);
  const bool terminal_drag = pr.buoyancy_on && pr.buoyancy_mode == BuoyancyMode::kTerminal && pr.drag_on;
  const float k_lift = pr.lift_k();
  const float slip_max = s_.max_slip_speed;
  const bool slip_cap = slip_max > 0.0f && std::isfinite(slip_max);

  // Integrate: implicit in drag (file comment), reaction impulse per bubble.
  const bool feedback_on = s_.water_feedback;
  const bool self_correct = feedback_on && s_.self_induced_correction;
  const float inv_cell_mass = float(1.0 / (double(pr.fluid.rho_w) * double(g.dx) * g.dx * g.dx));
  const DragKEvaluator drag_k(pr);
  const bool drag_on = pr.drag_on;
  impulse_.resize(n);
  flag_.assign(n, 0);
  parallel_for(ni, [&](int64_t i) {
    const size_t k = size_t(i);
    const float r = p_.radius[k];
    const float m = effective_mass(r, pr);
    const float inv_m = 1.0f / m;
    Vec3f f_nw = non_exchanged(r, p_.velocity(k), u_at_[k], Vec3f{}, others_[k] == 0, ids_[k], s_.seed, step_);
    f_nw += p_.force(k);
    if (terminal_drag) {
      // terminal_force's F_drag(U_t) term, dropped above with drag_on = false.
      const double u_t = terminal_speed_for_radius(r, pr);
      f_nw += up * float(drag_k(r, u_t) * double(r) * r * u_t * u_t);
    }
    // The water as the reactions of this grid step's earlier substeps have left it
    // (reaction_feedback.h, sampled with u by sample_water): u on the grid plus the
    // velocity change du the impulses accumulated so far will cause, and 1/M, M the water
    // mass an impulse here acts on.
    // The bubble's OWN part of that change, J_own / M, is the self-induced disturbance:
    // drag laws are defined against the undisturbed water, so a light bubble (m << M)
    // must not see it (measured: seeing it all adds 2-3 % to the rise speed at 3 mm,
    // r = 0.3 dx). A heavy one must, or the frozen water makes the exchange overshoot by
    // m/M per grid step. It is kept with the weight lambda = min(1, m/M): the relative
    // velocity then changes by at most the factor (1-lambda) q / (1 + lambda q) <= 0.21
    // per grid step, q = m/M, so the exchange is stable for any mass ratio.
    // With the self-induced correction (self_induced.h) the own disturbance removed is
    // not just this grid step's impulse at the current stencil but the velocity the
    // bubble's recent reactions (this and earlier grid steps, wherever given) induce
    // here: this step's with the weight 1 - lambda above (the exchange's stability),
    // earlier steps' (already in u, explicit) in full; in all at most the slip
    // |v - u_water| (beyond that the point-particle model does not hold: docs/bubbles.md §7).
    const Vec3f v = p_.velocity(k);
    Vec3f du{}, lambda_inv_M{}, u_water{};
    if (feedback_on) {
      const Vec3f inv_M = inv_own_at_[k];
      du = du_at_[k];
      u_water = u_at_[k] + du;
      Vec3f u_self{}, u_self_now{};
      if (self_correct) {
        const OwnTrail& tr = trail_[k];
        const Vec3f c = g.to_cell_space(p_.position(k));
        self_induced_velocity_split(tr, c, g.dx, inv_cell_mass, u_self, u_self_now);  // earlier steps, this one
      }
      for (int a = 0; a < 3; ++a) {
        const float lambda = std::min(1.0f, m * inv_M[a]);
        if (self_correct) u_self[a] += (1.0f - lambda) * u_self_now[a];
        else du[a] -= (1.0f - lambda) * own_impulse_[k][a] * inv_M[a];
        lambda_inv_M[a] = lambda * inv_M[a];
      }
      if (self_correct) {
        const float cap = length(v - u_water), us = length(u_self);
        if (us > cap) u_self *= cap / us;
        du -= u_self;
      }
    }
    const Vec3f uu = u_at_[k] + du, v_rel = v - uu;
    Vec3f f = f_nw;
    if (pr.lift_on) f += lift_force(v_rel, w_at_[k], bubble_volume(r), k_lift);  // eq. (6)
    float c = 0.0f;                                                             // eq. (5), linearised
    if (drag_on) {
      const float sp = length(v_rel);
      c = float(drag_k.with_shape(r, double(sp), shape_cd_[k]) * double(r) * r * sp);
    }
    const float h = dt * inv_m;
    // Drag implicit in BOTH partners, per axis a (two-body exchange with the water mass
    // M_a the bubble's own impulse moves):
    //   m (v' - v) = dt f + dt c (u' - v'),   M (u' - u) = -dt c (u' - v')
    //   => s = v' - u' = (v - u + h f) / (1 + dt c (1/m + 1/M)),   v' = v + h f - h c s.
    // M = inf gives the one-sided v' = (v + h (f + c u)) / (1 + h c). The relative
    // velocity never changes sign, however heavy the bubble against its water (a bubble
    // of radius 2 dx carries 16 times its cell's water mass).
    Vec3f vn;
    for (int a = 0; a < 3; ++a) {
      const float inv_mm = inv_m + lambda_inv_M[a];
      const float slip = (v[a] - uu[a] + h * f[a]) / (1.0f + dt * c * inv_mm);
      vn[a] = v[a] + h * f[a] - h * c * slip;
    }
    if (slip_cap) {
      // Slip cap (BubbleSystemSettings::max_slip_speed): the excess momentum goes to the
      // water through J below, so the exchange stays exact.
      const Vec3f slip = vn - uu;
      const float sl = length(slip);
      if (sl > slip_max) {
        vn = uu + slip * (slip_max / sl);
        flag_[k] = 1;
      }
    }
    // Water reaction J = -(m dv - dt F_nw) (N s), double from the stored floats.
    Vec3f J;
    for (int a = 0; a < 3; ++a) J[a] = float(-(double(m) * (double(vn[a]) - double(v[a])) - double(dt) * double(f_nw[a])));
    impulse_[k] = J;
    if (self_correct) {
      record_own_impulse(trail_[k], J, g.dx);  // given at the substep's start position
      trail_[k].drift += (vn - u_water) * dt;
    } else if (feedback_on) {
      own_impulse_[k] += J;
    }
    p_.set_force(k, f_nw);
    p_.set_velocity(k, vn);
  });
  if (slip_cap) st.slip_capped += size_t(parallel_sum(ni, [&](int64_t i) { return double(flag_[size_t(i)]); }));
  laps.lap("bubbles.sub_coupling_integrate");
  acc_.add_impulses(p_, impulse_, 1.0f);  // at the substep's start positions (where u was sampled)
  laps.lap("bubbles.sub_reactions");

  // Move with walls and obstacles, and popping (§3.3) at the new position in the same
  // pass: a centre in air -> removed, its momentum m_eff v handed to the water. A
  // non-finite state ends the step (NumericalError) before anything pops.
  const bool pop_test = phi.count() != 0;
  const double nonfinite = parallel_max(ni, [&](int64_t i) {
    const size_t k = size_t(i);
    Vec3f v = p_.velocity(k);
    const Vec3f x = move_bubble(g, solid, p_.position(k), v, p_.radius[k], dt);
    p_.set_position(k, x);
    p_.set_velocity(k, v);
    const bool pop = pop_test && sample_cell(g, phi, x) > 0.0f;
    flag_[k] = pop ? 1 : 0;
    impulse_[k] = pop ? v * effective_mass(p_.radius[k], pr) : Vec3f{};
    return finite3(x) && finite3(v) ? 0.0 : 1.0;
  });
  if (nonfinite > 0.0) throw NumericalError("bubbles: non-finite bubble state at substep " + std::to_string(step_));
  ++step_;
  const size_t popped = pop_test ? size_t(parallel_sum(ni, [&](int64_t i) { return double(flag_[size_t(i)]); })) : 0;
  if (popped != 0) {
    acc_.add_impulses(p_, impulse_, 1.0f);
    remove_flagged(&st.popped);
    refresh_radius_range();
  }
  laps.lap("bubbles.sub_move_pop");
}

void BubbleSystem::save_state(StateWriter& w, const std::string& prefix) const {
  const std::string k = prefix + ".";
  const BubbleParticles& p = p_;
  const std::vector<float>* fields[] = {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.radius, &p.mass,
                                        &p.density, &p.pressure, &p.fx, &p.fy, &p.fz};
  for (size_t f = 0; f < std::size(fields); ++f) w.put_vector(k + "p" + std::to_string(f), *fields[f]);
  w.put_vector(k + "ids", ids_);
  w.put_vector(k + "trail", trail_);
  std::vector<uint64_t> rng;
  for (const Pcg32& g : emitter_rng_) rng.push_back(g.state()), rng.push_back(g.increment());
  w.put_vector(k + "emitter_rng", rng);
  w.put_vector(k + "emitter_carry", emitter_carry_);
  const uint64_t counters[] = {next_id_, step_, refused_total_, pending_refusals_, neighbor_capped_total_,
                               slip_capped_total_};
  w.put(k + "counters", counters);
  w.put(k + "time", time_);
}

void BubbleSystem::load_state(const StateReader& r, const std::string& prefix) {
  const std::string k = prefix + ".";
  BubbleParticles& p = p_;
  std::vector<float>* fields[] = {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.radius, &p.mass,
                                  &p.density, &p.pressure, &p.fx, &p.fy, &p.fz};
  for (size_t f = 0; f < std::size(fields); ++f) *fields[f] = r.get_vector<float>(k + "p" + std::to_string(f));
  for (size_t f = 1; f < std::size(fields); ++f)
    if (fields[f]->size() != p.x.size()) r.mismatch(k + "p" + std::to_string(f), "bubble count differs between fields");
  ids_ = r.get_vector<uint32_t>(k + "ids");
  trail_ = r.get_vector<OwnTrail>(k + "trail");
  if (ids_.size() != p.x.size()) r.mismatch(k + "ids", "one id per bubble expected");
  if (trail_.size() != p.x.size()) r.mismatch(k + "trail", "one trail per bubble expected");
  const std::vector<uint64_t> rng = r.get_vector<uint64_t>(k + "emitter_rng");
  if (rng.size() != 2 * emitter_rng_.size()) r.mismatch(k + "emitter_rng", "emitter count differs from the scene's");
  for (size_t e = 0; e < emitter_rng_.size(); ++e) emitter_rng_[e].restore(rng[2 * e], rng[2 * e + 1]);
  emitter_carry_ = r.get_vector<double>(k + "emitter_carry");
  if (emitter_carry_.size() != emitter_rng_.size()) r.mismatch(k + "emitter_carry", "emitter count differs");
  using Counters = std::array<uint64_t, 6>;
  const Counters c = r.get<Counters>(k + "counters");
  next_id_ = uint32_t(c[0]);
  step_ = c[1];
  refused_total_ = size_t(c[2]);
  pending_refusals_ = size_t(c[3]);
  neighbor_capped_total_ = size_t(c[4]);
  slip_capped_total_ = size_t(c[5]);
  time_ = r.get<double>(k + "time");
  refresh_radius_range();
}

}  // namespace bubbles
