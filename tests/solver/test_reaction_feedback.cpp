// The water feedback of the bubble substeps (sim/sph/reaction_feedback.h): sampling the
// accumulated face impulses back at a point is the velocity interpolation applied to the
// velocity change J_f / (rho dx^3) the impulses will cause, and the own-impulse mass is
// the water mass an impulse at that point moves: both checked against direct oracles.
// The force phase caps each face's reaction at bubbles.max_reaction_accel
// (sim/solver/face_forces.h): checked face by face against u + dt (g + clamp(e)).
#include <gtest/gtest.h>

#include <cmath>
#include "sim/core/rng.h"
#include "sim/solver/face_forces.h"
#include "sim/solver/simulation.h"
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


/// Random face velocities (m/s) on grid8(), uniform in [-0.5, 0.5].
MacVelocity random_velocity(const GridDesc& g, uint64_t seed) {
  MacVelocity u(g);
  Pcg32 rng(seed, 2);
  for (int a = 0; a < 3; ++a)
    for (size_t n = 0; n < u[a].count(); ++n) u[a][n] = rng.uniform(-0.5f, 0.5f);
  return u;
}

TEST(ReactionCap, FaceAboveTheCapMovesByExactlyDtTimesGravityPlusTheCapAndIsCounted) {
  // Oracle: u + dt (g + a_max) (or - a_max), the same float operations, so bitwise; the
  // impulse is face_mass dt (+-a_max) per clamped face plus the unclamped ones (double,
  // 1e-12 relative: a few chunked double additions).
  const GridDesc g = grid8();
  const float a_max = 19.62f, dt = 2e-3f;
  const Vec3f grav(0.0f, -9.81f, 0.0f);
  const double mass = 998.0 * 1e-6;
  const MacVelocity u0 = random_velocity(g, 21);
  MacVelocity u = u0, ext(g);
  ext[0](3, 4, 4) = 7.0e4f;     // the crowd-one-cell reaction: ~70 000 g
  ext[1](4, 2, 5) = -3.0e2f;
  ext[2](1, 1, 1) = 19.63f;     // just above the cap
  ext[1](5, 5, 5) = 5.0f;       // below: unchanged
  const FaceForcesResult r = apply_face_forces(u, ext, grav, dt, mass, a_max);
  EXPECT_EQ(r.capped, 3);
  EXPECT_EQ(u[0](3, 4, 4), u0[0](3, 4, 4) + dt * (grav.x + a_max));
  EXPECT_EQ(u[1](4, 2, 5), u0[1](4, 2, 5) + dt * (grav.y - a_max));
  EXPECT_EQ(u[2](1, 1, 1), u0[2](1, 1, 1) + dt * (grav.z + a_max));
  EXPECT_EQ(u[1](5, 5, 5), u0[1](5, 5, 5) + dt * (grav.y + 5.0f));
  EXPECT_EQ(u[1](0, 0, 0), u0[1](0, 0, 0) + dt * (grav.y + 0.0f));
  const double md = mass * double(dt);
  EXPECT_NEAR(r.impulse[0], md * a_max, 1e-12 * md * a_max);
  EXPECT_NEAR(r.impulse[1], md * (5.0 - double(a_max)), 1e-12 * md * a_max);
  EXPECT_NEAR(r.impulse[2], md * a_max, 1e-12 * md * a_max);
  for (int a = 0; a < 3; ++a)
    for (size_t n = 0; n < ext[a].count(); ++n) ASSERT_EQ(ext[a][n], 0.0f) << "ext not cleared, axis " << a;
}

TEST(ReactionCap, BelowTheCapNothingChangesBitwise) {
  // Oracle: the uncapped force phase u + dt (g + e), face by face; every |e| < a_max.
  const GridDesc g = grid8();
  const float a_max = 19.62f, dt = 3e-3f;
  const Vec3f grav(0.5f, -9.81f, 0.25f);
  MacVelocity u = random_velocity(g, 22), ext(g);
  Pcg32 rng(23, 4);
  for (int a = 0; a < 3; ++a)
    for (size_t n = 0; n < ext[a].count(); ++n) ext[a][n] = rng.uniform(-19.6f, 19.6f);
  MacVelocity want = u;
  for (int a = 0; a < 3; ++a)
    for (size_t n = 0; n < u[a].count(); ++n) want[a][n] += dt * (grav[a] + ext[a][n]);
  const FaceForcesResult r = apply_face_forces(u, ext, grav, dt, 1e-3, a_max);
  EXPECT_EQ(r.capped, 0);
  for (int a = 0; a < 3; ++a) EXPECT_EQ(u[a].vector(), want[a].vector()) << "axis " << a;
}

TEST(ReactionCap, SimulationStepCountsCappedFacesAndReportsTheCappedImpulse) {
  // A face reaction of 1000 m/s^2 in still water enters the step's force phase as the
  // scene's cap (default 2 g): StepStats counts one face and reports rho dx^3 dt a_max.
  Scene s;
  s.domain.dx = 0.01f;
  s.domain.res = Vec3i(8, 8, 8);
  s.domain.min = Vec3f(0.0f);
  s.domain.max = Vec3f(0.08f);
  s.water = {Shape::box(Vec3f(0.0f), Vec3f(0.08f, 0.06f, 0.08f))};
  Simulation sim(s);
  ASSERT_FLOAT_EQ(s.bubbles.max_reaction_accel, 19.62f);
  sim.external_acceleration()[1](4, 3, 4) = 1000.0f;
  const double dt = 1e-3;
  const StepStats st = sim.step(dt);
  EXPECT_EQ(st.reactions_capped, 1);
  const double want = double(s.solver.density) * 1e-6 * double(float(dt)) * double(s.bubbles.max_reaction_accel);
  // 1e-6 relative: dx^3 is a float product (dx = 0.01 is not exact in float).
  EXPECT_NEAR(st.external_impulse[1], want, 1e-6 * want);
  EXPECT_EQ(st.external_impulse[0], 0.0);
  EXPECT_EQ(st.external_impulse[2], 0.0);
}

}  // namespace
}  // namespace bubbles
