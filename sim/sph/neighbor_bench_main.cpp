// bubbles_bench_neighbors: times NeighborGrid::build and one full neighbour sweep (the SPH
// density rho_i = sum_j m_j W_poly6(x_i - x_j, h)) for N particles uniform in a unit box,
// with h chosen for ~30 neighbours each. Prints one line per N: milliseconds (best of
// the repeats) and nanoseconds per particle. Timings are reported, never asserted.
//   usage: bubbles_bench_neighbors [repeats=5] [cell/h=1] [N ...]   (default N: 10000 100000 1000000)
// cell/h < 1 (e.g. 0.5) is allowed: queries stay exact and scan fewer candidates.
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <vector>
#include "sim/core/parallel.h"
#include "sim/core/rng.h"
#include "sim/core/timer.h"
#include "sim/sph/kernels.h"
#include "sim/sph/neighbor_grid.h"

using namespace bubbles;

namespace {

// One density sweep over the queries in the given order (particle indices); returns the
// mean neighbour count (self included).
double density_sweep(BubbleParticles& p, const NeighborGrid& g, float h, std::span<const uint32_t> queries) {
  std::vector<int> count(p.size());
  parallel_for(int64_t(queries.size()), [&](int64_t q) {
    const uint32_t i = queries[size_t(q)];
    double rho = 0;  // double accumulation (house style)
    int c = 0;
    g.for_each_neighbor(p.position(i), h, [&](uint32_t j, Vec3f, float d2) {
      rho += double(p.mass[j]) * poly6_w_r2(d2, h);
      ++c;
    });
    p.density[i] = float(rho);
    count[i] = c;
  });
  double total = 0;
  for (int c : count) total += c;
  return total / double(std::max<size_t>(1, p.size()));
}

template <class F>
double best_seconds(int repeats, F&& f) {
  double best = 1e30;
  for (int r = 0; r < repeats; ++r) {
    Stopwatch w;
    f();
    best = std::min(best, w.seconds());
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  const float cell_over_h = argc > 2 ? float(std::atof(argv[2])) : 1.0f;
  if (!(cell_over_h > 0.0f)) {
    std::fprintf(stderr, "cell/h must be > 0\n");
    return 2;
  }
  std::vector<long> sizes;
  for (int a = 3; a < argc; ++a) sizes.push_back(std::atol(argv[a]));
  if (sizes.empty()) sizes = {10000, 100000, 1000000};
  std::printf("# threads %d, best of %d; N uniform in [0,1]^3, h from 4/3 pi h^3 N = 30, cell = %g h\n",
              tbb::info::default_concurrency(), repeats, double(cell_over_h));
  std::printf("# sweep = density rho_i = sum_j m_j W_poly6 over all i; queries taken in\n"
              "#   index: particle index order, particles stored in random order\n"
              "#   cell:  cell order (sorted_indices), particles stored in random order\n"
              "#   stored: particles first reordered by cell (BubbleParticles::reorder), index order\n");
  std::printf("# %8s %8s %8s %9s %7s | %9s %7s | %9s %7s | %9s %7s | %6s\n", "N", "h", "cells", "build_ms", "ns/p",
              "index_ms", "ns/p", "cell_ms", "ns/p", "stored_ms", "ns/p", "nbrs");
  for (const long n : sizes) {
    const float h = float(std::cbrt(30.0 / (4.0 / 3.0 * M_PI * double(n))));
    BubbleParticles p;
    p.reserve(size_t(n));
    Pcg32 rng(42);
    for (long i = 0; i < n; ++i) p.add({rng.uniform(), rng.uniform(), rng.uniform()}, {}, h, 1.0f / float(n));
    const float cell = h * cell_over_h;
    const Vec3i dims = neighbor_grid_dims_for_box({0, 0, 0}, {1, 1, 1}, cell);
    NeighborGrid g;
    const double t_build = best_seconds(repeats, [&] { g.build(p, {0, 0, 0}, cell, dims); });
    std::vector<uint32_t> identity(static_cast<size_t>(n));
    for (size_t i = 0; i < identity.size(); ++i) identity[i] = uint32_t(i);
    const std::vector<uint32_t> by_cell(g.sorted_indices().begin(), g.sorted_indices().end());
    double nbrs = 0;
    const double t_index = best_seconds(repeats, [&] { nbrs = density_sweep(p, g, h, identity); });
    const double t_cell = best_seconds(repeats, [&] { density_sweep(p, g, h, by_cell); });
    p.reorder(by_cell);
    g.build(p, {0, 0, 0}, cell, dims);
    const double t_stored = best_seconds(repeats, [&] { density_sweep(p, g, h, identity); });
    const double ns = 1e9 / double(n);
    std::printf("  %8ld %8.5f %8lld %9.3f %7.1f | %9.3f %7.1f | %9.3f %7.1f | %9.3f %7.1f | %6.2f\n", n, h,
                (long long)dims.volume(), t_build * 1e3, t_build * ns, t_index * 1e3, t_index * ns, t_cell * 1e3,
                t_cell * ns, t_stored * 1e3, t_stored * ns, nbrs);
  }
  return 0;
}
