#pragma once
/// Exclusive prefix scan of uint32 on the device, any length (a reusable building block:
/// counting sorts, stream compaction). Blocks of BUBBLES_SCAN_BLOCK elements are scanned
/// in shared memory, their totals scanned recursively and added back. Integer addition
/// is exact, so the result is deterministic and equals the sequential scan.
#include <cstdint>
#include <vector>

#include "sim/vulkan/vulkan_context.h"

namespace bubbles::gpu {

/// Grows `b` to at least `bytes` (x1.5 headroom). The old buffer is parked in `retired`
/// (not destroyed), so commands already recorded against it stay valid until the owner
/// goes away.
void ensure_capacity(Context& ctx, Buffer& b, size_t bytes, std::vector<Buffer>& retired);

/// Exclusive scan of uint32 buffers (kernels levelset_scan_block / levelset_scan_add and
/// per-depth scratch; one host thread).
class PrefixScan {
 public:
  /// Builds the two kernels; scratch grows on demand.
  explicit PrefixScan(Context& ctx);

  /// Records out[i] = in[0] + ... + in[i-1] for i < n and out[n] = the total (uint32,
  /// wrapping). `in` holds at least n words, `out` at least n + 1; they must differ.
  /// n <= 65535 * BUBBLES_SCAN_BLOCK.
  void exclusive(Stream& s, const Buffer& in, Buffer& out, uint32_t n);

 private:
  void level(Stream& s, const Buffer& in, Buffer& out, uint32_t n, size_t depth);
  /// Recursion depths: 65535 * 1024 elements need 3 (fixed, so references stay valid).
  static constexpr size_t kMaxDepth = 4;
  Context& ctx_;
  Kernel block_, add_;
  std::vector<Buffer> sums_, offsets_;  // per recursion depth
  std::vector<Buffer> retired_;
};

}  // namespace bubbles::gpu
