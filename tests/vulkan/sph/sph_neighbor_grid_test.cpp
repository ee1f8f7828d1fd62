// The device neighbour grid and prefix scan against the CPU's NeighborGrid and a
// sequential scan: integer outputs, so every comparison is exact (cell_start, sorted,
// particle_cell bit-equal; sorted positions are copies, also bit-equal).
#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>
#include <vector>

#include "sim/core/rng.h"
#include "sim/sph/neighbor_grid.h"
#include "sim/vulkan/device_bubbles.h"
#include "sim/vulkan/sph/sph_neighbor_grid.h"
#include "sim/vulkan/scan.h"
#include "tests/vulkan/vulkan_test_context.h"

namespace bubbles::gpu {
namespace {

constexpr float kDx = 0.01f;  // m

// n particles uniform in [lo, hi)^3 (world m), radii 0.3-0.8 dx.
void add_uniform(BubbleParticles& p, int n, float lo, float hi, Pcg32& rng) {
  for (int k = 0; k < n; ++k) {
    const Vec3f x{rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(lo, hi)};
    const float r = rng.uniform(0.3f, 0.8f) * kDx;
    p.add(x, {}, r, mass_for_radius(r, 1.2f));
  }
}

// Builds both grids and compares every output exactly.
void expect_same_grid(Context& ctx, const BubbleParticles& p, Vec3f origin, float cell, Vec3i dims) {
  NeighborGrid ref;
  ref.build(p, origin, cell, dims);
  DeviceBubbles b(ctx, uint32_t(p.size()));
  b.upload(ctx, p);
  DeviceNeighborGrid g(ctx);
  Stream s(ctx);
  g.build(s, b, origin, cell, dims);
  s.submit();
  ASSERT_EQ(g.particles, p.size());
  const size_t cells = size_t(dims.volume());
  std::vector<uint32_t> start = g.cell_start.read<uint32_t>();
  start.resize(cells + 1);
  EXPECT_EQ(start, std::vector<uint32_t>(ref.cell_start().begin(), ref.cell_start().end()));
  std::vector<uint32_t> sorted = g.sorted.read<uint32_t>(), cell_of = g.particle_cell.read<uint32_t>();
  std::vector<float> sx = g.sorted_x.read<float>(), sz = g.sorted_z.read<float>();
  sorted.resize(p.size()), cell_of.resize(p.size()), sx.resize(p.size()), sz.resize(p.size());
  EXPECT_EQ(sorted, std::vector<uint32_t>(ref.sorted_indices().begin(), ref.sorted_indices().end()));
  EXPECT_EQ(cell_of, std::vector<uint32_t>(ref.particle_cells().begin(), ref.particle_cells().end()));
  EXPECT_EQ(sx, std::vector<float>(ref.sorted_x().begin(), ref.sorted_x().end()));
  EXPECT_EQ(sz, std::vector<float>(ref.sorted_z().begin(), ref.sorted_z().end()));
}

// Scan lengths around the block size (1024) and its square (two and three levels).
// Uniform particles, 10 % outside the grid on every side (clamped into border cells).
TEST(DeviceNeighborGrid, EqualsCpuGridForRandomParticlesInAndOutsideTheGrid) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  Pcg32 rng(11);
  BubbleParticles p;
  add_uniform(p, 4500, 0.0f, 0.1f, rng);
  add_uniform(p, 500, -0.03f, 0.13f, rng);
  const float cell = 0.016f;
  expect_same_grid(*ctx, p, {0, 0, 0}, cell, neighbor_grid_dims_for_box({0, 0, 0}, {0.1f, 0.1f, 0.1f}, cell));
}

// Clustered particles: a cell of 40 (just above the per-thread insertion sort limit of
// 32), one of 3000 (the workgroup merge sort over many passes) and a background; plus
// points exactly on cell faces (floor at integer boundaries).
TEST(DeviceNeighborGrid, EqualsCpuGridForClusteredParticles) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  Pcg32 rng(12);
  BubbleParticles p;
  add_uniform(p, 1000, 0.0f, 0.1f, rng);
  add_uniform(p, 3000, 0.051f, 0.059f, rng);
  add_uniform(p, 40, 0.011f, 0.019f, rng);
  add_uniform(p, 1000, 0.0f, 0.1f, rng);
  for (int k = 0; k <= 10; ++k) p.add({0.01f * float(k), 0.01f * float(k), 0.05f}, {}, 0.003f, 1e-7f);
  expect_same_grid(*ctx, p, {0, 0, 0}, 0.01f, {10, 10, 10});
}

// All particles in one cell of a one-cell grid, and an empty set.
TEST(DeviceNeighborGrid, EqualsCpuGridForOneCellAndForNoParticles) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  Pcg32 rng(13);
  BubbleParticles p;
  add_uniform(p, 2000, 0.0f, 0.1f, rng);
  expect_same_grid(*ctx, p, {0, 0, 0}, 0.2f, {1, 1, 1});
  expect_same_grid(*ctx, BubbleParticles{}, {0, 0, 0}, 0.01f, {4, 5, 6});
}

// The raw-buffer overload (bins any x/y/z buffers, e.g. simulation-grid cells), with a
// non-cubic grid and an offset origin; the same grid object rebuilt larger.
TEST(DeviceNeighborGrid, RawBufferBuildEqualsCpuGrid) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  Pcg32 rng(14);
  const Vec3f origin{-0.02f, 0.01f, 0.0f};
  const Vec3i dims{13, 7, 5};
  const float cell = 0.01f;
  DeviceNeighborGrid g(*ctx);
  for (int n : {300, 6000}) {
    const size_t count = size_t(n);
    std::vector<float> x(count), y(count), z(count);
    for (int k = 0; k < n; ++k) {
      x[size_t(k)] = rng.uniform(-0.03f, 0.12f);
      y[size_t(k)] = rng.uniform(0.0f, 0.09f);
      z[size_t(k)] = rng.uniform(-0.01f, 0.06f);
    }
    NeighborGrid ref;
    ref.build(x, y, z, origin, cell, dims);
    Buffer bx = Buffer::from<float>(*ctx, x), by = Buffer::from<float>(*ctx, y), bz = Buffer::from<float>(*ctx, z);
    Stream s(*ctx);
    g.build(s, bx, by, bz, uint32_t(n), origin, cell, dims);
    s.submit();
    std::vector<uint32_t> start = g.cell_start.read<uint32_t>(), sorted = g.sorted.read<uint32_t>(),
                          cell_of = g.particle_cell.read<uint32_t>();
    start.resize(ref.cell_start().size()), sorted.resize(size_t(n)), cell_of.resize(size_t(n));
    EXPECT_EQ(start, std::vector<uint32_t>(ref.cell_start().begin(), ref.cell_start().end())) << n;
    EXPECT_EQ(sorted, std::vector<uint32_t>(ref.sorted_indices().begin(), ref.sorted_indices().end())) << n;
    EXPECT_EQ(cell_of, std::vector<uint32_t>(ref.particle_cells().begin(), ref.particle_cells().end())) << n;
  }
}

}  // namespace
}  // namespace bubbles::gpu
