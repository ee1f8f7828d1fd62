#include "sim/sph/neighbor_grid.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include "sim/core/error.h"
#include "sim/core/parallel.h"

namespace bubbles {

Vec3i neighbor_grid_dims_for_box(Vec3f lo, Vec3f hi, float cell_size) {
  BUBBLES_CHECK_GT(cell_size, 0.0f);
  Vec3i d;
  for (int a = 0; a < 3; ++a) d[a] = std::max(1, int(std::ceil((hi[a] - lo[a]) / cell_size)));
  return d;
}

void NeighborGrid::build(const BubbleParticles& p, Vec3f origin, float cell_size, Vec3i dims) {
  build(p.x, p.y, p.z, origin, cell_size, dims);
}

void NeighborGrid::build(std::span<const float> x, std::span<const float> y, std::span<const float> z,
                         Vec3f origin, float cell_size, Vec3i dims) {
  BUBBLES_CHECK_EQ(x.size(), y.size());
  BUBBLES_CHECK_EQ(x.size(), z.size());
  BUBBLES_CHECK_GT(cell_size, 0.0f);
  BUBBLES_CHECK(dims.x >= 1 && dims.y >= 1 && dims.z >= 1);
  BUBBLES_CHECK_LT(dims.volume(), int64_t(std::numeric_limits<uint32_t>::max()));
  BUBBLES_CHECK_LT(uint64_t(x.size()), uint64_t(std::numeric_limits<uint32_t>::max()));
  origin_ = origin;
  cell_size_ = cell_size;
  inv_cell_size_ = 1.0f / cell_size;
  dims_ = dims;
  const int64_t n = int64_t(x.size());
  const size_t cells = size_t(dims.volume());

  // 1. Cell of every particle, clamped to the grid.
  cell_of_.resize(size_t(n));
  parallel_for(n, [&](int64_t i) {
    cell_of_[size_t(i)] = cell_index(cell_coord({x[size_t(i)], y[size_t(i)], z[size_t(i)]}));
  });

  // 2. Per-cell counts. Integer atomic adds commute, so the counts are exact whatever the
  //    order (a GPU does atomicAdd on the same array). Entry `cells` stays 0 for the scan.
  cell_start_.assign(cells + 1, 0u);
  parallel_for(n, [&](int64_t i) {
    std::atomic_ref<uint32_t>(cell_start_[cell_of_[size_t(i)]]).fetch_add(1u, std::memory_order_relaxed);
  });

  // 3. Exclusive prefix scan: count -> first slot; the last entry becomes n.
  uint32_t running = 0;
  for (size_t c = 0; c <= cells; ++c) {
    const uint32_t count = cell_start_[c];
    cell_start_[c] = running;
    running += count;
  }

  // 4. Scatter through a per-cell atomic cursor. The order inside a cell depends on the
  //    schedule here ...
  std::vector<uint32_t> cursor(cell_start_.begin(), cell_start_.end() - 1);
  sorted_.resize(size_t(n));
  parallel_for(n, [&](int64_t i) {
    const uint32_t slot =
        std::atomic_ref<uint32_t>(cursor[cell_of_[size_t(i)]]).fetch_add(1u, std::memory_order_relaxed);
    sorted_[slot] = uint32_t(i);
  });

  // 5. ... and is made canonical (ascending particle index) by a segmented sort: insertion
  //    sort for the usual few particles per cell, std::sort for crowded cells.
  parallel_for(int64_t(cells), [&](int64_t c) {
    uint32_t* first = sorted_.data() + cell_start_[size_t(c)];
    uint32_t* last = sorted_.data() + cell_start_[size_t(c) + 1];
    if (last - first <= 1) return;
    if (last - first > 32) {
      std::sort(first, last);
      return;
    }
    for (uint32_t* a = first + 1; a < last; ++a) {
      const uint32_t v = *a;
      uint32_t* b = a;
      for (; b > first && *(b - 1) > v; --b) *b = *(b - 1);
      *b = v;
    }
  });

  // 6. Positions in sorted order, so a query streams through contiguous memory.
  // kSortedPad zero entries after the last slot let 4-wide loads read past a row's end.
  sx_.assign(size_t(n) + kSortedPad, 0.0f);
  sy_.assign(size_t(n) + kSortedPad, 0.0f);
  sz_.assign(size_t(n) + kSortedPad, 0.0f);
  parallel_for(n, [&](int64_t s) {
    const uint32_t i = sorted_[size_t(s)];
    sx_[size_t(s)] = x[i];
    sy_[size_t(s)] = y[i];
    sz_[size_t(s)] = z[i];
  });
}

}  // namespace bubbles
