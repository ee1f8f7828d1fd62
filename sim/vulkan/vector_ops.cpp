#include "sim/vulkan/vector_ops.h"

#include "shaders/layout.h"

namespace bubbles::gpu {

VectorOps::VectorOps(Context& ctx)
    : ctx_(ctx),
      axpby_(ctx, "vector_axpby", 2, sizeof(GpuVectorOp)),
      dot_partials_(ctx, "reduce_dot_partials", 3, sizeof(GpuVectorOp)),
      sum_final_(ctx, "reduce_sum_final", 2, sizeof(GpuVectorOp)),
      scalar_(ctx, sizeof(double)) {}

Buffer& VectorOps::partials(uint32_t groups) {
  const size_t need = size_t(groups) * sizeof(double);
  if (!partials_ || partials_.bytes() < need) partials_ = Buffer(ctx_, need);
  return partials_;
}

void VectorOps::axpby(Stream& s, const Buffer& x, Buffer& y, float a, float b, uint32_t n) {
  const GpuVectorOp op{n, a, b, 0};
  s.dispatch(axpby_, {&x, &y}, op, groups_for(n, BUBBLES_LOCAL_1D));
}

void VectorOps::dot(Stream& s, const Buffer& x, const Buffer& y, uint32_t n, Buffer& result) {
  const uint32_t groups = std::max<uint32_t>(1, groups_for(n, BUBBLES_REDUCE_CHUNK));
  Buffer& p = partials(groups);
  s.dispatch(dot_partials_, {&x, &y, &p}, GpuVectorOp{n, 0, 0, 0}, groups);
  s.dispatch(sum_final_, {&p, &result}, GpuVectorOp{groups, 0, 0, 0}, 1);
}

double VectorOps::dot_now(Stream& s, const Buffer& x, const Buffer& y, uint32_t n) {
  dot(s, x, y, n, scalar_);
  s.submit();
  double v = 0;
  scalar_.download(&v, sizeof v);
  return v;
}

}  // namespace bubbles::gpu
