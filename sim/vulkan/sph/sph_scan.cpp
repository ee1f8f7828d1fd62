#include "sim/vulkan/sph/sph_scan.h"

#include <algorithm>

#include "shaders/layout.h"

namespace bubbles::gpu {

SphGroups sph_groups_2d(uint64_t groups) {
  constexpr uint64_t kMaxX = 65535;
  SphGroups g;
  g.x = uint32_t(std::clamp<uint64_t>(groups, 1, kMaxX));
  g.y = uint32_t((groups + g.x - 1) / g.x);
  if (g.y == 0) g.y = 1;
  return g;
}

DeviceScan::DeviceScan(Context& ctx)
    : ctx_(ctx),
      blocks_(ctx, "sph_scan_blocks", 2, sizeof(GpuSphCount)),
      add_(ctx, "sph_scan_add", 2, sizeof(GpuSphCount)),
      sums_(kLevels) {}

Buffer& DeviceScan::level_sums(size_t level, uint32_t groups) {
  Buffer& b = sums_[level];
  const size_t need = size_t(groups) * sizeof(uint32_t);
  if (!b || b.bytes() < need) {
    if (b) retired_.push_back(std::move(b));
    b = Buffer(ctx_, std::max<size_t>(need, 256));
  }
  return b;
}

void DeviceScan::exclusive(Stream& s, Buffer& data, uint32_t n) {
  if (n == 0) return;
  record(s, data, n, 0);
}

void DeviceScan::record(Stream& s, Buffer& data, uint32_t n, size_t level) {
  const uint32_t groups = groups_for(n, BUBBLES_SPH_SCAN_BLOCK);
  Buffer& sums = level_sums(level, groups);
  const GpuSphCount c{n, 0, 0, 0};
  // Blocks scanned in place; their totals into sums.
  const SphGroups g = sph_groups_2d(groups);
  s.dispatch(blocks_, {&data, &sums}, c, g.x, g.y);
  if (groups == 1) return;
  // Totals scanned (next level), then added to their blocks.
  record(s, sums, groups, level + 1);
  sph_dispatch_1d(s, add_, {&data, &sums}, c, n);
}

}  // namespace bubbles::gpu
