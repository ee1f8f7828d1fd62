#pragma once
/// Deterministic exclusive prefix scan of uint32 arrays on the device (any length): the
/// one scan of the backend (counting sorts of the neighbour grid and of the particle
/// level set's binning, stream compactions). Multi-pass:
/// every workgroup scans BUBBLES_SCAN_BLOCK elements in place and writes its block
/// total; the totals are scanned the same way (recursively, one level per factor of
/// 1024); then each level's scanned totals are added back. Integer sums are exact, so the
/// result equals the sequential CPU scan bit for bit.
///
/// Also the 1-D launch helper: 1-D kernels (using dispatch_thread_index() of
/// shaders/common/dispatch.glsl) run as a 2-D grid of workgroups so that more than 65535
/// groups (16.7M threads) fit the guaranteed dispatch limits.
#include <cstdint>
#include <vector>

#include "sim/vulkan/vulkan_context.h"

namespace bubbles::gpu {

/// Workgroup counts (x, y) covering `groups` 1-D workgroups: x <= 65535, x * y >= groups.
struct Groups2d {
  uint32_t x = 1, y = 1;
};
/// The 2-D grid of workgroups for `groups` workgroups (see Groups2d).
Groups2d groups_2d(uint64_t groups);
/// Records k over n threads of BUBBLES_LOCAL_1D-wide workgroups as a 2-D grid (nothing
/// when n == 0). push is the kernel's push-constant struct.
template <class P>
void dispatch_1d(Stream& s, const Kernel& k, std::initializer_list<const Buffer*> buffers, const P& push,
                     uint64_t n);

/// Grows `b` to at least `bytes` (x1.5 headroom). The old buffer is parked in `retired`
/// (not destroyed), so commands already recorded against it stay valid until the owner
/// goes away.
void ensure_capacity(Context& ctx, Buffer& b, size_t bytes, std::vector<Buffer>& retired);

/// The scan's pipelines and per-level scratch (block totals). Reused between calls; the
/// scratch only grows, and buffers it outgrows are kept until the DeviceScan is destroyed,
/// so commands recorded earlier into a not yet submitted Stream stay valid.
class DeviceScan {
 public:
  explicit DeviceScan(Context& ctx);
  /// Records data[0..n) = exclusive prefix sums of data[0..n) (uint32, in place):
  /// data[i] = sum of the old data[0..i). Sums wrap modulo 2^32 (callers keep totals
  /// below that).
  void exclusive(Stream& s, Buffer& data, uint32_t n);
  /// Records out[i] = in[0] + ... + in[i-1] for i < n and out[n] = the total; `in` holds
  /// at least n words, `out` at least n + 1, and they differ.
  void exclusive_with_total(Stream& s, const Buffer& in, Buffer& out, uint32_t n);

 private:
  void record(Stream& s, Buffer& data, uint32_t n, size_t level);
  Buffer& level_sums(size_t level, uint32_t groups);
  Context& ctx_;
  Kernel blocks_, add_;
  static constexpr size_t kLevels = 4;  // 1024^4 > 2^32 elements
  std::vector<Buffer> sums_;     // per level: block totals (kLevels, never resized)
  std::vector<Buffer> retired_;  // outgrown scratch (see class comment)
};

}  // namespace bubbles::gpu

#include "shaders/layout.h"

namespace bubbles::gpu {
template <class P>
void dispatch_1d(Stream& s, const Kernel& k, std::initializer_list<const Buffer*> buffers, const P& push,
                     uint64_t n) {
  if (n == 0) return;
  const Groups2d g = groups_2d(groups_for(n, BUBBLES_LOCAL_1D));
  s.dispatch(k, buffers, push, g.x, g.y);
}
}  // namespace bubbles::gpu
