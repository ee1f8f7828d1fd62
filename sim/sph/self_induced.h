#pragma once
/// Self-induced velocity of a two-way coupled bubble (point-particle correction in the
/// spirit of Horwitz & Mani 2016, J. Comput. Phys. 318:85, and Balachandar, Liu & Lakhote
/// 2019, J. Comput. Phys. 376:160; derivation for this coupling in docs/bubbles.md §7).
///
/// A bubble's drag/lift reaction J (N s per substep) is spread onto the MAC faces with the
/// trilinear weights w_f that also interpolate u (grid_transfer.h). The water it pushes
/// stays, to first order, where it was pushed and moves on with the local water, so the
/// velocity the bubble later samples contains its own disturbance
///     u_self,a(x) = 1/(rho dx^3) sum_h J_h,a K_a(x, y_h),
///     K_a(x, y) = sum_{faces f of axis a} w_f(x) w_f(y) = prod_d k1(s_d, t_d),
/// y_h the deposit's point now (where it was deposited, carried with the water since), s, t
/// the face-cell coordinates of x and y for axis a (cell space + 1/2 along a), and the 1-D
/// overlap of hat functions k1(s, t) = sum_i hat(s - i) hat(t - i), zero for |s - t| >= 2.
/// (The trilinear weights are a product of 1-D hats, hence the product.) Drag laws are
/// defined against the undisturbed water, so the driver subtracts u_self from the sampled
/// velocity before evaluating drag and lift (bubble_system.h).
///
/// Each bubble keeps an OwnTrail: its drift relative to the water (integral of (v - u) dt,
/// u the water velocity sampled at the bubble) and up to kTrailCap deposits tagged with the
/// drift at deposition (and which of them belong to the current grid step), so a
/// deposit's offset from the bubble is drift_now - drift_then
/// (the deposit moves with the water, the bubble relative to it). Deposits closer than
/// kTrailMergeCells (in every axis) to the newest are merged into it (impulse summed,
/// tag |J|-weighted); deposits whose offset reaches 2 cells along any axis no longer
/// overlap (K = 0) and are dropped; when the trail is full the two oldest are merged.
///
/// Index space: one bubble at a time (pure kernels). Units SI: m, s, N s, m/s; cell-space
/// points as GridDesc::to_cell_space (cell centres at integers). The model ignores the
/// clamping of stencils at the domain border (interior formula) and the projection's
/// removal of the trail's divergent part near its head (measured: the grid keeps ~0.9 of
/// the modelled disturbance, docs/bubbles.md §7).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include "sim/core/vec.h"

namespace bubbles {

/// Deposits a trail holds (each ~ kTrailMergeCells apart: 8 x 0.25 = 2 cells of support).
inline constexpr int kTrailCap = 8;
/// Deposits within this many cells (per axis) of the newest one are merged into it.
inline constexpr float kTrailMergeCells = 0.25f;

/// One bubble's own recent reactions (see the file comment).
/// Deposits are stored by component (tag_[d][h]), so the velocity sums below run over all
/// kTrailCap entries in vector registers.
struct OwnTrail {
  Vec3f drift{};              ///< displacement relative to the water since birth (m)
  uint32_t count = 0;         ///< deposits held, oldest first
  uint32_t current_from = 0;  ///< deposits [current_from, count) were given in the current grid step
  float tag_[3][kTrailCap]{}; ///< drift at deposition (m), component d of deposit h
  float imp_[3][kTrailCap]{}; ///< reaction impulse on the water (N s)

  Vec3f tag(uint32_t h) const { return {tag_[0][h], tag_[1][h], tag_[2][h]}; }
  Vec3f impulse(uint32_t h) const { return {imp_[0][h], imp_[1][h], imp_[2][h]}; }
  void set(uint32_t h, Vec3f tag, Vec3f impulse) {
    for (int d = 0; d < 3; ++d) tag_[d][h] = tag[d], imp_[d][h] = impulse[d];
  }
};

/// 1-D overlap of unit hat functions centred on the integers: sum_i hat(s - i) hat(t - i),
/// hat(x) = max(0, 1 - |x|). Symmetric, k1(s, s) = (1-f)^2 + f^2 (f = frac s), zero for
/// |s - t| >= 2, and sum over the lattice translates of t integrates to 1.
inline float hat_overlap_1d(float s, float t);

/// hat_overlap_1d(s, t) for a fixed s, its floor and fraction taken once (the bubble's
/// side of the overlap); value(t) == hat_overlap_1d(s, t) bitwise.
struct HatOverlapAt {
  float i0, f;
  explicit HatOverlapAt(float s) {
    i0 = float(int(s));  // floor without the libm call (|s| < 2^31 in cell space)
    if (i0 > s) i0 -= 1.0f;
    f = s - i0;
  }
  float value(float t) const {
    const float a = 1.0f - std::fabs(t - i0), b = 1.0f - std::fabs(t - i0 - 1.0f);
    return (1.0f - f) * (a > 0.0f ? a : 0.0f) + f * (b > 0.0f ? b : 0.0f);
  }
};

/// The terms J_h,a K_a(x, y_h) (N s, without the 1/(rho dx^3)) of every deposit slot h of
/// tr (slots past count hold finite stale values; callers sum only [from, to)), for the
/// bubble at cell-space point c: one branch-free loop over the kTrailCap slots, which the
/// compiler vectorises. Per axis d the overlap at the cell centres (components a != d) and
/// half a cell lower (a == d).
inline void self_induced_terms(const OwnTrail& tr, Vec3f c, float inv_dx, float out[3][kTrailCap]) {
  const HatOverlapAt centre[3] = {HatOverlapAt(c.x), HatOverlapAt(c.y), HatOverlapAt(c.z)};
  const HatOverlapAt face[3] = {HatOverlapAt(c.x + 0.5f), HatOverlapAt(c.y + 0.5f), HatOverlapAt(c.z + 0.5f)};
  for (int h = 0; h < kTrailCap; ++h) {
    float k_centre[3], k_face[3];
    for (int d = 0; d < 3; ++d) {
      const float y = c[d] - (tr.drift[d] - tr.tag_[d][h]) * inv_dx;  // deposit point now, cell space
      k_centre[d] = centre[d].value(y);
      k_face[d] = face[d].value(y + 0.5f);
    }
    out[0][h] = tr.imp_[0][h] * k_face[0] * k_centre[1] * k_centre[2];
    out[1][h] = tr.imp_[1][h] * k_centre[0] * k_face[1] * k_centre[2];
    out[2][h] = tr.imp_[2][h] * k_centre[0] * k_centre[1] * k_face[2];
  }
}

/// Sum of the terms [from, to) in deposit order.
inline Vec3f sum_terms(const float t[3][kTrailCap], uint32_t from, uint32_t to) {
  Vec3f u{};
  for (uint32_t h = from; h < to; ++h) u.x += t[0][h], u.y += t[1][h], u.z += t[2][h];
  return u;
}

/// u_self (m/s) at the bubble whose centre is at cell-space point c, from the deposits
/// [from, to) of its trail; dx the cell size (m), inv_mass = 1 / (rho dx^3) (1/kg).
inline Vec3f self_induced_velocity(const OwnTrail& tr, Vec3f c, float dx, float inv_mass, uint32_t from,
                                   uint32_t to) {
  if (from >= to) return Vec3f{};
  float t[3][kTrailCap];
  self_induced_terms(tr, c, 1.0f / dx, t);
  return sum_terms(t, from, to) * inv_mass;
}

/// Both parts of the trail's u_self from one evaluation of the terms: the deposits of
/// earlier grid steps [0, current_from) into `earlier`, the current step's
/// [current_from, count) into `now`; each bitwise equal to self_induced_velocity over its range.
inline void self_induced_velocity_split(const OwnTrail& tr, Vec3f c, float dx, float inv_mass, Vec3f& earlier,
                                        Vec3f& now) {
  earlier = Vec3f{};
  now = Vec3f{};
  if (tr.count == 0) return;
  float t[3][kTrailCap];
  self_induced_terms(tr, c, 1.0f / dx, t);
  if (tr.current_from > 0) earlier = sum_terms(t, 0, tr.current_from) * inv_mass;
  if (tr.count > tr.current_from) now = sum_terms(t, tr.current_from, tr.count) * inv_mass;
}

inline float hat_overlap_1d(float s, float t) { return HatOverlapAt(s).value(t); }

/// u_self (m/s) of the whole trail (see above).
inline Vec3f self_induced_velocity(const OwnTrail& tr, Vec3f c, float dx, float inv_mass) {
  return self_induced_velocity(tr, c, dx, inv_mass, 0, tr.count);
}


/// Starts a new grid step: every deposit held so far counts as given in earlier steps
/// (already in the grid's u), and the next one opens a new entry.
inline void begin_trail_step(OwnTrail& tr) { tr.current_from = tr.count; }

/// Records the reaction J (N s) given at the bubble's current drift (call before
/// advancing the drift), dx the cell size (m); see the file comment for merging/dropping.
inline void record_own_impulse(OwnTrail& tr, Vec3f J, float dx) {
  // Drop deposits that no longer overlap (offset >= 2 cells along some axis). Offsets
  // only grow for a bubble that keeps moving; a stalled one keeps its deposits.
  uint32_t w = 0, current_from = 0;
  for (uint32_t h = 0; h < tr.count; ++h) {
    const Vec3f off = tr.drift - tr.tag(h);
    if (std::fabs(off.x) < 2.0f * dx && std::fabs(off.y) < 2.0f * dx && std::fabs(off.z) < 2.0f * dx) {
      if (w != h) tr.set(w, tr.tag(h), tr.impulse(h));
      ++w;
    }
    if (h + 1 == tr.current_from) current_from = w;
  }
  tr.count = w;
  tr.current_from = current_from;
  // Merges deposit (tag2, imp2) into slot h: impulse summed, tag |J|-weighted.
  auto merge = [&tr](uint32_t h, Vec3f tag2, Vec3f imp2) {
    Vec3f tag = tr.tag(h), imp = tr.impulse(h);
    const float a = length(imp), b = length(imp2);
    if (a + b > 0.0f) tag = (tag * a + tag2 * b) * (1.0f / (a + b));
    imp += imp2;
    tr.set(h, tag, imp);
  };
  if (tr.count > tr.current_from) {  // merge only into a deposit of the current grid step
    const Vec3f off = tr.drift - tr.tag(tr.count - 1);
    const float m = kTrailMergeCells * dx;
    if (std::fabs(off.x) < m && std::fabs(off.y) < m && std::fabs(off.z) < m) {
      merge(tr.count - 1, tr.drift, J);
      return;
    }
  }
  if (tr.count == uint32_t(kTrailCap)) {
    merge(0, tr.tag(1), tr.impulse(1));
    for (uint32_t h = 1; h + 1 < tr.count; ++h) tr.set(h, tr.tag(h + 1), tr.impulse(h + 1));
    --tr.count;
    // A merged past + current pair counts as current (the smaller, lambda-weighted correction).
    tr.current_from = tr.current_from >= 2 ? tr.current_from - 1 : 0;
  }
  tr.set(tr.count, tr.drift, J);
  ++tr.count;
}

}  // namespace bubbles
