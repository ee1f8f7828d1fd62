// bubbles_grid_bench [cpu|vulkan] [repeats] [large]: prints bench_grid_kernels' timings
// (a stand-alone driver until `bubbles bench kernels` calls the family benches).
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "sim/vulkan/grid/grid_bench.h"

int main(int argc, char** argv) {
  using namespace bubbles::gpu;
  const bool device = argc > 1 && std::string(argv[1]) == "vulkan";
  KernelBenchOptions opts;
  opts.repeats = argc > 2 ? std::atoi(argv[2]) : 3;
  opts.large = argc > 3 && std::string(argv[3]) == "large";
  std::unique_ptr<Context> ctx;
  if (device) {
    ctx = Context::create(/*allow_cpu=*/true);
    std::printf("device: %s\n", ctx->info().name.c_str());
  }
  for (const KernelTiming& t : bench_grid_kernels(ctx.get(), opts))
    std::printf("%-4s %-34s %-12s %10.4f ms  %8.1f MB  %7.2f GB/s  (%d)\n", device ? "vk" : "cpu", t.kernel.c_str(),
                t.size.c_str(), t.seconds * 1e3, t.bytes / 1e6, t.bytes / t.seconds / 1e9, t.repeats);
  return 0;
}
