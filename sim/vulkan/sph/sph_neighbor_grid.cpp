#include "sim/vulkan/sph/sph_neighbor_grid.h"

#include <algorithm>
#include <limits>

#include "shaders/layout.h"
#include "sim/core/error.h"

namespace bubbles::gpu {

DeviceNeighborGrid::DeviceNeighborGrid(Context& ctx)
    : ctx_(ctx),
      cells_(ctx, "sph_neighbor_cells", 5, sizeof(GpuSphGrid)),
      scatter_(ctx, "sph_neighbor_scatter", 3, sizeof(GpuSphCount)),
      sort_small_(ctx, "sph_neighbor_sort_small", 3, sizeof(GpuSphCount)),
      sort_big_(ctx, "sph_neighbor_sort_big", 4, sizeof(GpuSphCount)),
      gather_(ctx, "sph_neighbor_gather", 7, sizeof(GpuSphCount)),
      density_pack_(ctx, "sph_pair_pack_density", 6, sizeof(GpuSphDensity)),
      density_(ctx, "sph_pair_density", 6, sizeof(GpuSphDensity)),
      pack_(ctx, "sph_pair_pack", 12, sizeof(GpuSphPair)),
      pair_(ctx, "sph_pair_forces", 10, sizeof(GpuSphPair)),
      scan_(ctx),
      dummy_(ctx, 16) {
  const uint32_t zero[4] = {0, 0, 0, 0};
  dummy_.upload(zero, sizeof zero);
}

void DeviceNeighborGrid::ensure(Buffer& b, size_t bytes) {
  bytes = std::max<size_t>(bytes, 16);
  if (b && b.bytes() >= bytes) return;
  if (b) retired_.push_back(std::move(b));
  b = Buffer(ctx_, bytes);
}

void DeviceNeighborGrid::build(Stream& s, const DeviceBubbles& b, Vec3f o, float cell, Vec3i d) {
  build(s, b[BubbleField::X], b[BubbleField::Y], b[BubbleField::Z], b.count, o, cell, d);
}

void DeviceNeighborGrid::build(Stream& s, const Buffer& x, const Buffer& y, const Buffer& z, uint32_t n, Vec3f o,
                               float cell, Vec3i d) {
  BUBBLES_CHECK_GT(cell, 0.0f);
  BUBBLES_CHECK(d.x >= 1 && d.y >= 1 && d.z >= 1);
  BUBBLES_CHECK_LT(d.volume(), int64_t(std::numeric_limits<uint32_t>::max()));
  BUBBLES_CHECK(x.bytes() >= size_t(n) * 4 && y.bytes() >= size_t(n) * 4 && z.bytes() >= size_t(n) * 4);
  origin = o;
  cell_size = cell;
  dims = d;
  particles = n;
  const uint32_t nc = cells();
  ensure(cell_start, (size_t(nc) + 1) * 4);
  ensure(sorted, size_t(n) * 4);
  ensure(particle_cell, size_t(n) * 4);
  ensure(sorted_x, size_t(n) * 4);
  ensure(sorted_y, size_t(n) * 4);
  ensure(sorted_z, size_t(n) * 4);
  ensure(cursor_, size_t(nc) * 4);
  ensure(scratch_, size_t(n) * 4);
  for (Buffer& b : pack_buffers_) ensure(b, size_t(n) * 16);
  // Crowded cells (> BUBBLES_SPH_SMALL_CELL particles) number at most n / 33.
  ensure(big_, (size_t(n) / (BUBBLES_SPH_SMALL_CELL + 1) + 2) * 4);

  // 1-2. Cells and per-cell counts (entry nc stays 0 for the scan).
  s.fill(cell_start, 0u, (size_t(nc) + 1) * 4);
  if (n == 0) return;
  const GpuSphGrid g{o.x, o.y, o.z, 1.0f / cell, d.x, d.y, d.z, n};
  dispatch_1d(s, cells_, {&x, &y, &z, &particle_cell, &cell_start}, g, n);
  // 3. Exclusive scan: counts -> first slots; the last entry becomes n.
  scan_.exclusive(s, cell_start, nc + 1);
  // 4. Scatter through per-cell cursors (a copy of the first slots).
  s.copy(cell_start, cursor_, size_t(nc) * 4);
  const GpuSphCount pn{n, 0, 0, 0}, pc{nc, 0, 0, 0};
  dispatch_1d(s, scatter_, {&particle_cell, &cursor_, &sorted}, pn, n);
  // 5. Segmented sort: small cells per thread, crowded cells per workgroup.
  s.fill(big_, 0u, 4);
  dispatch_1d(s, sort_small_, {&cell_start, &sorted, &big_}, pc, nc);
  s.dispatch(sort_big_, {&cell_start, &sorted, &scratch_, &big_}, pc, BUBBLES_SPH_BIG_SORT_GROUPS);
  // 6. Positions in slot order.
  dispatch_1d(s, gather_, {&sorted, &x, &y, &z, &sorted_x, &sorted_y, &sorted_z}, pn, n);
}

}  // namespace bubbles::gpu
