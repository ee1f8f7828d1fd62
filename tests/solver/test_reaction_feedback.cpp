// The water feedback of the bubble substeps (sim/sph/reaction_feedback.h): sampling the
// accumulated face impulses back at a point is the velocity interpolation applied to the
// velocity change J_f / (rho dx^3) the impulses will cause, and the own-impulse mass is
// the water mass an impulse at that point moves: both checked against direct oracles.
#include <gtest/gtest.h>

#include <cmath>
#include "sim/core/rng.h"
#include "sim/sph/reaction_feedback.h"

namespace bubbles {
namespace {

GridDesc grid8() {
  GridDesc g;
  g.res = Vec3i(8, 8, 8);
  g.dx = 0.01f;
  g.origin = Vec3f(0.0f);
  return g;
}

TEST(ReactionFeedback, IsTheInterpolatedVelocityChangeOfTheAccumulatedImpulses) {
  // Oracle: apply the impulses to a zero velocity field as accelerations over dt = 1 s
  // (apply_to), then interpolate that field with sample_velocity.
  const GridDesc g = grid8();
  ReactionAccumulator acc(g, nullptr);
  Pcg32 rng(11, 1);
  std::vector<float> x, y, z;
  std::vector<Vec3f> f;
  for (int n = 0; n < 20; ++n) {
    x.push_back(rng.uniform(0.01f, 0.07f));
    y.push_back(rng.uniform(0.01f, 0.07f));
    z.push_back(rng.uniform(0.01f, 0.07f));
    f.push_back(Vec3f(rng.uniform(-1e-4f, 1e-4f), rng.uniform(-1e-4f, 1e-4f), rng.uniform(-1e-4f, 1e-4f)));
  }
  acc.add_impulses(x, y, z, f, 1.0f);
  MacVelocity du;
  du.resize(g);
  acc.apply_to(du, 1.0f, 998.0f);
  for (int n = 0; n < 50; ++n) {
    const Vec3f p(rng.uniform(0.0f, 0.08f), rng.uniform(0.0f, 0.08f), rng.uniform(0.0f, 0.08f));
    const ReactionFeedback fb = sample_reaction_feedback(acc, p, 998.0f);
    const Vec3f want = sample_velocity(g, du, p);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(fb.du[a], want[a], 1e-5f * std::fabs(want[a]) + 1e-9f) << n << " axis " << a;
  }
}

TEST(ReactionFeedback, FusedVelocitySampleGivesTheSameFeedbackAndVelocityBitwise) {
  // Oracle: sample_velocity and sample_reaction_feedback, the separate samplers the fused
  // one (one stencil per axis) must reproduce exactly, at points inside and outside the grid.
  const GridDesc g = grid8();
  ReactionAccumulator acc(g, nullptr);
  Pcg32 rng(12, 3);
  std::vector<float> x, y, z;
  std::vector<Vec3f> f;
  for (int n = 0; n < 20; ++n) {
    x.push_back(rng.uniform(0.01f, 0.07f));
    y.push_back(rng.uniform(0.01f, 0.07f));
    z.push_back(rng.uniform(0.01f, 0.07f));
    f.push_back(Vec3f(rng.uniform(-1e-4f, 1e-4f), rng.uniform(-1e-4f, 1e-4f), rng.uniform(-1e-4f, 1e-4f)));
  }
  acc.add_impulses(x, y, z, f, 1.0f);
  MacVelocity u;
  u.resize(g);
  for (int a = 0; a < 3; ++a)
    for (size_t i = 0; i < u[a].count(); ++i) u[a].data()[i] = rng.uniform(-1.0f, 1.0f);
  const double inv_mass = 1.0 / (998.0 * double(g.dx) * g.dx * g.dx);
  const std::vector<double>* J[3] = {&acc.face_impulse(0), &acc.face_impulse(1), &acc.face_impulse(2)};
  for (int n = 0; n < 200; ++n) {
    const Vec3f p(rng.uniform(-0.01f, 0.09f), rng.uniform(-0.01f, 0.09f), rng.uniform(-0.01f, 0.09f));
    Vec3f du, inv_own;
    const Vec3f v = sample_velocity_with_feedback(g, u, J, inv_mass, p, &du, &inv_own);
    const Vec3f want_v = sample_velocity(g, u, p);
    const ReactionFeedback fb = sample_reaction_feedback(acc, p, 998.0f);
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(v[a], want_v[a]) << n << " axis " << a;
      EXPECT_EQ(du[a], fb.du[a]) << n << " axis " << a;
      EXPECT_NEAR(1.0f / inv_own[a], fb.own_mass[a], 1e-6f * fb.own_mass[a]) << n << " axis " << a;
    }
  }
}

TEST(ReactionFeedback, OwnMassIsWhatAnImpulseHereMovesItself) {
  // An impulse J spread from x and sampled back at x changes du by J / M(x): M is
  // rho dx^3 / sum w^2, between rho dx^3 (x on a face) and 8 rho dx^3 (x at the centre of
  // the face stencil, all eight weights 1/8).
  const GridDesc g = grid8();
  const float rho = 998.0f;
  const double cell_mass = double(rho) * 1e-6;
  Pcg32 rng(5, 1);
  for (int n = 0; n < 30; ++n) {
    const Vec3f p(rng.uniform(0.015f, 0.065f), rng.uniform(0.015f, 0.065f), rng.uniform(0.015f, 0.065f));
    ReactionAccumulator acc(g, nullptr);
    const Vec3f J(2e-6f, -3e-6f, 1e-6f);
    acc.add_impulses(std::vector<float>{p.x}, std::vector<float>{p.y}, std::vector<float>{p.z}, std::vector<Vec3f>{J},
                     1.0f);
    const ReactionFeedback fb = sample_reaction_feedback(acc, p, rho);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(fb.du[a], J[a] / fb.own_mass[a], 1e-4f * std::fabs(J[a] / fb.own_mass[a]));
      EXPECT_GE(fb.own_mass[a], cell_mass * (1 - 1e-5));
      EXPECT_LE(fb.own_mass[a], 8 * cell_mass * (1 + 1e-5));
    }
  }
  // At the centre of a u-face stencil (x on a cell centre's x... : faces at i, i+1 along x
  // are 1/2 each; y, z at face-centre half-way) every weight is 1/8: M = 8 rho dx^3.
  ReactionAccumulator acc(g, nullptr);
  const Vec3f c(0.035f, 0.04f, 0.04f);  // x: cell centre; y, z: between face centres
  acc.add_impulses(std::vector<float>{c.x}, std::vector<float>{c.y}, std::vector<float>{c.z},
                   std::vector<Vec3f>{Vec3f(1e-6f, 0, 0)}, 1.0f);
  EXPECT_NEAR(sample_reaction_feedback(acc, c, rho).own_mass.x, 8 * cell_mass, 1e-4 * cell_mass);
}

}  // namespace
}  // namespace bubbles
