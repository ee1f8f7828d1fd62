#include "sim/vulkan/sph/sph_pair_bench.h"

#include "sim/bench/sph_bench.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "sim/core/rng.h"
#include "sim/sph/neighbor_grid.h"
#include "sim/sph/sph_forces.h"
#include "sim/vulkan/device_bubbles.h"
#include "sim/vulkan/sph/sph_neighbor_grid.h"
#include "sim/vulkan/sph/sph_pair.h"

namespace bubbles::gpu {
namespace {

constexpr int kRes = 128;       // domain cells per axis
constexpr float kDx = 0.01f;    // m
constexpr float kPerCell = 1.5f;

// The plume of `bubbles bench sph` (positions and radii; velocity is irrelevant here).
BubbleParticles plume(size_t count) { return sph_bench_plume(count, kRes, kDx, kPerCell); }

// A smooth vorticity field (1/s), the curl of an ABC flow of amplitude 0.1 m/s.
std::vector<Vec3f> vorticity(const BubbleParticles& p) {
  const float k = 2.0f * kPiF / (float(kRes) * kDx), a = 0.1f * k;
  std::vector<Vec3f> w(p.size());
  for (size_t i = 0; i < p.size(); ++i)
    w[i] = {a * (std::sin(k * p.z[i]) + std::cos(k * p.y[i])), a * (std::sin(k * p.x[i]) + std::cos(k * p.z[i])),
            a * (std::sin(k * p.y[i]) + std::cos(k * p.x[i]))};
  return w;
}

SphForceParams bench_params() {
  SphForceParams prm;
  prm.pressure_on = true;
  prm.pressure_k = 1.0f;
  prm.cohesion_on = true;
  prm.cohesion_k = 1e-10f;
  prm.vorticity_on = true;
  prm.vorticity_eps = 1e-6f;
  return prm;
}

}  // namespace

std::vector<KernelTiming> bench_sph_pair_kernels(Context* ctx, const KernelBenchOptions& opts) {
  std::vector<KernelTiming> out;
  std::vector<size_t> counts{100000};
  if (opts.large) counts.push_back(1000000);
  const SphForceParams prm = bench_params();
  SphForceParams uncapped = prm;
  uncapped.max_neighbors = 0;
  const float r_max = 0.8f * kDx;
  const float radius = sph_interaction_radius_for(r_max, prm);
  const Vec3f origin{};
  const float ext = float(kRes) * kDx;
  const Vec3i dims = neighbor_grid_dims_for_box(origin, {ext, ext, ext}, radius);
  const double c1 = double(dims.volume()) + 1.0;  // cell_start entries
  for (const size_t count : counts) {
    const int repeats = count >= 1000000 ? 1 : opts.repeats;  // large size: one timed call
    const BubbleParticles p0 = plume(count);
    const std::vector<Vec3f> omega = vorticity(p0);
    const std::string size = std::to_string(count) + " bubbles";
    const double n = double(count);
    // Least traffic (bytes): build reads x,y,z (12 n), writes particle_cell, sorted (8 n),
    // sorted positions (12 n) and cell_start (4 c1); density reads positions, radius, mass
    // (20 n) and cell_start, writes density, pressure (8 n); pair forces read positions,
    // radius, mass, density, pressure, omega (36 n) and cell_start, write f (12 n) and
    // others (4 n).
    const double b_build = 32 * n + 4 * c1, b_density = 28 * n + 4 * c1, b_pair = 52 * n + 4 * c1;
    auto add = [&](const char* kernel, double seconds, double bytes) {
      out.push_back(KernelTiming{"sph", kernel, size, seconds, bytes, repeats});
    };
    if (!ctx) {
      BubbleParticles p = p0;
      NeighborGrid g;
      add("sph_neighbor_build", median_seconds(repeats, [&] { g.build(p, origin, radius, dims); }), b_build);
      add("sph_density", median_seconds(repeats, [&] { compute_sph_density(p, g, uncapped); }), b_density);
      add("sph_pair_forces", median_seconds(repeats, [&] { compute_sph_pair_forces(p, g, omega, uncapped); }), b_pair);
      SphSortedWork w;
      std::vector<uint32_t> others(count);
      add("sph_forces_sorted", median_seconds(repeats, [&] {
            compute_sph_forces_sorted(p, g, omega, prm, ForceWrite::kOverwrite, w, radius, others);
          }), b_density + b_pair);
      continue;
    }
    DeviceBubbles b(*ctx, uint32_t(count));
    b.upload(*ctx, p0);
    std::vector<float> om(3 * count);
    for (size_t i = 0; i < count; ++i) om[3 * i] = omega[i].x, om[3 * i + 1] = omega[i].y, om[3 * i + 2] = omega[i].z;
    Buffer omega_b = Buffer::from<float>(*ctx, om);
    Buffer others(*ctx, count * 4), capped(*ctx, 4);
    DeviceNeighborGrid g(*ctx);
    Stream s(*ctx);
    add("sph_neighbor_build", median_seconds(repeats, [&] {
          g.build(s, b, origin, radius, dims);
          s.submit();
        }), b_build);
    add("sph_density", median_seconds(repeats, [&] {
          sph_density(s, b, g, uncapped);
          s.submit();
        }), b_density);
    add("sph_pair_forces", median_seconds(repeats, [&] {
          sph_pair_forces(s, b, g, &omega_b, uncapped, ForceWrite::kOverwrite, radius, &others, capped);
          s.submit();
        }), b_pair);
    add("sph_forces_sorted", median_seconds(repeats, [&] {
          sph_forces_sorted(s, b, g, &omega_b, prm, ForceWrite::kOverwrite, radius, &others, capped);
          s.submit();
        }), b_density + b_pair);
  }
  return out;
}

}  // namespace bubbles::gpu
