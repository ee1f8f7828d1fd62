#include "sim/vulkan/levelset/prefix_scan.h"

#include <algorithm>

#include "shaders/layout.h"
#include "sim/core/error.h"

namespace bubbles::gpu {

void ensure_capacity(Context& ctx, Buffer& b, size_t bytes, std::vector<Buffer>& retired) {
  bytes = std::max<size_t>(bytes, 4);
  if (b && b.bytes() >= bytes) return;
  if (b) retired.push_back(std::move(b));
  b = Buffer(ctx, bytes + bytes / 2);
}

PrefixScan::PrefixScan(Context& ctx)
    : ctx_(ctx),
      block_(ctx, "levelset_scan_block", 3, sizeof(GpuScanParams)),
      add_(ctx, "levelset_scan_add", 2, sizeof(GpuScanParams)),
      sums_(kMaxDepth),
      offsets_(kMaxDepth) {}

void PrefixScan::exclusive(Stream& s, const Buffer& in, Buffer& out, uint32_t n) {
  BUBBLES_CHECK_LE(uint64_t(n), uint64_t(65535) * BUBBLES_SCAN_BLOCK);
  BUBBLES_CHECK(out.bytes() >= (size_t(n) + 1) * 4);
  level(s, in, out, n, 0);
}

void PrefixScan::level(Stream& s, const Buffer& in, Buffer& out, uint32_t n, size_t depth) {
  if (n == 0) {
    s.fill(out, 0u, 4, 0);
    return;
  }
  BUBBLES_CHECK_LT(depth, kMaxDepth);
  const uint32_t groups = groups_for(n, BUBBLES_SCAN_BLOCK);
  ensure_capacity(ctx_, sums_[depth], size_t(groups) * 4, retired_);
  GpuScanParams p{n, groups == 1 ? 1u : 0u, 0, 0};
  s.dispatch(block_, {&in, &out, &sums_[depth]}, p, groups);
  if (groups == 1) return;
  ensure_capacity(ctx_, offsets_[depth], (size_t(groups) + 1) * 4, retired_);
  level(s, sums_[depth], offsets_[depth], groups, depth + 1);
  s.dispatch(add_, {&out, &offsets_[depth]}, p, groups);
}

}  // namespace bubbles::gpu
