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
struct OwnTrail {
  Vec3f drift{};              ///< displacement relative to the water since birth (m)
  uint32_t count = 0;         ///< deposits held, oldest first
  uint32_t current_from = 0;  ///< deposits [current_from, count) were given in the current grid step
  Vec3f tag[kTrailCap]{};     ///< drift at deposition (m)
  Vec3f impulse[kTrailCap]{}; ///< reaction impulse on the water (N s)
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

/// u_self (m/s) at the bubble whose centre is at cell-space point c, from the deposits
/// [from, to) of its trail; dx the cell size (m), inv_mass = 1 / (rho dx^3) (1/kg).
inline Vec3f self_induced_velocity(const OwnTrail& tr, Vec3f c, float dx, float inv_mass, uint32_t from,
                                   uint32_t to) {
  Vec3f u{};
  if (from >= to) return u;
  const float inv_dx = 1.0f / dx;
  // Per axis d: overlap for the components a != d (faces at cell centres along d) and for
  // a == d (faces half a cell lower along d: both points shifted by 1/2).
  const HatOverlapAt centre[3] = {HatOverlapAt(c.x), HatOverlapAt(c.y), HatOverlapAt(c.z)};
  const HatOverlapAt face[3] = {HatOverlapAt(c.x + 0.5f), HatOverlapAt(c.y + 0.5f), HatOverlapAt(c.z + 0.5f)};
  for (uint32_t h = from; h < to; ++h) {
    const Vec3f y = c - (tr.drift - tr.tag[h]) * inv_dx;  // deposit point now, cell space
    float k_centre[3], k_face[3];
    for (int d = 0; d < 3; ++d) {
      k_centre[d] = centre[d].value(y[d]);
      k_face[d] = face[d].value(y[d] + 0.5f);
    }
    u.x += tr.impulse[h].x * k_face[0] * k_centre[1] * k_centre[2];
    u.y += tr.impulse[h].y * k_centre[0] * k_face[1] * k_centre[2];
    u.z += tr.impulse[h].z * k_centre[0] * k_centre[1] * k_face[2];
  }
  return u * inv_mass;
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
    const Vec3f off = tr.drift - tr.tag[h];
    if (std::fabs(off.x) < 2.0f * dx && std::fabs(off.y) < 2.0f * dx && std::fabs(off.z) < 2.0f * dx) {
      tr.tag[w] = tr.tag[h];
      tr.impulse[w] = tr.impulse[h];
      ++w;
    }
    if (h + 1 == tr.current_from) current_from = w;
  }
  tr.count = w;
  tr.current_from = current_from;
  auto merge = [](Vec3f& tag, Vec3f& imp, Vec3f tag2, Vec3f imp2) {
    const float a = length(imp), b = length(imp2);
    if (a + b > 0.0f) tag = (tag * a + tag2 * b) * (1.0f / (a + b));
    imp += imp2;
  };
  if (tr.count > tr.current_from) {  // merge only into a deposit of the current grid step
    const Vec3f off = tr.drift - tr.tag[tr.count - 1];
    const float m = kTrailMergeCells * dx;
    if (std::fabs(off.x) < m && std::fabs(off.y) < m && std::fabs(off.z) < m) {
      merge(tr.tag[tr.count - 1], tr.impulse[tr.count - 1], tr.drift, J);
      return;
    }
  }
  if (tr.count == uint32_t(kTrailCap)) {
    merge(tr.tag[0], tr.impulse[0], tr.tag[1], tr.impulse[1]);
    for (uint32_t h = 1; h + 1 < tr.count; ++h) tr.tag[h] = tr.tag[h + 1], tr.impulse[h] = tr.impulse[h + 1];
    --tr.count;
    // A merged past + current pair counts as current (the smaller, lambda-weighted correction).
    tr.current_from = tr.current_from >= 2 ? tr.current_from - 1 : 0;
  }
  tr.tag[tr.count] = tr.drift;
  tr.impulse[tr.count] = J;
  ++tr.count;
}

}  // namespace bubbles
