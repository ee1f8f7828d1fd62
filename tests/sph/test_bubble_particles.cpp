// SoA storage of the SPH bubbles: add, clear, stable compaction, mass from radius.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>
#include "sim/core/error.h"
#include "sim/sph/bubble_particles.h"

namespace bubbles {
namespace {

TEST(MassForRadius, IsAirDensityTimesSphereVolume) {
  // m = rho 4/3 pi r^3: 1 mm bubble of air at 1.2 kg/m^3 -> 5.0265e-9 kg.
  EXPECT_FLOAT_EQ(mass_for_radius(1e-3f, 1.2f), float(1.2 * 4.0 / 3.0 * M_PI * 1e-9));
  // Proportional to r^3 (Hong et al. 2008, §3.2): doubling r gives 8x (float rounding only).
  EXPECT_FLOAT_EQ(mass_for_radius(2e-3f, 1.2f), 8.0f * mass_for_radius(1e-3f, 1.2f));
  EXPECT_EQ(mass_for_radius(0.0f, 1.2f), 0.0f);
}

// n particles whose every field is a distinct function of n, so a compaction that mixes
// up fields or particles is caught.
BubbleParticles numbered(int n) {
  BubbleParticles p;
  p.reserve(size_t(n));
  for (int i = 0; i < n; ++i) {
    const float f = float(i);
    const size_t idx = p.add({f, f + 0.1f, f + 0.2f}, {-f, -f - 0.1f, -f - 0.2f}, 1e-3f * (f + 1), 2.0f * f);
    EXPECT_EQ(idx, size_t(i));
    p.density[idx] = 10 * f;
    p.pressure[idx] = 20 * f;
    p.set_force(idx, {30 * f, 40 * f, 50 * f});
  }
  return p;
}

void expect_particle_is(const BubbleParticles& p, size_t slot, int original) {
  const float f = float(original);
  EXPECT_EQ(p.position(slot), (Vec3f{f, f + 0.1f, f + 0.2f})) << slot;
  EXPECT_EQ(p.velocity(slot), (Vec3f{-f, -f - 0.1f, -f - 0.2f})) << slot;
  EXPECT_EQ(p.radius[slot], 1e-3f * (f + 1)) << slot;
  EXPECT_EQ(p.mass[slot], 2.0f * f) << slot;
  EXPECT_EQ(p.density[slot], 10 * f) << slot;
  EXPECT_EQ(p.pressure[slot], 20 * f) << slot;
  EXPECT_EQ(p.force(slot), (Vec3f{30 * f, 40 * f, 50 * f})) << slot;
}

TEST(BubbleParticles, AddAppendsWithZeroDensityPressureForce) {
  BubbleParticles p;
  EXPECT_TRUE(p.empty());
  p.add({1, 2, 3}, {4, 5, 6}, 0.5f, 0.25f);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p.position(0), (Vec3f{1, 2, 3}));
  EXPECT_EQ(p.velocity(0), (Vec3f{4, 5, 6}));
  EXPECT_EQ(p.radius[0], 0.5f);
  EXPECT_EQ(p.mass[0], 0.25f);
  EXPECT_EQ(p.density[0], 0.0f);
  EXPECT_EQ(p.pressure[0], 0.0f);
  EXPECT_EQ(p.force(0), Vec3f{});
}

TEST(BubbleParticles, RemoveIfKeepsSurvivorsInOrder) {
  BubbleParticles p = numbered(1000);
  std::vector<uint8_t> remove(p.size());
  std::vector<int> expected;
  for (int i = 0; i < 1000; ++i) {
    remove[size_t(i)] = (i % 3 == 0 || i == 998) ? 1 : 0;
    if (!remove[size_t(i)]) expected.push_back(i);
  }
  EXPECT_EQ(p.remove_if(remove), 1000u - expected.size());
  ASSERT_EQ(p.size(), expected.size());
  // Every array has the new length and the survivors in their original order.
  for (const auto* a : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.radius, &p.mass, &p.density, &p.pressure,
                        &p.fx, &p.fy, &p.fz})
    EXPECT_EQ(a->size(), expected.size());
  for (size_t s = 0; s < expected.size(); ++s) expect_particle_is(p, s, expected[s]);
}

TEST(BubbleParticles, RemoveIfHandlesNoneAllAndEmpty) {
  BubbleParticles p = numbered(10);
  EXPECT_EQ(p.remove_if(std::vector<uint8_t>(10, 0)), 0u);
  ASSERT_EQ(p.size(), 10u);
  for (size_t s = 0; s < 10; ++s) expect_particle_is(p, s, int(s));
  EXPECT_EQ(p.remove_if(std::vector<uint8_t>(10, 1)), 10u);
  EXPECT_TRUE(p.empty());
  EXPECT_EQ(p.remove_if({}), 0u);
  EXPECT_TRUE(p.empty());
}

TEST(BubbleParticles, RemoveIfRejectsAMaskOfTheWrongLength) {
  BubbleParticles p = numbered(4);
  EXPECT_THROW(p.remove_if(std::vector<uint8_t>(3, 0)), InvariantError);
}

TEST(BubbleParticles, ReorderAppliesThePermutationToEveryArray) {
  BubbleParticles p = numbered(6);
  const std::vector<uint32_t> order{3, 0, 5, 1, 4, 2};
  p.reorder(order);
  ASSERT_EQ(p.size(), 6u);
  for (size_t s = 0; s < order.size(); ++s) expect_particle_is(p, s, int(order[s]));
  EXPECT_THROW(p.reorder(std::vector<uint32_t>{0, 0, 1, 2, 3, 4}), InvariantError);  // not a permutation
  EXPECT_THROW(p.reorder(std::vector<uint32_t>{0, 1}), InvariantError);               // wrong length
}

TEST(BubbleParticles, ClearEmptiesEveryArray) {
  BubbleParticles p = numbered(7);
  p.clear();
  EXPECT_EQ(p.size(), 0u);
  for (const auto* a : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.radius, &p.mass, &p.density, &p.pressure,
                        &p.fx, &p.fy, &p.fz})
    EXPECT_TRUE(a->empty());
}

}  // namespace
}  // namespace bubbles
