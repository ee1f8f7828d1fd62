#include "sim/vulkan/scan.h"

#include <algorithm>

#include "shaders/layout.h"

namespace bubbles::gpu {

Groups2d groups_2d(uint64_t groups) {
  constexpr uint64_t kMaxX = 65535;
  Groups2d g;
  g.x = uint32_t(std::clamp<uint64_t>(groups, 1, kMaxX));
  g.y = uint32_t((groups + g.x - 1) / g.x);
  if (g.y == 0) g.y = 1;
  return g;
}

DeviceScan::DeviceScan(Context& ctx)
    : ctx_(ctx),
      blocks_(ctx, "scan_blocks", 2, sizeof(GpuScanOp)),
      add_(ctx, "scan_add", 2, sizeof(GpuScanOp)),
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

void DeviceScan::exclusive_with_total(Stream& s, const Buffer& in, Buffer& out, uint32_t n) {
  // out[0..n) = in, out[n] = 0, then the scan of n + 1 elements leaves the total in out[n].
  if (n > 0) s.copy(in, out, size_t(n) * sizeof(uint32_t));
  s.fill(out, 0u, sizeof(uint32_t), size_t(n) * sizeof(uint32_t));
  record(s, out, n + 1, 0);
}

void ensure_capacity(Context& ctx, Buffer& b, size_t bytes, std::vector<Buffer>& retired) {
  if (b && b.bytes() >= bytes) return;
  if (b) retired.push_back(std::move(b));
  b = Buffer(ctx, std::max<size_t>(bytes + bytes / 2, 64));
}

void DeviceScan::record(Stream& s, Buffer& data, uint32_t n, size_t level) {
  const uint32_t groups = groups_for(n, BUBBLES_SCAN_BLOCK);
  Buffer& sums = level_sums(level, groups);
  const GpuScanOp c{n, 0, 0, 0};
  // Blocks scanned in place; their totals into sums.
  const Groups2d g = groups_2d(groups);
  s.dispatch(blocks_, {&data, &sums}, c, g.x, g.y);
  if (groups == 1) return;
  // Totals scanned (next level), then added to their blocks.
  record(s, sums, groups, level + 1);
  dispatch_1d(s, add_, {&data, &sums}, c, n);
}

}  // namespace bubbles::gpu
