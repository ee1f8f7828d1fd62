// DeviceBubbleSystem (the whole bubble phase on the device over many grid steps) against
// BubbleSystem::advance over 5 grid steps of the rising_bubbles_small physics: a
// 24x48x24 tank (dx = 1 cm) of calm water with a free surface at 0.42 m, an emitter at the
// bottom (2000 bubbles/s), 500 initial bubbles (some in air: they pop; some inside an
// obstacle or outside the domain: dropped / clamped), SPH pressure, cohesion and vorticity
// confinement, drag, lift, buoyancy, disturbance, water feedback and the self-induced
// correction, and a bubble cap low enough to refuse emitter bubbles.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "sim/core/rng.h"
#include "sim/sph/bubble_system.h"
#include "sim/vulkan/sph/sph_bubble_system.h"
#include "tests/vulkan/vulkan_test_context.h"

namespace bubbles::gpu {
namespace {

GridDesc tank_grid() {
  GridDesc g;
  g.res = {24, 48, 24};
  g.dx = 0.01f;
  g.origin = {0.0f, 0.0f, 0.0f};
  return g;
}

/// Obstacle block of cells [10,14) x [12,16) x [10,14) (above the emitter: bubbles hit it).
SolidBoundary tank_solid(const GridDesc& g) {
  SolidBoundary s;
  s.walls[3] = WallType::Open;  // open top (the scene default)
  s.solid.resize(g.res, 0);
  for (int k = 10; k < 14; ++k)
    for (int j = 12; j < 16; ++j)
      for (int i = 10; i < 14; ++i) s.solid(i, j, k) = 1;
  return s;
}

/// Water below y = 0.42 m.
Array3f tank_phi(const GridDesc& g) {
  Array3f phi(g.res, 0.0f);
  for (int k = 0; k < g.res.z; ++k)
    for (int j = 0; j < g.res.y; ++j)
      for (int i = 0; i < g.res.x; ++i) phi(i, j, k) = g.cell_center(i, j, k).y - 0.42f;
  return phi;
}

BubbleSystemSettings tank_settings() {
  BubbleSystemSettings s;
  s.seed = 7;
  s.max_bubbles = 520;  // 500 initial + the emitter's 20 per step: refusals once few have popped
  s.sph.pressure_on = true;
  s.sph.pressure_k = 0.1f;
  s.sph.cohesion_on = true;
  s.sph.cohesion_k = 1.0e-10f;
  s.sph.vorticity_on = true;
  s.sph.vorticity_eps = 5.0e-4f;
  s.preset.disturbance_on = true;
  s.preset.disturbance_accel = 1.0f;
  s.water_feedback = true;
  s.self_induced_correction = true;
  BubbleEmitter em;
  em.lo = {0.04f, 0.005f, 0.04f};
  em.hi = {0.20f, 0.02f, 0.20f};
  em.rate = 2000.0f;
  em.r_min = 0.003f;
  em.r_max = 0.008f;
  s.emitters.push_back(em);
  return s;
}

/// 500 bubbles, r in [3, 8] mm: most in the water, 40 in the air above it (they pop), a
/// few in the obstacle (dropped) and a few just outside the domain (clamped in).
void add_initial_bubbles(BubbleSystem& sys) {
  Pcg32 rng(11, 3);
  for (int n = 0; n < 500; ++n) {
    Vec3f x{rng.uniform(0.01f, 0.23f), rng.uniform(0.01f, 0.41f), rng.uniform(0.01f, 0.23f)};
    if (n < 40) x.y = rng.uniform(0.405f, 0.47f);
    if (n >= 40 && n < 45) x = {rng.uniform(0.105f, 0.135f), rng.uniform(0.125f, 0.155f), rng.uniform(0.105f, 0.135f)};
    if (n >= 45 && n < 50) x.x = rng.uniform(-0.01f, 0.0f);
    const float r = rng.uniform(0.003f, 0.008f);
    const Vec3f v{rng.uniform(-0.1f, 0.1f), rng.uniform(0.0f, 0.3f), rng.uniform(-0.1f, 0.1f)};
    ASSERT_TRUE(sys.add_bubble(x, v, r));
  }
}

std::map<uint32_t, Vec3f> by_id(const BubbleParticles& p, std::span<const uint32_t> ids) {
  std::map<uint32_t, Vec3f> m;
  for (size_t k = 0; k < p.size(); ++k) m[ids[k]] = p.position(k);
  return m;
}

// Tolerances: the device kernels repeat the CPU's float operations in its order, and the
// neighbour grid (hence storage and sum orders) is bit identical while positions agree;
// what differs is division / sqrt rounding and double sums in another order, amplified by
// the implicit solve and carried over 5 grid steps: positions within 1e-5 dx (the brief's
// bound), accelerations within 1e-5 of their largest magnitude; every count exact.
/// A swirl about the tank's vertical axis (1/s) plus a vertical wave: non-zero curl, so
/// lift (eq. 6) and vorticity confinement (eq. 7) act.
MacVelocity swirl(const GridDesc& g) {
  MacVelocity u(g);
  for (int a = 0; a < 3; ++a) {
    const Vec3i n = g.face_res(a);
    for (int k = 0; k < n.z; ++k)
      for (int j = 0; j < n.y; ++j)
        for (int i = 0; i < n.x; ++i) {
          const Vec3f p = g.face_center(a, i, j, k);
          float v = 0;
          if (a == 0) v = -1.0f * (p.z - 0.12f);
          if (a == 1) v = 0.05f * std::sin(6.2831853f * p.x / 0.24f);
          if (a == 2) v = 1.0f * (p.x - 0.12f);
          u[a](i, j, k) = v;
        }
  }
  return u;
}

void expect_five_steps_match(Context* ctx, const MacVelocity& u) {
  const GridDesc g = tank_grid();
  const SolidBoundary solid = tank_solid(g);
  const Array3f phi = tank_phi(g);
  const float dt_grid = 0.01f, rho = 998.0f;

  BubbleSystem cpu(tank_settings()), host(tank_settings());
  add_initial_bubbles(cpu);
  add_initial_bubbles(host);
  if (::testing::Test::HasFatalFailure()) return;
  DeviceBubbleSystem dev(*ctx, g, solid, host);
  DeviceMac du(*ctx, g), daccel(*ctx, g);
  du.upload(u);
  DeviceSolids dsolid(*ctx, g, solid);
  DeviceField dphi(*ctx, g.res);
  dphi.upload(phi);
  Stream s(*ctx);

  size_t total_popped = 0, total_refused = 0, total_removed = 0;
  for (int step = 0; step < 5; ++step) {
    MacVelocity a_cpu(g), a_dev(g);
    daccel.upload(a_dev);
    const BubbleStepStats sc = cpu.advance(g, solid, u, phi, dt_grid, a_cpu, rho);
    const BubbleStepStats sd = dev.advance(s, dsolid, du, dphi, dt_grid, daccel, rho);
    daccel.download(a_dev);
    EXPECT_EQ(sd.substeps, sc.substeps) << "step " << step;
    EXPECT_EQ(sd.emitted, sc.emitted) << "step " << step;
    EXPECT_EQ(sd.popped, sc.popped) << "step " << step;
    EXPECT_EQ(sd.bubbles, sc.bubbles) << "step " << step;
    EXPECT_EQ(sd.refused_cap, sc.refused_cap) << "step " << step;
    EXPECT_EQ(sd.refused_solid, sc.refused_solid) << "step " << step;
    EXPECT_EQ(sd.removed_in_solid, sc.removed_in_solid) << "step " << step;
    EXPECT_EQ(sd.slip_capped, sc.slip_capped) << "step " << step;
    EXPECT_EQ(sd.neighbor_capped, sc.neighbor_capped) << "step " << step;
    EXPECT_EQ(dev.size(), cpu.particles().size());
    total_popped += sc.popped;
    total_refused += sc.refused_cap;
    total_removed += sc.removed_in_solid;

    BubbleParticles p;
    std::vector<uint32_t> ids;
    dev.download(p, ids);
    const auto mc = by_id(cpu.particles(), cpu.ids()), md = by_id(p, ids);
    ASSERT_EQ(mc.size(), md.size());
    double dx_max = 0;
    for (const auto& [id, xc] : mc) {
      const auto it = md.find(id);
      ASSERT_TRUE(it != md.end()) << "bubble " << id << " missing on the device";
      for (int c = 0; c < 3; ++c) dx_max = std::max(dx_max, double(std::fabs(it->second[c] - xc[c])));
    }
    EXPECT_LE(dx_max, 1e-5 * g.dx) << "step " << step;
    double a_max = 0, a_diff = 0;
    for (int c = 0; c < 3; ++c)
      for (size_t i = 0; i < a_cpu[c].count(); ++i) {
        a_max = std::max(a_max, double(std::fabs(a_cpu[c][i])));
        a_diff = std::max(a_diff, double(std::fabs(a_dev[c][i] - a_cpu[c][i])));
      }
    EXPECT_GT(a_max, 0.0);
    EXPECT_LE(a_diff, 1e-5 * a_max) << "step " << step;
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(sd.impulse_to_grid[size_t(c)], sc.impulse_to_grid[size_t(c)],
                  1e-5 * std::max({std::fabs(sc.impulse_to_grid[0]), std::fabs(sc.impulse_to_grid[1]),
                                   std::fabs(sc.impulse_to_grid[2])}));
    std::printf("[ measured ] step %d: substeps %d emitted %zu popped %zu refused %zu live %zu; max |dx| %.3g dx, "
                "max |da| %.3g of max |a|\n",
                step, sc.substeps, sc.emitted, sc.popped, sc.refused_cap, sc.bubbles, dx_max / g.dx,
                a_max > 0 ? a_diff / a_max : 0.0);
  }
  // The scene exercises popping, cap refusals and the obstacle drop.
  EXPECT_GT(total_popped, 0u);
  EXPECT_GT(total_refused, 0u);
  EXPECT_GT(total_removed, 0u);
  EXPECT_DOUBLE_EQ(host.time(), cpu.time());
  EXPECT_EQ(host.substep_counter(), cpu.substep_counter());

  // download() hands the device bubbles to the host object (output, frames).
  dev.download(host);
  EXPECT_EQ(host.particles().size(), cpu.particles().size());
  EXPECT_EQ(by_id(host.particles(), host.ids()).size(), by_id(cpu.particles(), cpu.ids()).size());
}

TEST(SphBubbleSystem, FiveGridStepsInCalmWaterMatchCpuCountsPositionsAndReactions) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  expect_five_steps_match(ctx, MacVelocity(tank_grid()));
}

TEST(SphBubbleSystem, FiveGridStepsInSwirlingWaterMatchCpuWithLiftAndVorticityConfinement) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  expect_five_steps_match(ctx, swirl(tank_grid()));
}

// Escaped air particles (the particle level set's) enter as bubbles at rest on both sides
// with the same ids; water particles are ignored.
TEST(SphBubbleSystem, EscapedAirBecomesTheSameBubblesAsOnTheCpu) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  const GridDesc g = tank_grid();
  const SolidBoundary solid = tank_solid(g);
  const Array3f phi = tank_phi(g);
  const MacVelocity u(g);
  BubbleSystemSettings set = tank_settings();
  set.emitters.clear();
  BubbleSystem cpu(set), host(set);
  DeviceBubbleSystem dev(*ctx, g, solid, host);
  std::vector<EscapedParticle> esc;
  Pcg32 rng(5, 1);
  for (int n = 0; n < 64; ++n) {
    EscapedParticle e;
    e.position = {rng.uniform(0.02f, 0.22f), rng.uniform(0.05f, 0.35f), rng.uniform(0.02f, 0.22f)};
    e.radius = rng.uniform(0.003f, 0.006f);
    e.sign = n % 4 == 0 ? -1 : 1;
    esc.push_back(e);
  }
  EXPECT_EQ(dev.add_escaped(esc), cpu.add_escaped(esc));
  DeviceMac du(*ctx, g), daccel(*ctx, g);
  du.upload(u);
  DeviceSolids dsolid(*ctx, g, solid);
  DeviceField dphi(*ctx, g.res);
  dphi.upload(phi);
  Stream s(*ctx);
  MacVelocity a_cpu(g), a_dev(g);
  daccel.upload(a_dev);
  const BubbleStepStats sc = cpu.advance(g, solid, u, phi, 0.01f, a_cpu, 998.0f);
  const BubbleStepStats sd = dev.advance(s, dsolid, du, dphi, 0.01f, daccel, 998.0f);
  EXPECT_EQ(sd.bubbles, sc.bubbles);
  EXPECT_EQ(sd.removed_in_solid, sc.removed_in_solid);
  BubbleParticles p;
  std::vector<uint32_t> ids;
  dev.download(p, ids);
  const auto mc = by_id(cpu.particles(), cpu.ids()), md = by_id(p, ids);
  ASSERT_EQ(mc.size(), md.size());
  for (const auto& [id, xc] : mc) {
    ASSERT_TRUE(md.count(id)) << "bubble " << id;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(md.at(id)[c], xc[c], 1e-5 * g.dx);
  }
}

}  // namespace
}  // namespace bubbles::gpu
