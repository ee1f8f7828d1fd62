#include "sim/sph/bubble_system.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include "sim/core/error.h"
#include "sim/core/parallel.h"

namespace bubbles {
namespace {

/// Cell coordinate along axis a (floor, clamped to [0, res-1]; NaN -> 0) of world x.
int axis_cell(const GridDesc& g, float x, int a) {
  const float c = std::floor((x - g.origin[a]) / g.dx);
  const float hi = float(g.res[a] - 1);
  return !(c > 0.0f) ? 0 : (c < hi ? int(c) : g.res[a] - 1);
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
  const size_t removed = p_.remove_if(flag_);
  if (removed == 0) return;
  size_t w = 0;
  for (size_t n = 0; n < flag_.size(); ++n)
    if (flag_[n] == 0) ids_[w++] = ids_[n];
  ids_.resize(w);
  if (counter) *counter += removed;
}

void BubbleSystem::emit(const GridDesc& g, const SolidBoundary& solid, float dt, BubbleStepStats& st) {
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
      if (p_.size() >= s_.max_bubbles) {
        ++st.refused_cap;
        ++refused_total_;
        continue;
      }
      if (solid.cell_solid(c.x, c.y, c.z)) {
        ++st.refused_solid;
        continue;
      }
      p_.add(pos, em.velocity, r, mass_for_radius(r, float(s_.preset.fluid.rho_a)));
      ids_.push_back(next_id_++);
      ++st.emitted;
    }
  }
}

BubbleStepStats BubbleSystem::advance(const GridDesc& g, const SolidBoundary& solid, const MacVelocity& u,
                                      const Array3f& phi, float dt_grid, MacVelocity& external_accel, float rho_water,
                                      const MacVelocity* face_density) {
  BUBBLES_CHECK(dt_grid > 0.0f);
  BUBBLES_CHECK(rho_water > 0.0f);
  BUBBLES_CHECK(phi.count() == 0 || phi.size() == g.res);
  BubbleStepStats st;
  st.refused_cap = pending_refusals_;
  pending_refusals_ = 0;
  acc_.configure(g, &solid);  // zeroes the accumulator (once per grid step, §3.3)

  emit(g, solid, dt_grid, st);

  // Bubbles added from outside: clamp into the domain, drop those inside obstacles.
  flag_.assign(p_.size(), 0);
  for (size_t n = 0; n < p_.size(); ++n) {
    Vec3f x = p_.position(n);
    const float m = wall_margin(g, p_.radius[n]);
    for (int a = 0; a < 3; ++a) x[a] = clampv(x[a], g.origin[a] + m, g.origin[a] + float(g.res[a]) * g.dx - m);
    p_.set_position(n, x);
    const Vec3i c = cell_of(g, x);
    flag_[n] = solid.cell_solid(c.x, c.y, c.z) ? 1 : 0;
  }
  remove_flagged(&st.removed_in_solid);

  const BubblePreset& pr = s_.preset;
  if (pr.lift_on || s_.sph.vorticity_on) compute_vorticity(g, u, omega_grid_);  // once per grid step

  double remaining = double(dt_grid);
  st.dt_sub_min = dt_grid;
  while (remaining > 0.0 && st.substeps < s_.max_substeps && !p_.empty()) {
    // CFL: the fastest bubble (own speed or the water's) moves at most cfl * r_min.
    interpolate_velocity(g, u, p_, u_at_);
    const int64_t n = int64_t(p_.size());
    const double s_max = parallel_max(n, [&](int64_t i) {
      return std::max(length(p_.velocity(size_t(i))), length(u_at_[size_t(i)]));
    });
    const double r_min = -parallel_max(n, [&](int64_t i) { return -double(p_.radius[size_t(i)]); },
                                       -std::numeric_limits<double>::infinity());
    double dt = std::min(remaining, double(dt_grid) / s_.min_substeps);
    if (s_max > 0.0) dt = std::min(dt, double(s_.cfl) * r_min / s_max);
    dt = std::max(dt, remaining / double(s_.max_substeps - st.substeps));
    if (remaining - dt < 1e-6 * double(dt_grid)) dt = remaining;  // no sliver substeps
    substep(g, solid, u, phi, float(dt), st);
    remaining -= dt;
    st.substeps += 1;
    st.dt_sub_min = std::min(st.dt_sub_min, float(dt));
  }

  // Once per grid step (§3.3).
  std::array<double, 3> unapplied{};
  if (face_density) unapplied = acc_.apply_to(external_accel, dt_grid, *face_density);
  else acc_.apply_to(external_accel, dt_grid, rho_water);
  for (int a = 0; a < 3; ++a)
    st.impulse_to_grid[size_t(a)] =
        acc_.particle_impulse()[size_t(a)] - acc_.dropped_impulse()[size_t(a)] - unapplied[size_t(a)];
  st.bubbles = p_.size();
  time_ += double(dt_grid);
  return st;
}

void BubbleSystem::substep(const GridDesc& g, const SolidBoundary& solid, const MacVelocity& u, const Array3f& phi,
                           float dt, BubbleStepStats& st) {
  (void)u;  // u_at_ was interpolated by the caller at the substep's start positions
  const BubblePreset& pr = s_.preset;
  const size_t n = p_.size();
  const int64_t ni = int64_t(n);

  // Neighbour grid over the domain; cell >= the interaction radius (3x3x3 queries), grown
  // if the domain would need more than 4M cells (queries stay exact, only slower).
  float cell = std::max(sph_interaction_radius(p_, s_.sph), 1e-6f * g.dx);
  const Vec3f lo = g.origin, hi = g.origin + g.extent();
  Vec3i dims = neighbor_grid_dims_for_box(lo, hi, cell);
  while (dims.volume() > (int64_t(1) << 22)) {
    cell *= 1.5f;
    dims = neighbor_grid_dims_for_box(lo, hi, cell);
  }
  ngrid_.build(p_, lo, cell, dims);

  const bool need_omega = pr.lift_on || s_.sph.vorticity_on;
  if (need_omega) interpolate_vorticity(g, omega_grid_, p_, w_at_);

  // SPH density + pair forces (eqs. 3, 4, 7, 8) -> p_.f (overwrite).
  compute_sph_forces(p_, ngrid_, s_.sph.vorticity_on ? std::span<const Vec3f>(w_at_) : std::span<const Vec3f>(),
                     s_.sph, ForceWrite::kOverwrite);

  // Lone bubbles (no other bubble within the interaction radius) get the disturbance (§4.3).
  std::span<const uint8_t> lone;
  if (pr.disturbance_on) {
    const float rad = sph_interaction_radius(p_, s_.sph);
    lone_.assign(n, 0);
    parallel_for(ni, [&](int64_t i) {
      int others = 0;
      ngrid_.for_each_neighbor(p_.position(size_t(i)), rad, [&](uint32_t j, Vec3f, float) { others += j != uint32_t(i); });
      lone_[size_t(i)] = others == 0 ? 1 : 0;
    });
    lone = lone_;
  }

  // Non-exchanged forces: buoyancy (§4.4) and disturbance (§4.3) on top of the pair forces.
  // Drag and lift are taken below (drag implicitly), so the launcher runs without them.
  BubblePreset pb = pr;
  pb.drag_on = false;
  pb.lift_on = false;
  BubbleCouplingInputs in;
  in.u = u_at_;
  in.lone = lone;
  in.ids = ids_;
  in.seed = s_.seed;
  in.step = step_;
  add_bubble_coupling_forces(p_, in, pb, ForceWrite::kAdd);
  const Vec3f up = normalize(-pr.fluid.gravity);
  const bool terminal_drag = pr.buoyancy_on && pr.buoyancy_mode == BuoyancyMode::kTerminal && pr.drag_on;
  const float k_lift = pr.lift_k();

  // Integrate: semi-implicit in drag (file comment), reaction impulse per bubble.
  f_nw_.resize(n);
  impulse_.resize(n);
  parallel_for(ni, [&](int64_t i) {
    const size_t k = size_t(i);
    const float r = p_.radius[k];
    const float m = effective_mass(r, pr);
    Vec3f f_nw = p_.force(k);
    if (terminal_drag) {
      // terminal_force's F_drag(U_t) term, dropped above with drag_on = false.
      const double u_t = terminal_speed_for_radius(r, pr);
      f_nw += up * float(drag_k_for(r, u_t, pr) * double(r) * r * u_t * u_t);
    }
    const Vec3f v = p_.velocity(k), uu = u_at_[k], v_rel = v - uu;
    Vec3f f = f_nw;
    if (pr.lift_on) f += lift_force(v_rel, w_at_[k], bubble_volume(r), k_lift);  // eq. (6)
    float c = 0.0f;                                                             // eq. (5), linearised
    if (pr.drag_on) {
      const float sp = length(v_rel);
      c = float(drag_k_for(r, double(sp), pr) * double(r) * r * sp);
    }
    const float h = dt / m;
    const Vec3f vn = (v + (f + uu * c) * h) / (1.0f + h * c);
    // Water reaction J = -(m dv - dt F_nw) (N s), double from the stored floats.
    Vec3f J;
    for (int a = 0; a < 3; ++a) J[a] = float(-(double(m) * (double(vn[a]) - double(v[a])) - double(dt) * double(f_nw[a])));
    impulse_[k] = J;
    f_nw_[k] = f_nw;
    p_.set_force(k, f_nw);
    p_.set_velocity(k, vn);
  });
  acc_.add_impulses(p_, impulse_, 1.0f);  // at the substep's start positions (where u was sampled)

  // Move with walls and obstacles.
  parallel_for(ni, [&](int64_t i) {
    const size_t k = size_t(i);
    Vec3f v = p_.velocity(k);
    const Vec3f x = move_bubble(g, solid, p_.position(k), v, p_.radius[k], dt);
    p_.set_position(k, x);
    p_.set_velocity(k, v);
  });

  for (size_t k = 0; k < n; ++k)
    if (!finite3(p_.position(k)) || !finite3(p_.velocity(k)))
      throw NumericalError("bubbles: non-finite bubble state at substep " + std::to_string(step_));
  ++step_;

  // Popping (§3.3): centre in air -> removed, momentum m_eff v handed to the water.
  if (phi.count() == 0) return;
  flag_.assign(n, 0);
  size_t popped = 0;
  for (size_t k = 0; k < n; ++k) {
    const bool pop = sample_cell(g, phi, p_.position(k)) > 0.0f;
    flag_[k] = pop ? 1 : 0;
    impulse_[k] = pop ? p_.velocity(k) * effective_mass(p_.radius[k], pr) : Vec3f{};
    popped += pop ? 1 : 0;
  }
  if (popped == 0) return;
  acc_.add_impulses(p_, impulse_, 1.0f);
  remove_flagged(&st.popped);
}

}  // namespace bubbles
