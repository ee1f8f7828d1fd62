// The self-induced velocity model of a two-way coupled bubble (sim/sph/self_induced.h):
// the velocity a bubble's own deposits induce at its stencil, checked against the brute
// force (spread the same impulses with the ReactionAccumulator, sample them back with the
// water-feedback sampler), and the trail's bookkeeping (merge, drop, cap).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>
#include "sim/core/rng.h"
#include "sim/sph/grid_transfer.h"
#include "sim/sph/reaction_feedback.h"
#include "sim/sph/self_induced.h"

namespace bubbles {
namespace {

GridDesc grid12() {
  GridDesc g;
  g.res = Vec3i(12, 12, 12);
  g.dx = 0.01f;
  g.origin = Vec3f(0.0f);
  return g;
}

TEST(SelfInduced, HatOverlapIsTheFaceSumOfTwoHatsAndVanishesBeyondTwoCells) {
  // Oracle: sum_i hat(s - i) hat(t - i) over i in [-5, 5] by brute force.
  auto hat = [](double x) { return std::max(0.0, 1.0 - std::fabs(x)); };
  Pcg32 rng(3, 1);
  for (int n = 0; n < 200; ++n) {
    const float s = rng.uniform(-2.0f, 2.0f), t = s + rng.uniform(-2.5f, 2.5f);
    double ref = 0;
    for (int i = -6; i <= 6; ++i) ref += hat(s - i) * hat(t - i);
    EXPECT_NEAR(hat_overlap_1d(s, t), ref, 1e-6) << s << " " << t;
    if (std::fabs(s - t) >= 2.0f) {
      EXPECT_EQ(hat_overlap_1d(s, t), 0.0f);
    }
  }
  // Integral over t of k1(s, t) is 1 (each hat integrates to 1): midpoint rule, 1e-6.
  double integral = 0;
  const int m = 40000;
  for (int k = 0; k < m; ++k) integral += hat_overlap_1d(0.3f, -2.0f + 4.0f * (float(k) + 0.5f) / m) * (4.0 / m);
  EXPECT_NEAR(integral, 1.0, 1e-6);
}

TEST(SelfInduced, EqualsTheFeedbackSampleOfTheBubblesOwnDeposits) {
  // A bubble that deposited impulses J_h at points y_h within 2 cells of its position x
  // (interior of the grid, so no stencil is clamped): the model must equal the velocity
  // change the spread impulses cause at x (sample_reaction_feedback, itself checked
  // against apply_to + sample_velocity in tests/solver/test_reaction_feedback.cpp).
  // Tolerance: float rounding of ~10 terms of size |J|/(rho dx^3), 1e-5 of the largest.
  const GridDesc g = grid12();
  const float rho = 998.0f;
  const float inv_mass = float(1.0 / (double(rho) * g.dx * g.dx * g.dx));
  Pcg32 rng(7, 2);
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3f x(rng.uniform(0.045f, 0.075f), rng.uniform(0.045f, 0.075f), rng.uniform(0.045f, 0.075f));
    OwnTrail tr;
    tr.drift = Vec3f(rng.uniform(-1.0f, 1.0f), rng.uniform(-1.0f, 1.0f), rng.uniform(-1.0f, 1.0f));
    ReactionAccumulator acc(g, nullptr);
    std::vector<float> px, py, pz;
    std::vector<Vec3f> J;
    tr.count = uint32_t(1 + trial % kTrailCap);
    for (uint32_t h = 0; h < tr.count; ++h) {
      const Vec3f y = x + Vec3f(rng.uniform(-0.02f, 0.02f), rng.uniform(-0.02f, 0.02f), rng.uniform(-0.02f, 0.02f));
      // the deposit sits at x - (drift - tag) = y
      tr.set(h, tr.drift - (x - y),
             Vec3f(rng.uniform(-1e-5f, 1e-5f), rng.uniform(-1e-5f, 1e-5f), rng.uniform(-1e-5f, 1e-5f)));
      px.push_back(y.x), py.push_back(y.y), pz.push_back(y.z);
      J.push_back(tr.impulse(h));
    }
    acc.add_impulses(px, py, pz, J, 1.0f);
    const Vec3f ref = sample_reaction_feedback(acc, x, rho).du;
    const Vec3f model = self_induced_velocity(tr, g.to_cell_space(x), g.dx, inv_mass);
    const float scale = 1e-5f * inv_mass;
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(model[a], ref[a], 1e-5f * scale * float(tr.count)) << trial << " " << a;
  }
}

TEST(SelfInduced, HeldBubbleSeesExactlyItsAccumulatedOwnImpulse) {
  // A bubble held fixed in still water (drift never changes) pushing J every substep: the
  // deposits merge into one, and the model equals the feedback of the summed impulses
  // (oracle as above); the corrected water velocity u - u_self is then exactly zero.
  const GridDesc g = grid12();
  const float rho = 998.0f, inv_mass = float(1.0 / (double(rho) * g.dx * g.dx * g.dx));
  const Vec3f x(0.0537f, 0.0612f, 0.0581f);
  OwnTrail tr;
  ReactionAccumulator acc(g, nullptr);
  const Vec3f J(1e-6f, -3e-6f, 2e-6f);
  for (int s = 0; s < 20; ++s) {
    record_own_impulse(tr, J, g.dx);
    std::vector<float> px{x.x}, py{x.y}, pz{x.z};
    std::vector<Vec3f> f{J};
    acc.add_impulses(px, py, pz, f, 1.0f);
  }
  EXPECT_EQ(tr.count, 1u);
  const Vec3f u = sample_reaction_feedback(acc, x, rho).du;
  const Vec3f u_self = self_induced_velocity(tr, g.to_cell_space(x), g.dx, inv_mass);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(u[a] - u_self[a], 0.0f, 1e-5f * std::fabs(u[a])) << a;
}

TEST(SelfInduced, TrailDropsDepositsTwoCellsBehindAndKeepsItsCap) {
  const float dx = 0.01f;
  OwnTrail tr;
  // A bubble moving 0.3 cells per deposit along y relative to the water: deposits more
  // than 2 cells behind are dropped, so at most ceil(2 / 0.3) = 7 are held, each weight 1.
  for (int s = 0; s < 40; ++s) {
    record_own_impulse(tr, Vec3f(0.0f, 1.0f, 0.0f), dx);
    tr.drift.y += 0.3f * dx;
    EXPECT_LE(tr.count, uint32_t(kTrailCap));
    for (uint32_t h = 0; h < tr.count; ++h) EXPECT_LT(std::fabs(tr.drift.y - tr.tag(h).y), 2.0f * dx + 0.3f * dx);
  }
  EXPECT_EQ(tr.count, 7u);
  // A slow bubble (0.3 cells per deposit means nothing is merged; 0.01 cells per deposit
  // merges into the newest): impulse is conserved by merging and by the cap.
  OwnTrail slow;
  float total = 0;
  for (int s = 0; s < 100; ++s) {
    record_own_impulse(slow, Vec3f(0.0f, 1.0f, 0.0f), dx);
    total += 1.0f;
    slow.drift.y += (s % 2 ? 0.01f : 0.26f) * dx * 0.05f;  // 100 deposits within ~0.7 cells
  }
  float held = 0;
  for (uint32_t h = 0; h < slow.count; ++h) held += slow.impulse(h).y;
  EXPECT_FLOAT_EQ(held, total);
  EXPECT_LE(slow.count, uint32_t(kTrailCap));
}

// The one-pass split (the driver's) equals the two range sums bitwise, for trails with
// and without earlier-step and current-step deposits.
TEST(SelfInduced, SplitEqualsTheTwoRangeSumsBitwise) {
  Pcg32 rng(17, 3);
  const float dx = 0.01f, inv_mass = 1.0f / (1000.0f * dx * dx * dx);
  for (int trial = 0; trial < 200; ++trial) {
    OwnTrail tr;
    const int earlier = trial % 5, now = (trial / 5) % 5;
    for (int s = 0; s < earlier + now; ++s) {
      if (s == earlier) begin_trail_step(tr);
      record_own_impulse(tr, Vec3f(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)) * 1e-6f, dx);
      tr.drift += Vec3f(rng.uniform(-0.4f, 0.4f), rng.uniform(0.1f, 0.5f), rng.uniform(-0.4f, 0.4f)) * dx;
    }
    if (earlier + now == 0 || now == 0) begin_trail_step(tr);
    const Vec3f c(rng.uniform(2, 9), rng.uniform(2, 9), rng.uniform(2, 9));
    Vec3f a, b;
    self_induced_velocity_split(tr, c, dx, inv_mass, a, b);
    const Vec3f ra = self_induced_velocity(tr, c, dx, inv_mass, 0, tr.current_from);
    const Vec3f rb = self_induced_velocity(tr, c, dx, inv_mass, tr.current_from, tr.count);
    for (int d = 0; d < 3; ++d) {
      ASSERT_EQ(a[d], ra[d]) << trial;
      ASSERT_EQ(b[d], rb[d]) << trial;
    }
  }
}

}  // namespace
}  // namespace bubbles
