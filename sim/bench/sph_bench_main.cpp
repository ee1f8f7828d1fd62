// bubbles_bench_sph [--repeats N] [--substeps S] [--grid N] [--per-cell D] [--threads T] [--simd baseline|avx2] [--no-self-induced] [--count N ...]:
// prints the SPH substep benchmark as one JSON object (the app exposes the same as
// `bubbles bench sph`).
#include <tbb/global_control.h>

#include <cstdlib>
#include <memory>
#include <iostream>
#include <string>
#include "sim/bench/sph_bench.h"
#include "sim/sph/sph_forces.h"

int main(int argc, char** argv) {
  bubbles::SphBenchOptions o;
  bool counts_given = false;
  int threads = 0;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    const bool has_value = a + 1 < argc;
    if (arg == "--repeats" && has_value) o.repeats = std::atoi(argv[++a]);
    else if (arg == "--substeps" && has_value) o.substeps = std::atoi(argv[++a]);
    else if (arg == "--grid" && has_value) o.grid = std::atoi(argv[++a]);
    else if (arg == "--per-cell" && has_value) o.per_cell = float(std::atof(argv[++a]));
    else if (arg == "--threads" && has_value) threads = std::atoi(argv[++a]);
    else if (arg == "--no-self-induced") o.self_induced = false;
    else if (arg == "--simd" && has_value) {
      const std::string v = argv[++a];
      if (v != "baseline" && v != "avx2") {
        std::cerr << "--simd: baseline or avx2, got " << v << "\n";
        return 2;
      }
      bubbles::set_sph_simd(v == "avx2" ? bubbles::SphSimd::kAvx2 : bubbles::SphSimd::kBaseline);
    }
    else if (arg == "--count" && has_value) {
      if (!counts_given) o.counts.clear();
      counts_given = true;
      o.counts.push_back(size_t(std::atoll(argv[++a])));
    } else {
      std::cerr << "usage: bubbles_bench_sph [--repeats N] [--substeps S] [--grid N] [--per-cell D] [--threads T] [--simd baseline|avx2] [--no-self-induced] [--count N]...\n";
      return 2;
    }
  }
  if (o.repeats < 1 || o.substeps < 1 || o.grid < 8 || !(o.per_cell > 0.0f)) {
    std::cerr << "need --repeats >= 1, --substeps >= 1, --grid >= 8, --per-cell > 0\n";
    return 2;
  }
  std::unique_ptr<tbb::global_control> limit;
  if (threads > 0) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);
  std::cout << bubbles::run_sph_bench(o).dump(2) << "\n";
  return 0;
}
