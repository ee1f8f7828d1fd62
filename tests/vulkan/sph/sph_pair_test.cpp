// Device SPH density and pair forces (Hong et al. 2008 eqs. 3, 4, 7, 8) against the CPU
// launchers they mirror: compute_sph_forces (uncapped reference) and
// compute_sph_forces_sorted (capped), on 5,000 random bubbles with radii 0.3-0.8 dx in a
// 0.1 m box, every term on, random vorticity, some particles outside the grid and a few
// exact duplicates (coincident pairs).
//
// Tolerances:
//  - density, relative 1e-5: every term m_j W_j is formed with the CPU's float
//    operations in the same order (no fused multiply-adds) and summed in double in the
//    same order as compute_sph_density, so the only differences are the device's division
//    and square root (Vulkan allows 2.5 ulp for division) inside W's coefficients: a few
//    float ulp (~1e-6) per term, far below 1e-5. Against the sorted launcher (its double
//    sum in 4 lanes) the same bound holds.
//  - forces, |F_gpu - F_cpu| <= 1e-4 max_n |F_cpu| per component: each pair term agrees
//    to a few ulp (sqrt, 1/r, the kernel divisions may round differently on the device; the
//    sorted CPU launcher also uses rsqrt/rcp estimates), but a particle's force is a sum of
//    ~100 terms of both signs that largely cancel, so a relative error per particle is
//    unbounded; the error is bounded by ~1e-6 of the sum of |terms|, which is below the
//    largest force scale. Relative to max |F| is the scale the integrator sees.
//  - others, capped counts, integer: exact.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "sim/core/rng.h"
#include "sim/sph/neighbor_grid.h"
#include "sim/sph/sph_forces.h"
#include "sim/vulkan/device_bubbles.h"
#include "sim/vulkan/sph/sph_neighbor_grid.h"
#include "sim/vulkan/sph/sph_pair.h"
#include "tests/vulkan/vulkan_test_context.h"

namespace bubbles::gpu {
namespace {

constexpr float kDx = 0.01f;  // grid spacing (m)
constexpr float kBox = 0.1f;  // m
constexpr float kRhoAir = 1.2f;

BubbleParticles random_bubbles(int n, uint64_t seed) {
  BubbleParticles p;
  Pcg32 rng(seed);
  for (int k = 0; k < n; ++k) {
    Vec3f x{rng.uniform(0, kBox), rng.uniform(0, kBox), rng.uniform(0, kBox)};
    if (k % 50 == 0) x.x += 0.02f;  // 2 %: outside the grid (clamped into border cells)
    const float r = rng.uniform(0.3f, 0.8f) * kDx;
    p.add(x, {}, r, mass_for_radius(r, kRhoAir));
  }
  for (int k = 0; k < 40; k += 4) p.add(p.position(size_t(k)), {}, p.radius[size_t(k)], p.mass[size_t(k)]);
  return p;
}

std::vector<Vec3f> random_omega(size_t n, uint64_t seed) {
  Pcg32 rng(seed);
  std::vector<Vec3f> w(n);
  for (Vec3f& v : w) v = {rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(-50, 50)};
  return w;
}

// All three terms on, with coefficients of comparable magnitude (as tests/sph).
SphForceParams all_on() {
  SphForceParams prm;
  prm.pressure_k = 1.0f;
  prm.cohesion_on = true;
  const float r = 0.5f * kDx;
  prm.cohesion_k = float(cohesion_k_for_balance(r, mass_for_radius(r, kRhoAir), 1.5 * r, prm));
  prm.vorticity_on = true;
  prm.vorticity_eps = 1e-4f;
  return prm;
}

struct Fixture {
  BubbleParticles p;
  std::vector<Vec3f> omega;
  NeighborGrid grid;
  float radius = 0;
};

Fixture make_fixture(const SphForceParams& prm, uint64_t seed) {
  Fixture f;
  f.p = random_bubbles(5000, seed);
  f.omega = random_omega(f.p.size(), seed + 1);
  f.radius = sph_interaction_radius(f.p, prm);
  f.grid.build(f.p, {0, 0, 0}, f.radius, neighbor_grid_dims_for_box({0, 0, 0}, {kBox, kBox, kBox}, f.radius));
  return f;
}

void expect_density_near(const std::vector<float>& got, const std::vector<float>& ref, const std::string& what) {
  ASSERT_EQ(got.size(), ref.size());
  double worst = 0;
  for (size_t i = 0; i < got.size(); ++i) {
    ASSERT_LE(std::fabs(got[i] - ref[i]), 1e-5f * std::fabs(ref[i])) << what << " particle " << i;
    worst = std::max(worst, std::fabs(double(got[i]) - ref[i]) / std::fabs(double(ref[i])));
  }
  std::printf("  %s: max density rel diff %.3g\n", what.c_str(), worst);
}

void expect_forces_near(const BubbleParticles& got, const BubbleParticles& ref, const std::string& what) {
  float fmax = 0;
  for (size_t i = 0; i < ref.size(); ++i) fmax = std::max(fmax, length(ref.force(i)));
  ASSERT_GT(fmax, 0.0f) << what;
  const float tol = 1e-4f * fmax;
  double worst = 0;
  for (size_t i = 0; i < ref.size(); ++i) {
    worst = std::max({worst, std::fabs(double(got.fx[i]) - ref.fx[i]), std::fabs(double(got.fy[i]) - ref.fy[i]),
                      std::fabs(double(got.fz[i]) - ref.fz[i])});
    ASSERT_NEAR(got.fx[i], ref.fx[i], tol) << what << " particle " << i;
    ASSERT_NEAR(got.fy[i], ref.fy[i], tol) << what << " particle " << i;
    ASSERT_NEAR(got.fz[i], ref.fz[i], tol) << what << " particle " << i;
  }
  std::printf("  %s: max |dF| / max |F| = %.3g\n", what.c_str(), worst / fmax);
}

// Runs the device path: grid build, density (capped or not), pair forces.
struct DeviceRun {
  BubbleParticles out;
  std::vector<uint32_t> others;
  uint32_t capped = 0;
};
DeviceRun run_device(Context& ctx, const Fixture& f, const SphForceParams& prm, bool capped_density, ForceWrite mode,
                     const BubbleParticles* start = nullptr) {
  const BubbleParticles& in = start ? *start : f.p;
  DeviceBubbles b(ctx, uint32_t(in.size()));
  b.upload(ctx, in);
  DeviceNeighborGrid g(ctx);
  std::vector<float> om(3 * f.omega.size());
  for (size_t i = 0; i < f.omega.size(); ++i) om[3 * i] = f.omega[i].x, om[3 * i + 1] = f.omega[i].y, om[3 * i + 2] = f.omega[i].z;
  Buffer omega = Buffer::from<float>(ctx, om);
  Buffer others(ctx, in.size() * 4), capped(ctx, 4);
  Stream s(ctx);
  g.build(s, b, f.grid.origin(), f.grid.cell_size(), f.grid.dims());
  if (capped_density) sph_density_capped(s, b, g, prm, f.radius);
  else sph_density(s, b, g, prm);
  sph_pair_forces(s, b, g, &omega, prm, mode, f.radius, &others, capped);
  s.submit();
  DeviceRun r;
  b.download(r.out);
  r.others = others.read<uint32_t>();
  r.capped = capped.read<uint32_t>()[0];
  return r;
}

// Uncapped: density and forces as compute_sph_forces, for every switch combination.
TEST(DeviceSphPair, UncappedEqualsComputeSphForces) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  const Fixture f = make_fixture(all_on(), 21);
  for (int mask = 1; mask < 8; ++mask) {
    SphForceParams prm = all_on();
    prm.pressure_on = mask & 1;
    prm.cohesion_on = mask & 2;
    prm.vorticity_on = mask & 4;
    prm.max_neighbors = 0;
    BubbleParticles ref = f.p;
    compute_sph_forces(ref, f.grid, f.omega, prm);
    const DeviceRun d = run_device(*ctx, f, prm, false, ForceWrite::kOverwrite);
    const std::string what = "mask " + std::to_string(mask);
    expect_density_near(d.out.density, ref.density, what);
    expect_density_near(d.out.pressure, ref.pressure, what);
    expect_forces_near(d.out, ref, what);
    EXPECT_EQ(d.capped, 0u);
    // others[n] = every other particle within the radius (the sorted launcher, uncapped).
    BubbleParticles q = f.p;
    SphSortedWork w;
    std::vector<uint32_t> others(f.p.size());
    compute_sph_forces_sorted(q, f.grid, f.omega, prm, ForceWrite::kOverwrite, w, f.radius, others);
    EXPECT_EQ(std::vector<uint32_t>(d.others.begin(), d.others.begin() + long(f.p.size())), others) << what;
  }
}

// The default cap (128, not reached here) and a cap of 24 (most lists truncated), against
// compute_sph_forces_sorted: densities, forces, others[n] and the capped count.
TEST(DeviceSphPair, CappedEqualsComputeSphForcesSorted) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  const Fixture f = make_fixture(all_on(), 31);
  for (int cap : {128, 24}) {
    SphForceParams prm = all_on();
    prm.max_neighbors = cap;
    BubbleParticles ref = f.p;
    SphSortedWork w;
    std::vector<uint32_t> others(f.p.size());
    const size_t capped = compute_sph_forces_sorted(ref, f.grid, f.omega, prm, ForceWrite::kOverwrite, w, f.radius, others);
    const DeviceRun d = run_device(*ctx, f, prm, true, ForceWrite::kOverwrite);
    const std::string what = "cap " + std::to_string(cap);
    if (cap == 24) {
      EXPECT_GT(capped, f.p.size() / 2) << "the cap must bite in this case";
    }
    std::printf("  %s: %zu particles capped\n", what.c_str(), capped);
    EXPECT_EQ(d.capped, uint32_t(capped)) << what;
    EXPECT_EQ(std::vector<uint32_t>(d.others.begin(), d.others.begin() + long(f.p.size())), others) << what;
    expect_density_near(d.out.density, ref.density, what);
    expect_forces_near(d.out, ref, what);
  }
}

// Pathological crowding (the CPU's NeighborCapKeepsTheFirstNeighborsInVisitOrder case):
// 600 bubbles in a 2 mm cube, all in one neighbour cell (so the grid's crowded-cell merge
// sort runs), each sees all 599 others; cap 32: every particle capped with exactly 32
// others, the self term sometimes past the cut.
TEST(DeviceSphPair, CrowdedCellCapEqualsComputeSphForcesSorted) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  SphForceParams prm = all_on();
  prm.max_neighbors = 32;
  Fixture f;
  Pcg32 rng(81);
  for (int k = 0; k < 600; ++k) {
    const float r = rng.uniform(0.3f, 0.8f) * kDx;
    f.p.add({rng.uniform(0, 0.002f), rng.uniform(0, 0.002f), rng.uniform(0, 0.002f)}, {}, r, mass_for_radius(r, kRhoAir));
  }
  f.omega = random_omega(f.p.size(), 82);
  f.radius = sph_interaction_radius(f.p, prm);
  f.grid.build(f.p, {0, 0, 0}, f.radius, {1, 1, 1});
  BubbleParticles ref = f.p;
  SphSortedWork w;
  std::vector<uint32_t> others(f.p.size());
  ASSERT_EQ(compute_sph_forces_sorted(ref, f.grid, f.omega, prm, ForceWrite::kOverwrite, w, f.radius, others),
            f.p.size());
  const DeviceRun d = run_device(*ctx, f, prm, true, ForceWrite::kOverwrite);
  EXPECT_EQ(d.capped, uint32_t(f.p.size()));
  EXPECT_EQ(std::vector<uint32_t>(d.others.begin(), d.others.begin() + long(f.p.size())), others);
  expect_density_near(d.out.density, ref.density, "crowded");
  expect_forces_near(d.out, ref, "crowded");
}

// kAdd adds the pair sum to the existing force (float(double(f) + sum) on both sides).
TEST(DeviceSphPair, AddModeAddsToTheExistingForce) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  const Fixture f = make_fixture(all_on(), 41);
  SphForceParams prm = all_on();
  BubbleParticles start = f.p;
  for (size_t i = 0; i < start.size(); ++i) start.set_force(i, {1e-9f * float(i % 7), -2e-9f, 3e-9f});
  BubbleParticles ref = start;
  SphSortedWork w;
  compute_sph_forces_sorted(ref, f.grid, f.omega, prm, ForceWrite::kAdd, w, f.radius);
  const DeviceRun d = run_device(*ctx, f, prm, true, ForceWrite::kAdd, &start);
  expect_forces_near(d.out, ref, "kAdd");
}

}  // namespace
}  // namespace bubbles::gpu
