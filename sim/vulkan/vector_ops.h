#pragma once
/// Vector operations of the CG solver on the device (shaders/common/): y = a x + b y and a
/// deterministic two-pass dot product accumulated in double (the CPU path also sums in
/// double; the fixed reduction tree makes the device result reproducible run to run).
#include <cstdint>

#include "sim/vulkan/vulkan_context.h"

namespace bubbles::gpu {

class VectorOps {
 public:
  explicit VectorOps(Context& ctx);

  /// Records y = a x + b y over the first n floats.
  void axpby(Stream& s, const Buffer& x, Buffer& y, float a, float b, uint32_t n);
  /// Records the dot product of the first n floats of x and y into result (one double at
  /// element `slot` of `result`, which holds doubles).
  void dot(Stream& s, const Buffer& x, const Buffer& y, uint32_t n, Buffer& result);
  /// dot() then submit and read: the value as a double.
  double dot_now(Stream& s, const Buffer& x, const Buffer& y, uint32_t n);

 private:
  Buffer& partials(uint32_t groups);
  Context& ctx_;
  Kernel axpby_, dot_partials_, sum_final_;
  Buffer partials_, scalar_;
};

}  // namespace bubbles::gpu
