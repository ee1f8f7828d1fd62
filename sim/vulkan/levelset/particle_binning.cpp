#include "sim/vulkan/levelset/particle_binning.h"

#include "shaders/layout.h"
#include "sim/core/error.h"

namespace bubbles::gpu {

ParticleBinning::ParticleBinning(Context& ctx)
    : ctx_(ctx),
      scan_(ctx),
      count_(ctx, "levelset_bin_count", 2, sizeof(GpuBinParams)),
      scatter_(ctx, "levelset_bin_scatter", 4, sizeof(GpuBinParams)),
      sort_(ctx, "levelset_bin_sort", 2, sizeof(GpuBinParams)) {}

void ParticleBinning::build(Stream& s, const Buffer& keys, uint32_t n, uint32_t bins) {
  const uint32_t max_groups = ctx_.limits().maxComputeWorkGroupCount[0];
  BUBBLES_CHECK_LE(groups_for(n, BUBBLES_LOCAL_1D), max_groups);
  BUBBLES_CHECK_LE(groups_for(bins, BUBBLES_LOCAL_1D), max_groups);
  ensure_capacity(ctx_, counts_, size_t(bins) * 4, retired_);
  ensure_capacity(ctx_, cursor_, size_t(bins) * 4, retired_);
  ensure_capacity(ctx_, start_, (size_t(bins) + 1) * 4, retired_);
  ensure_capacity(ctx_, sorted_, size_t(n) * 4, retired_);
  const GpuBinParams p{n, bins, 0, 0};
  s.fill(counts_, 0u, size_t(bins) * 4);
  s.fill(cursor_, 0u, size_t(bins) * 4);
  if (n > 0) s.dispatch(count_, {&keys, &counts_}, p, groups_for(n, BUBBLES_LOCAL_1D));
  scan_.exclusive_with_total(s, counts_, start_, bins);
  if (n > 0) s.dispatch(scatter_, {&keys, &start_, &cursor_, &sorted_}, p, groups_for(n, BUBBLES_LOCAL_1D));
  if (bins > 0) s.dispatch(sort_, {&start_, &sorted_}, p, groups_for(bins, BUBBLES_LOCAL_1D));
}

}  // namespace bubbles::gpu
