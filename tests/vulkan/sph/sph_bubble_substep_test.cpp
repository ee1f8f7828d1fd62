// One grid step of the device per-bubble pipeline (DeviceBubbleSubstep, driven as
// BubbleSystem::advance drives its substeps) against BubbleSystem::advance itself, with
// two substeps, the SPH pair forces off (SPH-PAIR's part; the neighbour counts that mark
// lone bubbles are computed here by brute force, as compute_sph_forces_sorted counts them),
// obstacles, a free surface (popping), disturbance, lift, implicit drag, slip cap, water
// feedback and the self-induced correction.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>

#include "sim/sph/bubble_system.h"
#include "sim/vulkan/sph/sph_bubble_substep.h"
#include "sim/vulkan/sph/sph_neighbor_grid.h"
#include "sim/vulkan/sph/sph_pair.h"
#include "tests/vulkan/sph/sph_bubble_test_scene.h"
#include "tests/vulkan/vulkan_test_context.h"

namespace bubbles::gpu {
namespace {

using testing::bubble_test_grid;
using testing::bubble_test_phi;
using testing::bubble_test_solid;
using testing::random_bubbles;
using testing::swirling_velocity;

struct StepResult {
  std::map<uint32_t, std::array<float, 9>> bubble;  // id -> x, v, f
  MacVelocity accel;
  std::vector<double> faces;
  size_t popped = 0, slip_capped = 0;
};

// Others within radius of every bubble (NeighborGrid::for_each_neighbor's test d2 < r^2).
std::vector<uint32_t> brute_force_others(const BubbleParticles& p, float radius) {
  std::vector<uint32_t> others(p.size(), 0);
  const float r2 = radius * radius;
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = 0; j < p.size(); ++j) {
      if (i == j) continue;
      const Vec3f d = p.position(i) - p.position(j);
      if (dot(d, d) < r2) ++others[i];
    }
  return others;
}

StepResult run_cpu(const BubbleSystemSettings& set, const BubbleParticles& p, const GridDesc& g,
                   const SolidBoundary& solid, const MacVelocity& u, const Array3f& phi, float dt_grid) {
  BubbleSystem sys(set);
  for (size_t k = 0; k < p.size(); ++k) EXPECT_TRUE(sys.add_bubble(p.position(k), p.velocity(k), p.radius[k]));
  StepResult r;
  r.accel.resize(g);
  const BubbleStepStats st = sys.advance(g, solid, u, phi, dt_grid, r.accel, 998.0f);
  EXPECT_EQ(st.substeps, 2);
  r.popped = st.popped;
  r.slip_capped = st.slip_capped;
  const BubbleParticles& q = sys.particles();
  for (size_t k = 0; k < q.size(); ++k)
    r.bubble[sys.ids()[k]] = {q.x[k], q.y[k], q.z[k], q.vx[k], q.vy[k], q.vz[k], q.fx[k], q.fy[k], q.fz[k]};
  for (int a = 0; a < 3; ++a)
    r.faces.insert(r.faces.end(), sys.reactions().face_impulse(a).begin(), sys.reactions().face_impulse(a).end());
  return r;
}

// device_pairs: the pair forces and neighbour counts from SPH-PAIR's device kernels
// (sph_forces_sorted over a DeviceNeighborGrid of the domain), else zero forces and
// brute-force counts (pair terms off).
StepResult run_device(Context& ctx, const BubbleSystemSettings& set, const BubbleParticles& p, const GridDesc& g,
                      const SolidBoundary& solid, const MacVelocity& u, const Array3f& phi, float dt_grid,
                      bool device_pairs = false) {
  DeviceNeighborGrid ngrid(ctx);
  Buffer capped(ctx, 16);
  DeviceBubbleSubstep sub(ctx, g, set);
  sub.configure_reactions(&solid);
  DeviceBubbles b;
  sub.upload_bubbles(b, p);
  DeviceMac du(ctx, g), accel(ctx, g);
  du.upload(u);
  StepResult r;
  r.accel.resize(g);
  accel.upload(r.accel);
  DeviceSolids dsolid(ctx, g, solid);
  DeviceField dphi(ctx, g.res);
  dphi.upload(phi);
  DeviceVorticity w(ctx, g);
  Buffer others(ctx, size_t(b.capacity) * sizeof(uint32_t));

  Stream s(ctx);
  sub.reset_reactions(s);
  sub.begin_grid_step(s, b.count);
  sub.compute_vorticity(s, du, w);
  double remaining = double(dt_grid);
  int substeps = 0;
  uint64_t step = 0;
  while (remaining > 0.0 && substeps < set.max_substeps && b.count > 0) {
    BubbleParticles now;
    b.download(now);
    const float r_min = *std::min_element(now.radius.begin(), now.radius.end());
    const float r_max = *std::max_element(now.radius.begin(), now.radius.end());
    sub.interpolate_velocity(s, du, b);
    const double s_max = sub.max_speed_now(s, b);
    double dt = std::min(remaining, double(dt_grid) / set.min_substeps);
    if (s_max > 0.0) dt = std::min(dt, double(set.cfl) * double(r_min) / s_max);
    dt = std::max(dt, remaining / double(set.max_substeps - substeps));
    if (remaining - dt < 1e-6 * double(dt_grid)) dt = remaining;
    sub.interpolate_vorticity(s, w, b);
    const float rad = sph_interaction_radius_for(r_max, set.sph);
    if (device_pairs) {
      const float cell = std::max(rad, 1e-6f * g.dx);
      Vec3i dims;
      for (int a = 0; a < 3; ++a) dims[a] = int(std::ceil(g.extent()[a] / cell)) + 1;
      ngrid.build(s, b, g.origin, cell, dims);
      sph_forces_sorted(s, b, ngrid, nullptr, set.sph, ForceWrite::kOverwrite, rad, &others, capped);
    } else {
      // Stand-in for SPH-PAIR: pair forces zero (all terms off), neighbour counts.
      const std::vector<uint32_t> n_others = brute_force_others(now, rad);
      others.upload(n_others.data(), n_others.size() * sizeof(uint32_t));
      s.fill(b[BubbleField::FX], 0u);
      s.fill(b[BubbleField::FY], 0u);
      s.fill(b[BubbleField::FZ], 0u);
    }
    sub.integrate(s, b, float(dt), step, &others);
    sub.add_reaction_impulses(s, b, 1.0f);
    sub.move(s, b, dsolid, float(dt));
    ++step;
    sub.flag_popped(s, b, dphi);
    sub.add_reaction_impulses(s, b, 1.0f);
    r.popped += sub.remove_flagged(s, b);
    remaining -= dt;
    ++substeps;
  }
  EXPECT_EQ(substeps, 2);
  std::vector<uint32_t> cnt(BUBBLES_COUNTERS);
  sub.counters().download(cnt.data(), cnt.size() * sizeof(uint32_t));
  r.slip_capped = cnt[BUBBLES_COUNTER_SLIP];
  EXPECT_EQ(cnt[BUBBLES_COUNTER_NONFINITE], 0u);
  sub.apply_reactions(s, accel, dt_grid, 998.0f);
  s.submit();
  accel.download(r.accel);
  BubbleParticles q;
  b.download(q);
  std::vector<uint32_t> ids(b.count);
  if (b.count) sub.ids().download(ids.data(), ids.size() * sizeof(uint32_t));
  for (size_t k = 0; k < q.size(); ++k)
    r.bubble[ids[k]] = {q.x[k], q.y[k], q.z[k], q.vx[k], q.vy[k], q.vz[k], q.fx[k], q.fy[k], q.fz[k]};
  for (int a = 0; a < 3; ++a) {
    std::vector<double> f(size_t(g.face_res(a).volume()));
    sub.face_impulse(a).download(f.data(), f.size() * sizeof(double));
    r.faces.insert(r.faces.end(), f.begin(), f.end());
  }
  return r;
}

// Tolerances: the float kernels repeat the CPU's operations in its order (unfused), so
// differences come from division/sqrt rounding (lavapipe may use a reciprocal) amplified
// by the implicit solve: 1e-5 of the largest displacement / velocity / force per
// quantity; the popped set and the slip-cap count are exact; faces and accelerations are
// double sums of those float impulses in another order: 1e-5 of the largest, as they
// inherit the impulses' float differences (1e-6 holds for the pure gather, see
// sph_bubble_reaction_test.cpp).
void expect_same_step(const StepResult& dev, const StepResult& cpu, const BubbleParticles& p0) {
  EXPECT_EQ(dev.popped, cpu.popped);
  EXPECT_EQ(dev.slip_capped, cpu.slip_capped);
  ASSERT_EQ(dev.bubble.size(), cpu.bubble.size());
  double scale[3] = {0, 0, 0}, diff[3] = {0, 0, 0};
  for (const auto& [id, c] : cpu.bubble) {
    auto it = dev.bubble.find(id);
    ASSERT_TRUE(it != dev.bubble.end()) << "bubble " << id << " popped on the device only";
    const auto& d = it->second;
    const float x0[3] = {p0.x[id], p0.y[id], p0.z[id]};
    for (int q = 0; q < 9; ++q) {
      const int kind = q / 3;
      const double ref = kind == 0 ? double(c[size_t(q)]) - x0[q] : double(c[size_t(q)]);
      const double got = kind == 0 ? double(d[size_t(q)]) - x0[q] : double(d[size_t(q)]);
      scale[kind] = std::max(scale[kind], std::fabs(ref));
      diff[kind] = std::max(diff[kind], std::fabs(got - ref));
    }
  }
  EXPECT_LE(diff[0], 1e-5 * scale[0]) << "displacement";
  EXPECT_LE(diff[1], 1e-5 * scale[1]) << "velocity";
  EXPECT_LE(diff[2], 1e-5 * scale[2]) << "force F_nw";
  std::printf("[ measured ] popped %zu slip-capped %zu; rel diff displacement %.3g velocity %.3g force %.3g\n",
              cpu.popped, cpu.slip_capped, diff[0] / scale[0], diff[1] / scale[1], diff[2] / scale[2]);
  EXPECT_LE(testing::rel_max_diff(dev.faces, cpu.faces), 1e-5);
  std::vector<double> a, b;
  for (int c = 0; c < 3; ++c)
    for (size_t i = 0; i < cpu.accel[c].count(); ++i) a.push_back(dev.accel[c][i]), b.push_back(cpu.accel[c][i]);
  EXPECT_LE(testing::rel_max_diff(a, b), 1e-5);
  std::printf("[ measured ] rel diff face impulses %.3g accelerations %.3g\n",
              testing::rel_max_diff(dev.faces, cpu.faces), testing::rel_max_diff(a, b));
}

BubbleSystemSettings base_settings() {
  BubbleSystemSettings s;
  s.sph.pressure_on = false;
  s.sph.cohesion_on = false;
  s.sph.vorticity_on = false;
  s.min_substeps = 2;
  s.max_substeps = 2;
  s.seed = 42;
  return s;
}

void run_case(Context& ctx, const BubbleSystemSettings& set, bool device_pairs = false) {
  const GridDesc g = bubble_test_grid();
  const SolidBoundary solid = bubble_test_solid(g);
  const MacVelocity u = swirling_velocity(g);
  const Array3f phi = bubble_test_phi(g);
  const BubbleParticles p = random_bubbles(g, &solid, 2000, 17);
  const StepResult cpu = run_cpu(set, p, g, solid, u, phi, 0.01f);
  const StepResult dev = run_device(ctx, set, p, g, solid, u, phi, 0.01f, device_pairs);
  expect_same_step(dev, cpu, p);
}

TEST(SphBubbleSubstep, GridStepMatchesCpuWithFeedbackSelfInducedDisturbanceAndSlipCap) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  BubbleSystemSettings s = base_settings();
  s.preset.disturbance_on = true;
  s.preset.disturbance_accel = 0.5f;
  s.max_slip_speed = 0.3f;  // triggers for the fast random starts
  run_case(*ctx, s);
}

TEST(SphBubbleSubstep, GridStepMatchesCpuInTerminalModeInCleanWater) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  BubbleSystemSettings s = base_settings();
  s.preset = BubblePreset::physical(WaterKind::kClean);
  s.preset.buoyancy_mode = BuoyancyMode::kTerminal;
  s.self_induced_correction = false;
  run_case(*ctx, s);
}

TEST(SphBubbleSubstep, GridStepMatchesCpuOneWayWithConstantDrag) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  BubbleSystemSettings s = base_settings();
  s.water_feedback = false;
  s.preset.drag_law = DragLaw::kConstant;
  s.preset.drag_k = 2000.0f;
  run_case(*ctx, s);
}

// End to end with SPH-PAIR's device pair forces (pressure on, eq. 4): they agree with the
// CPU's to a few ulp per pair term (sph_pair.h), summed in another neighbour order, so
// the same 1e-5-of-max tolerances hold; the lone flags (integer counts) are exact.
TEST(SphBubbleSubstep, GridStepMatchesCpuWithDevicePressureForces) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  BubbleSystemSettings s = base_settings();
  s.sph.pressure_on = true;
  s.sph.pressure_k = 1.0f;
  s.preset.disturbance_on = true;
  run_case(*ctx, s, /*device_pairs=*/true);
}

}  // namespace
}  // namespace bubbles::gpu
