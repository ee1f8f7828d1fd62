// Parity of the device reaction accumulator (DeviceBubbleSubstep::add_reaction_impulses,
// apply_reactions) with ReactionAccumulator, and of popping + stable compaction
// (flag_popped, remove_flagged) with sample_cell / BubbleParticles::remove_if.
#include <gtest/gtest.h>

#include <cstdio>

#include "sim/sph/bubble_forces.h"
#include "sim/sph/grid_transfer.h"
#include "sim/vulkan/sph/sph_bubble_substep.h"
#include "tests/vulkan/sph/sph_bubble_test_scene.h"
#include "tests/vulkan/vulkan_test_context.h"

namespace bubbles::gpu {
namespace {

using testing::bubble_test_grid;
using testing::bubble_test_phi;
using testing::bubble_test_solid;
using testing::random_bubbles;
using testing::rel_max_diff;

// Bubbles everywhere (inside the obstacle too: all 8 faces blocked, dropped), plus some
// exactly on the closed walls (unblocked weights all 0: equal shares) and outside (clamped).
BubbleParticles reaction_bubbles(const GridDesc& g) {
  BubbleParticles p = random_bubbles(g, nullptr, 2000, 11);
  const Vec3f hi = g.origin + g.extent();
  p.add({g.origin.x, 0.05f, 0.0f}, {0.1f, 0.2f, -0.1f}, 0.001f, 1e-9f);
  p.add({0.01f, g.origin.y, 0.01f}, {0.1f, -0.2f, 0.1f}, 0.0015f, 1e-9f);
  p.add({0.01f, 0.1f, hi.z}, {-0.1f, 0.2f, 0.3f}, 0.002f, 1e-9f);
  p.add({hi.x + 0.01f, -0.02f, 0.0f}, {0.3f, 0.1f, 0.2f}, 0.001f, 1e-9f);
  return p;
}

std::vector<double> device_faces(const DeviceBubbleSubstep& sub, const GridDesc& g) {
  std::vector<double> out;
  for (int a = 0; a < 3; ++a) {
    std::vector<double> f(size_t(g.face_res(a).volume()));
    sub.face_impulse(a).download(f.data(), f.size() * sizeof(double));
    out.insert(out.end(), f.begin(), f.end());
  }
  return out;
}
std::vector<double> cpu_faces(const ReactionAccumulator& acc) {
  std::vector<double> out;
  for (int a = 0; a < 3; ++a) out.insert(out.end(), acc.face_impulse(a).begin(), acc.face_impulse(a).end());
  return out;
}

// The same double terms w_k j summed in another order (per face instead of per bubble):
// the difference is double rounding, far below 1e-6 of the largest face impulse.
TEST(SphBubbleReaction, GatheredFaceImpulsesMatchCpuAccumulatorWithBlockedFaces) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  const GridDesc g = bubble_test_grid();
  const SolidBoundary solid = bubble_test_solid(g);
  const BubbleParticles p = reaction_bubbles(g);
  BubbleSystemSettings set;
  // CPU: every bubble pops (phi > 0 everywhere), impulse m_eff v at dt = 1, twice
  // (accumulation across substeps).
  std::vector<Vec3f> imp(p.size());
  for (size_t k = 0; k < p.size(); ++k) imp[k] = p.velocity(k) * effective_mass(p.radius[k], set.preset);
  ReactionAccumulator acc(g, &solid);
  acc.add_impulses(p, imp, 1.0f);
  acc.add_impulses(p, imp, 1.0f);

  DeviceBubbleSubstep sub(*ctx, g, set);
  sub.configure_reactions(&solid);
  DeviceBubbles b;
  sub.upload_bubbles(b, p);
  DeviceField phi(*ctx, g.res);
  phi.upload(Array3f(g.res, 1.0f));
  Stream s(*ctx);
  sub.flag_popped(s, b, phi);
  sub.add_reaction_impulses(s, b, 1.0f);
  sub.add_reaction_impulses(s, b, 1.0f);
  s.submit();
  const double df = rel_max_diff(device_faces(sub, g), cpu_faces(acc));
  std::printf("[ measured ] face impulses rel diff %.3g\n", df);
  EXPECT_LE(df, 1e-6);
  const std::array<double, 6> tot = sub.reaction_totals(s);
  for (int a = 0; a < 3; ++a) {
    const double scale = std::fabs(acc.particle_impulse()[size_t(a)]) + 1e-30;
    EXPECT_NEAR(tot[size_t(a)], acc.particle_impulse()[size_t(a)], 1e-9 * scale) << a;
    EXPECT_NEAR(tot[size_t(3 + a)], acc.dropped_impulse()[size_t(a)], 1e-9 * scale) << a;
  }
  EXPECT_NE(acc.dropped_impulse()[0], 0.0);  // the obstacle's bubbles were dropped

  // apply_to: one float(J * inv) per face added to the existing accelerations.
  MacVelocity a_cpu(g);
  for (int c = 0; c < 3; ++c)
    for (size_t i = 0; i < a_cpu[c].count(); ++i) a_cpu[c][i] = 0.01f * float(int(i % 7) - 3);
  DeviceMac a_dev(*ctx, g);
  a_dev.upload(a_cpu);
  acc.apply_to(a_cpu, 0.01f, 998.0f);
  sub.apply_reactions(s, a_dev, 0.01f, 998.0f);
  s.submit();
  MacVelocity a_back(g);
  a_dev.download(a_back);
  std::vector<double> x, y;
  for (int c = 0; c < 3; ++c)
    for (size_t i = 0; i < a_cpu[c].count(); ++i) x.push_back(a_back[c][i]), y.push_back(a_cpu[c][i]);
  EXPECT_LE(rel_max_diff(x, y), 1e-6);
}

// Compaction copies records: the survivors, their order and their values are exact.
TEST(SphBubbleReaction, PoppedSetAndCompactionMatchCpuExactly) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  const GridDesc g = bubble_test_grid();
  const Array3f phi = bubble_test_phi(g);
  BubbleParticles p = random_bubbles(g, nullptr, 2000, 13);
  BubbleSystemSettings set;
  DeviceBubbleSubstep sub(*ctx, g, set);
  DeviceBubbles b;
  sub.upload_bubbles(b, p);
  DeviceField dphi(*ctx, g.res);
  dphi.upload(phi);

  std::vector<uint8_t> flag(p.size());
  for (size_t k = 0; k < p.size(); ++k) flag[k] = sample_cell(g, phi, p.position(k)) > 0.0f ? 1 : 0;
  std::vector<uint32_t> ids_cpu;
  for (size_t k = 0; k < p.size(); ++k)
    if (!flag[k]) ids_cpu.push_back(uint32_t(k));
  const size_t removed_cpu = p.remove_if(flag);
  ASSERT_GT(removed_cpu, 50u);  // the scene pops a good share

  Stream s(*ctx);
  sub.flag_popped(s, b, dphi);
  const uint32_t removed = sub.remove_flagged(s, b);
  EXPECT_EQ(size_t(removed), removed_cpu);
  ASSERT_EQ(size_t(b.count), p.size());
  BubbleParticles q;
  b.download(q);
  EXPECT_EQ(q.x, p.x);
  EXPECT_EQ(q.vy, p.vy);
  EXPECT_EQ(q.radius, p.radius);
  std::vector<uint32_t> ids(b.count);
  sub.ids().download(ids.data(), ids.size() * sizeof(uint32_t));
  EXPECT_EQ(ids, ids_cpu);
}

}  // namespace
}  // namespace bubbles::gpu
