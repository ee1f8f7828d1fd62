#include "render/geometry/bubble_hash_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "sim/core/rng.h"

namespace bubbles::render {
namespace {

TEST(BubbleHashGrid, ContainmentMatchesBruteForceForMixedRadii) {
  // 3000 spheres, radii spanning 100x (0.002..0.2 m), some of zero radius (ignored).
  Pcg32 rng(5);
  std::vector<float> b;
  for (int i = 0; i < 3000; ++i) {
    const float r = i % 97 == 0 ? 0.0f : (i % 10 == 0 ? rng.uniform(0.05f, 0.2f) : rng.uniform(0.002f, 0.02f));
    b.insert(b.end(), {rng.uniform(0, 1), rng.uniform(0, 1), rng.uniform(0, 1), r});
  }
  BubbleHashGrid g;
  g.build(b.data(), b.size() / 4);
  for (int n = 0; n < 20000; ++n) {
    const Vec3f p(rng.uniform(-0.3f, 1.3f), rng.uniform(-0.3f, 1.3f), rng.uniform(-0.3f, 1.3f));
    const int64_t exclude = int64_t(rng.next_u32() % 3000);
    bool brute = false, brute_any = false;
    for (int i = 0; i < 3000; ++i) {
      const float* s = &b[4 * std::size_t(i)];
      const double dx = p.x - s[0], dy = p.y - s[1], dz = p.z - s[2];
      const bool in = dx * dx + dy * dy + dz * dz < double(s[3]) * s[3];
      brute_any |= in;
      brute |= in && i != exclude;
    }
    ASSERT_EQ(g.inside_any(p), brute_any) << n;
    ASSERT_EQ(g.inside_any(p, exclude), brute) << n;
    const int64_t f = g.find_containing(p, exclude);
    if (f >= 0) {
      EXPECT_NE(f, exclude);
    }
  }
  // Entries per sphere stay small (cell edge ~ 2 mean radii).
  EXPECT_LT(double(g.entries()) / 3000.0, 64.0);
}

TEST(BubbleHashGrid, EmptyAndZeroRadiusSetsContainNothing) {
  BubbleHashGrid g;
  g.build(nullptr, 0);
  EXPECT_FALSE(g.inside_any(Vec3f(0.0f)));
  const std::vector<float> b{0, 0, 0, 0};
  g.build(b.data(), 1);
  EXPECT_FALSE(g.inside_any(Vec3f(0.0f)));
}

TEST(BubbleHashGrid, OneMillionMixedRadiiMatchBruteForceNearTheSpheres) {
  // 1 M spheres in the unit cube, radii 0.5..5 mm with 1 % at 20 mm (40x range). Oracle:
  // the spheres sorted by centre x, every one with |x - p.x| < r_max tested (the same
  // double test). Queries: uniform, and within 1e-6 relative of a random sphere's surface
  // (inside and outside), excluding that sphere or none.
  const int n = 1000000;
  Pcg32 rng(17);
  std::vector<float> b;
  b.reserve(4 * std::size_t(n));
  for (int i = 0; i < n; ++i) {
    const float r = i % 100 == 0 ? 0.02f : rng.uniform(0.0005f, 0.005f);
    b.insert(b.end(), {rng.uniform(0, 1), rng.uniform(0, 1), rng.uniform(0, 1), r});
  }
  BubbleHashGrid g;
  g.build(b.data(), std::size_t(n));
  std::vector<int> order(b.size() / 4);
  for (int i = 0; i < n; ++i) order[std::size_t(i)] = i;
  std::sort(order.begin(), order.end(), [&](int x, int y) { return b[4 * std::size_t(x)] < b[4 * std::size_t(y)]; });
  std::vector<float> xs(b.size() / 4);
  for (int i = 0; i < n; ++i) xs[std::size_t(i)] = b[4 * std::size_t(order[std::size_t(i)])];
  const auto brute = [&](const Vec3f& p, int64_t exclude) {
    auto it = std::lower_bound(xs.begin(), xs.end(), p.x - 0.0201f);
    for (; it != xs.end() && *it <= p.x + 0.0201f; ++it) {
      const int i = order[std::size_t(it - xs.begin())];
      if (i == exclude) continue;
      const float* s = &b[4 * std::size_t(i)];
      const double dx = double(p.x) - s[0], dy = double(p.y) - s[1], dz = double(p.z) - s[2];
      if (dx * dx + dy * dy + dz * dz < double(s[3]) * double(s[3])) return true;
    }
    return false;
  };
  int inside = 0;
  for (int q = 0; q < 4000; ++q) {
    Vec3f p;
    int64_t exclude = -1;
    if (q % 2 == 0) {
      p = Vec3f(rng.uniform(-0.05f, 1.05f), rng.uniform(-0.05f, 1.05f), rng.uniform(-0.05f, 1.05f));
    } else {
      const int i = int(rng.next_u32() % uint32_t(n));
      const float* s = &b[4 * std::size_t(i)];
      const Vec3f dir = normalize(Vec3f(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)));
      p = Vec3f(s[0], s[1], s[2]) + dir * (s[3] * (1.0f + rng.uniform(-1e-6f, 1e-6f)));
      if (q % 4 == 1) exclude = i;
    }
    const bool ref = brute(p, exclude);
    inside += ref;
    ASSERT_EQ(g.inside_any(p, exclude), ref) << q;
    const int64_t f = g.find_containing(p, exclude);
    ASSERT_EQ(f >= 0, ref) << q;
    if (f >= 0) {
      ASSERT_NE(f, exclude);
      const float* s = &b[4 * std::size_t(f)];
      const double dx = double(p.x) - s[0], dy = double(p.y) - s[1], dz = double(p.z) - s[2];
      ASSERT_LT(dx * dx + dy * dy + dz * dz, double(s[3]) * double(s[3]));
    }
  }
  EXPECT_GT(inside, 400);
  // Wall queries of isolated spheres take the grid-free path (checked above like the rest).
  std::printf("isolated %zu of %d, entries/sphere %.2f, bytes/sphere %.1f\n", g.isolated_count(), n,
              double(g.entries()) / n, double(g.bytes()) / n);
  EXPECT_GT(g.isolated_count(), std::size_t(n / 10));
  // Memory: a few entries per sphere, 4 bytes each, plus 4 bytes per cell and 1 per sphere.
  EXPECT_LT(double(g.entries()) / double(n), 8.0);
  EXPECT_LT(double(g.bytes()), 40.0 * double(n));
}

}  // namespace
}  // namespace bubbles::render
