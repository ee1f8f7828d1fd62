#pragma once
/// Stable counting sort of particles into bins (grid cells) on the device: counts by
/// integer atomics, exclusive prefix scan, scatter, then each bin's range sorted by
/// particle index, so the result is the same as a stable sort by key on the host,
/// whatever the scheduling. Used by DeviceParticleLevelSet::correct (gather form of
/// Enright et al.'s scatter).
#include <cstdint>
#include <vector>

#include "sim/vulkan/scan.h"
#include "sim/vulkan/vulkan_context.h"

namespace bubbles::gpu {

/// The counting sort's kernels (levelset_bin_count / _scatter / _sort), scan and buffers.
class ParticleBinning {
 public:
  /// Builds the kernels; buffers grow on demand (old ones kept until destruction).
  explicit ParticleBinning(Context& ctx);

  /// Records the binning of n keys (uint32 per particle: its bin in 0..bins-1, or
  /// BUBBLES_BIN_NONE to leave it out). Afterwards start() holds bins + 1 offsets
  /// (start[b] = particles in bins < b; start[bins] = binned total) and sorted() the
  /// particle indices bin by bin, ascending within each bin.
  void build(Stream& s, const Buffer& keys, uint32_t n, uint32_t bins);
  /// Bin offsets (uint32, bins + 1 valid after build()).
  const Buffer& start() const { return start_; }
  /// Binned particle indices (uint32, start[bins] valid after build()).
  const Buffer& sorted() const { return sorted_; }

 private:
  Context& ctx_;
  DeviceScan scan_;
  Kernel count_, scatter_, sort_;
  Buffer counts_, start_, cursor_, sorted_;
  std::vector<Buffer> retired_;
};

}  // namespace bubbles::gpu
