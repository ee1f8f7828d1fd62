#pragma once
/// Per-kernel timings for `bubbles bench kernels --device cpu|vulkan` (issue 6). Each
/// kernel family (sim/vulkan/<family>/) provides one bench function that times its
/// kernels on the CPU path (ctx == nullptr) or on the device, at the sizes the issue
/// names, on synthetic inputs it builds itself.
#include <string>
#include <vector>

#include "sim/vulkan/vulkan_context.h"

namespace bubbles::gpu {

/// One kernel at one size on one backend.
struct KernelTiming {
  std::string family;       ///< "grid", "pressure", "levelset", "sph"
  std::string kernel;       ///< e.g. "advect_velocity_maccormack"
  std::string size;         ///< e.g. "128x128x128", "100000 bubbles"
  double seconds = 0;       ///< wall seconds per call (median of the repeats)
  double bytes = 0;         ///< bytes the call must read + write at least (for bandwidth)
  int repeats = 0;          ///< calls timed
};

/// Bench settings shared by the families.
struct KernelBenchOptions {
  int repeats = 5;          ///< calls per kernel (median reported)
  bool large = true;        ///< include the large sizes (256x128x128 grid, 1M bubbles)
};

/// Median seconds per call of `call` (run once to warm up, then opts.repeats times).
/// For device kernels `call` must record and submit (Stream::submit waits).
template <class F>
double median_seconds(int repeats, F&& call);

}  // namespace bubbles::gpu

#include <algorithm>
#include <chrono>

namespace bubbles::gpu {
template <class F>
double median_seconds(int repeats, F&& call) {
  call();
  std::vector<double> t;
  for (int r = 0; r < std::max(1, repeats); ++r) {
    const auto a = std::chrono::steady_clock::now();
    call();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}
}  // namespace bubbles::gpu
