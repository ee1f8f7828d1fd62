// Neighbour search by counting sort: exact against brute force, deterministic order.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>
#include "sim/core/rng.h"
#include "sim/sph/neighbor_grid.h"

namespace bubbles {
namespace {

struct Hit {
  uint32_t j;
  Vec3f r_vec;
  float dist2;
  bool operator==(const Hit& o) const { return j == o.j && r_vec == o.r_vec && dist2 == o.dist2; }
};

// Oracle: every particle with |x - x_j|^2 < radius^2, ascending j, the distance computed
// by the same float expression as the grid's query.
std::vector<Hit> brute_force(const BubbleParticles& p, Vec3f x, float radius) {
  std::vector<Hit> hits;
  if (!(radius > 0.0f)) return hits;
  for (size_t j = 0; j < p.size(); ++j) {
    const Vec3f r_vec{x.x - p.x[j], x.y - p.y[j], x.z - p.z[j]};
    const float d2 = dot(r_vec, r_vec);
    if (d2 < radius * radius) hits.push_back({uint32_t(j), r_vec, d2});
  }
  return hits;
}

// The grid's hits, sorted by j so they compare with the oracle.
std::vector<Hit> grid_query(const NeighborGrid& g, Vec3f x, float radius) {
  std::vector<Hit> hits;
  g.for_each_neighbor(x, radius, [&](uint32_t j, Vec3f r_vec, float d2) { hits.push_back({j, r_vec, d2}); });
  std::sort(hits.begin(), hits.end(), [](const Hit& a, const Hit& b) { return a.j < b.j; });
  return hits;
}

// n particles uniform in [lo, hi]^3 with radii uniform in [r_min, r_max] (m).
BubbleParticles random_cloud(int n, float lo, float hi, float r_min, float r_max, uint64_t seed) {
  BubbleParticles p;
  Pcg32 rng(seed);
  for (int i = 0; i < n; ++i) {
    const Vec3f x{rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(lo, hi)};
    p.add(x, {}, rng.uniform(r_min, r_max), 1.0f);
  }
  return p;
}

// Oracle for the sort itself: a serial, stable counting sort over the clamped cells.
void expect_canonical_sort(const NeighborGrid& g, const BubbleParticles& p) {
  const size_t cells = size_t(g.cell_total());
  std::vector<uint32_t> cell(p.size()), start(cells + 1, 0), order;
  for (size_t i = 0; i < p.size(); ++i) {
    cell[i] = g.cell_index(g.cell_coord(p.position(i)));
    ++start[cell[i] + 1];
  }
  for (size_t c = 0; c < cells; ++c) start[c + 1] += start[c];
  order.resize(p.size());
  std::vector<uint32_t> cursor(start.begin(), start.end() - 1);
  for (size_t i = 0; i < p.size(); ++i) order[cursor[cell[i]]++] = uint32_t(i);
  EXPECT_TRUE(std::equal(cell.begin(), cell.end(), g.particle_cells().begin(), g.particle_cells().end()));
  EXPECT_TRUE(std::equal(start.begin(), start.end(), g.cell_start().begin(), g.cell_start().end()));
  EXPECT_TRUE(std::equal(order.begin(), order.end(), g.sorted_indices().begin(), g.sorted_indices().end()));
}

TEST(NeighborGrid, DimsForBoxCoverTheBox) {
  EXPECT_EQ(neighbor_grid_dims_for_box({0, 0, 0}, {1, 0.5f, 0.25f}, 0.1f), (Vec3i{10, 5, 3}));
  EXPECT_EQ(neighbor_grid_dims_for_box({0, 0, 0}, {0, 0, 0}, 0.1f), (Vec3i{1, 1, 1}));
}

TEST(NeighborGrid, SortIsACountingSortWithAscendingIndicesPerCell) {
  // 20 000 particles (many TBB chunks), 10 % of them outside the grid box [0, 1]^3.
  const BubbleParticles p = random_cloud(20000, -0.05f, 1.05f, 0.01f, 0.05f, 1);
  NeighborGrid g;
  g.build(p, {0, 0, 0}, 0.05f, {20, 20, 20});
  ASSERT_EQ(g.particle_count(), p.size());
  EXPECT_EQ(g.cell_start().back(), p.size());
  expect_canonical_sort(g, p);
}

TEST(NeighborGrid, MatchesBruteForceWithVariedRadii) {
  // 4000 particles in [-0.2, 1.2]^3 on a grid over [0, 1]^3: ~1/3 of them outside, clamped
  // into the border cells. Query radius = the particle's own radius in [0.03, 0.12] m, the
  // cell size = the largest (the documented rule). The oracle must agree exactly: same
  // set, same r_vec and dist2 bit for bit.
  const BubbleParticles p = random_cloud(4000, -0.2f, 1.2f, 0.03f, 0.12f, 2);
  NeighborGrid g;
  g.build(p, {0, 0, 0}, 0.12f, neighbor_grid_dims_for_box({0, 0, 0}, {1, 1, 1}, 0.12f));
  size_t total = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const std::vector<Hit> expected = brute_force(p, p.position(i), p.radius[i]);
    ASSERT_EQ(grid_query(g, p.position(i), p.radius[i]), expected) << "particle " << i;
    total += expected.size();
  }
  EXPECT_GT(total, 3 * p.size());  // not vacuous: self + ~3.5 expected others on average
}

TEST(NeighborGrid, IsExactForRadiiLargerThanACell) {
  // The cell-size rule is for speed only: a query wider than a cell searches more cells.
  const BubbleParticles p = random_cloud(3000, 0.0f, 1.0f, 0.0f, 0.0f, 3);
  NeighborGrid g;
  g.build(p, {0, 0, 0}, 0.05f, {20, 20, 20});
  Pcg32 rng(4);
  for (int q = 0; q < 50; ++q) {
    const Vec3f x{rng.uniform(-0.5f, 1.5f), rng.uniform(-0.5f, 1.5f), rng.uniform(-0.5f, 1.5f)};
    const float radius = rng.uniform(0.05f, 0.6f);
    ASSERT_EQ(grid_query(g, x, radius), brute_force(p, x, radius)) << "query " << q;
  }
}

TEST(NeighborGrid, FindsParticlesFarOutsideTheGrid) {
  BubbleParticles p;
  p.add({-5.0f, 0.5f, 0.5f}, {}, 0.1f, 1);  // clamped into cell (0, 5, 5)
  p.add({2.0f, 2.0f, 2.0f}, {}, 0.1f, 1);   // clamped into the last cell
  p.add({0.5f, 0.5f, 0.5f}, {}, 0.1f, 1);
  NeighborGrid g;
  g.build(p, {0, 0, 0}, 0.1f, {10, 10, 10});
  EXPECT_EQ(g.particle_cells()[0], g.cell_index({0, 5, 5}));
  EXPECT_EQ(g.particle_cells()[1], g.cell_index({9, 9, 9}));
  for (const Vec3f x : {Vec3f{-5.0f, 0.55f, 0.5f}, Vec3f{2.05f, 2.0f, 2.0f}, Vec3f{0.0f, 0.5f, 0.5f}})
    for (const float radius : {0.1f, 5.2f}) EXPECT_EQ(grid_query(g, x, radius), brute_force(p, x, radius));
  EXPECT_EQ(grid_query(g, {-5.0f, 0.55f, 0.5f}, 0.1f).size(), 1u);
  EXPECT_EQ(grid_query(g, {0.0f, 0.5f, 0.5f}, 5.2f).size(), 3u);
}

TEST(NeighborGrid, HandlesOneHundredThousandParticlesInOneCell) {
  // The hard case of issue 4: 100 000 bubbles started in one grid cell.
  const BubbleParticles p = random_cloud(100000, 0.3f, 0.4f, 0.0f, 0.0f, 5);
  NeighborGrid g;
  g.build(p, {0, 0, 0}, 0.1f, {10, 10, 10});
  EXPECT_EQ(g.cell_count(g.cell_index({3, 3, 3})), 100000u);
  expect_canonical_sort(g, p);
  for (size_t i = 0; i < p.size(); i += 2500)  // 40 sampled queries
    ASSERT_EQ(grid_query(g, p.position(i), 0.01f), brute_force(p, p.position(i), 0.01f)) << i;
}

TEST(NeighborGrid, SortAndVisitOrderAreIndependentOfThreadCount) {
  // 200 000 particles: ~200 TBB chunks, so the atomic scatter really interleaves threads.
  const BubbleParticles p = random_cloud(200000, -0.1f, 1.1f, 0.0f, 0.0f, 6);
  auto build = [&] {
    NeighborGrid g;
    g.build(p, {0, 0, 0}, 0.02f, {50, 50, 50});
    return g;
  };
  const NeighborGrid many = build();
  NeighborGrid one;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = build();
  }
  EXPECT_TRUE(std::ranges::equal(many.cell_start(), one.cell_start()));
  EXPECT_TRUE(std::ranges::equal(many.sorted_indices(), one.sorted_indices()));
  EXPECT_TRUE(std::ranges::equal(many.particle_cells(), one.particle_cells()));
  // And the visit order of a query (not just its set) is the same.
  auto visit = [](const NeighborGrid& g) {
    std::vector<uint32_t> js;
    g.for_each_neighbor({0.5f, 0.5f, 0.5f}, 0.05f, [&](uint32_t j, Vec3f, float) { js.push_back(j); });
    return js;
  };
  EXPECT_EQ(visit(many), visit(one));
  EXPECT_GT(visit(many).size(), 50u);
}

TEST(NeighborGrid, EmptySetFindsNothing) {
  const BubbleParticles p;
  NeighborGrid g;
  g.build(p, {0, 0, 0}, 0.1f, {4, 4, 4});
  EXPECT_EQ(g.particle_count(), 0u);
  EXPECT_EQ(g.cell_start().size(), 65u);
  EXPECT_TRUE(std::ranges::all_of(g.cell_start(), [](uint32_t s) { return s == 0; }));
  int calls = 0;
  g.for_each_neighbor({0.2f, 0.2f, 0.2f}, 1.0f, [&](uint32_t, Vec3f, float) { ++calls; });
  EXPECT_EQ(calls, 0);
}

TEST(NeighborGrid, NonPositiveRadiusAndNanPositionFindNothing) {
  BubbleParticles p = random_cloud(100, 0.0f, 1.0f, 0.0f, 0.0f, 7);
  p.add({std::numeric_limits<float>::quiet_NaN(), 0.5f, 0.5f}, {}, 0.1f, 1);  // lands in a cell, never matches
  NeighborGrid g;
  g.build(p, {0, 0, 0}, 0.25f, {4, 4, 4});
  int calls = 0;
  auto count = [&](uint32_t, Vec3f, float) { ++calls; };
  g.for_each_neighbor(p.position(0), 0.0f, count);
  g.for_each_neighbor(p.position(0), -1.0f, count);
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(grid_query(g, {0.0f, 0.5f, 0.5f}, 2.0f), brute_force(p, {0.0f, 0.5f, 0.5f}, 2.0f));
  EXPECT_EQ(grid_query(g, {0.0f, 0.5f, 0.5f}, 2.0f).size(), 100u);
}

}  // namespace
}  // namespace bubbles
