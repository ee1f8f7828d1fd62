#pragma once
/// The water's answer to the bubbles within one grid step (two-way coupling that stays
/// stable when bubbles are heavy next to their cell's water).
///
/// The grid velocity is changed once per grid step (Hong et al. 2008 §3.3), but the
/// bubbles must not take their substeps against a water velocity that ignores what they
/// have already given it: a bubble whose added mass m_eff exceeds the water mass of its
/// stencil (r > ~0.6 dx, or a few overlapping bubbles in a cell) drags the frozen u along
/// for every substep, the water then receives the whole impulse at once and its
/// relative velocity flips and grows (measured: 5.8e3 m/s in the radius-2dx hard case).
/// So each substep samples, besides u, the velocity change the impulses accumulated so
/// far this grid step will cause,
///     du_a(x) = sum_f w_f(x) J_f / (rho dx^3)            (f: faces of axis a),
/// with the same trilinear MAC weights as the velocity interpolation (J_f from the
/// ReactionAccumulator, N s). The grid itself is still updated once. In the same pass it
/// returns the water mass the bubble's own impulse acts on, M_a = rho dx^3 / sum_f w_f^2
/// (its own impulse J spread and sampled back at x changes du by J sum w^2 / (rho dx^3)),
/// which the drag-implicit integration uses as the partner of a two-body exchange.
///
/// Index space: one query point at a time; face arrays in MacVelocity::comp[a] layout
/// (x fastest, sized g.face_res(a)). Units SI.
#include <algorithm>
#include <cmath>
#include <vector>
#include "sim/core/vec.h"
#include "sim/grid/mac_grid.h"
#include "sim/sph/corner_stencil.h"
#include "sim/sph/grid_transfer.h"

namespace bubbles {

/// What one feedback query returns.
struct ReactionFeedback {
  Vec3f du;         ///< velocity change (m/s) of the water at x implied by the impulses so far
  Vec3f own_mass;   ///< M_a = rho dx^3 / sum_f w_f^2 (kg): water mass an impulse at x moves, per axis
};

/// Sums over the 8 corners of `st` (in its corner order, double): sum_f w_f J_f into *sum
/// and sum_f w_f^2 into *w2, w_f the trilinear weights.
inline void corner_feedback(const CornerStencil& st, const double* J, double* sum, double* w2) {
  const double wx[2] = {double(1.0f - st.f[0]), double(st.f[0])}, wy[2] = {double(1.0f - st.f[1]), double(st.f[1])},
               wz[2] = {double(1.0f - st.f[2]), double(st.f[2])};
  double s = 0, q = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const double w = wx[corner & 1] * wy[(corner >> 1) & 1] * wz[corner >> 2];
    s += w * J[st.idx[corner]];
    q += w * w;
  }
  *sum = s;
  *w2 = q;
}

/// sum_f w_f^2 over the 8 corners of `st`: corner_feedback's *w2 (bitwise), without J.
inline double corner_weight_squares(const CornerStencil& st) {
  const double wx[2] = {double(1.0f - st.f[0]), double(st.f[0])}, wy[2] = {double(1.0f - st.f[1]), double(st.f[1])},
               wz[2] = {double(1.0f - st.f[2]), double(st.f[2])};
  double q = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const double w = wx[corner & 1] * wy[(corner >> 1) & 1] * wz[corner >> 2];
    q += w * w;
  }
  return q;
}

/// Trilinear sample of face impulses (N s) of axis a at world point x, returned as a
/// velocity change (m/s) for water of density rho, plus the own-impulse mass (see file).
/// The clamping matches TrilinearStencil, so weights are those of sample_face.
inline void sample_face_feedback(const GridDesc& g, const std::vector<double>& J, int a, Vec3f x, double inv_mass,
                                 float& du, float& own_mass) {
  Vec3f c = g.to_cell_space(x);
  c[a] += 0.5f;
  double sum = 0, w2 = 0;
  corner_feedback(corner_stencil(g.face_res(a), c), J.data(), &sum, &w2);
  du = float(sum * inv_mass);
  own_mass = float(1.0 / (inv_mass * std::max(w2, 1e-12)));
}

/// The feedback of all three axes at x from the impulses accumulated so far in acc, for
/// water of density rho (kg/m^3).
inline ReactionFeedback sample_reaction_feedback(const ReactionAccumulator& acc, Vec3f x, float rho) {
  const GridDesc& g = acc.grid();
  const double inv_mass = 1.0 / (double(rho) * double(g.dx) * g.dx * g.dx);
  ReactionFeedback r;
  for (int a = 0; a < 3; ++a) sample_face_feedback(g, acc.face_impulse(a), a, x, inv_mass, r.du[a], r.own_mass[a]);
  return r;
}

/// Water velocity at world point x (m/s), bitwise equal to sample_velocity(g, u, x), and,
/// when J is not null (J[a] the face impulses of axis a, N s, e.g.
/// ReactionAccumulator::face_impulse), the feedback of sample_reaction_feedback at x
/// (du bitwise equal; inv_own_mass[a] = 1 / M_a = inv_mass sum_f w_f^2 in 1/kg, the
/// inverse of ReactionFeedback::own_mass up to its rounding) from ONE stencil per axis, so
/// a bubble reads each face block once per substep. inv_mass = 1 / (rho dx^3) (1/kg).
/// With J null and inv_own_mass not null only 1 / M_a is written (du untouched): for when
/// every face impulse is known to be zero.
inline Vec3f sample_velocity_with_feedback(const GridDesc& g, const MacVelocity& u,
                                           const std::vector<double>* const* J, double inv_mass, Vec3f x,
                                           Vec3f* du, Vec3f* inv_own_mass) {
  Vec3f out;
  const Vec3f c0 = g.to_cell_space(x);
  for (int a = 0; a < 3; ++a) {
    const Array3f& comp = u[a];
    const Vec3i n = comp.size();
    Vec3f c = c0;
    c[a] += 0.5f;
    const CornerStencil st = corner_stencil(n, c);  // = TrilinearStencil's clamps, no libm calls
    out[a] = st.value(comp.data());
    if (inv_own_mass == nullptr) continue;
    // Feedback: the double weights of sample_face_feedback, in its corner order.
    double sum = 0, w2 = 0;
    if (J != nullptr) {
      corner_feedback(st, J[a]->data(), &sum, &w2);
      (*du)[a] = float(sum * inv_mass);
    } else {
      w2 = corner_weight_squares(st);
    }
    (*inv_own_mass)[a] = float(inv_mass * std::max(w2, 1e-12));
  }
  return out;
}

}  // namespace bubbles
