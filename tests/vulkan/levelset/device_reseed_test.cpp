// DeviceParticleLevelSet::reseed against ParticleLevelSet::reseed (Enright et al. 2002
// reseeding): (a) a seeded sphere advected through a swirl and reseeded twice, (b) a
// plane with hand-made over-full, under-full, far and escaped particles, after the
// two-phase take_escaped(0). Oracle: the CPU reseed of the same particles. Particle counts
// per (cell, sign) bucket and the signs must be equal (integers); positions and radii
// equal within kTol (see there); on lavapipe (Mesa's CPU device, which rounds / and sqrt
// exactly as the host does) bit for bit. A repeated device run must give the same bits.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "sim/grid/advection.h"
#include "sim/levelset/level_set.h"
#include "sim/levelset/particle_level_set.h"
#include "sim/vulkan/device_grid.h"
#include "sim/vulkan/levelset/device_particle_level_set.h"
#include "tests/vulkan/levelset/levelset_test_support.h"
#include "tests/vulkan/vulkan_test_context.h"

namespace bubbles::gpu {
namespace {

using testing::expect_same_particles;
using testing::grid_of;
using testing::swirl;
using testing::ulps;

/// Tolerance on positions and radii, in cells. The attraction steps (at most 15) divide
/// by |grad phi| and take a square root; a GPU may round those within 2.5 ulps (Vulkan's
/// precision), which moves a point by a few ulps of its coordinate per step. 1e-5 dx is
/// ~100 ulps of the coordinates here (|x| < 1 m, dx >= 1/32 m): far above that drift, far
/// below anything the method resolves (r_min = 0.1 dx).
constexpr float kTol = 1e-5f;


/// The (cell, sign) bucket 2*cell + (s > 0) of particle q (ParticleLevelSet's key).
size_t bucket_of(const ParticleLevelSet& pls, size_t q) {
  const GridDesc& g = pls.grid();
  const Vec3f p = pls.position(q);
  int c[3];
  for (int a = 0; a < 3; ++a) c[a] = std::clamp(int(std::floor((p[a] - g.origin[a]) / g.dx)), 0, g.res[a] - 1);
  const size_t cell = size_t(c[0]) + size_t(g.res.x) * (size_t(c[1]) + size_t(g.res.y) * size_t(c[2]));
  return 2 * cell + (pls.sign()[q] > 0 ? 1 : 0);
}

/// Particles per (cell, sign) bucket.
std::vector<uint32_t> bucket_counts(const ParticleLevelSet& pls) {
  const Vec3i r = pls.grid().res;
  std::vector<uint32_t> n(2 * size_t(r.x) * size_t(r.y) * size_t(r.z), 0);
  for (size_t q = 0; q < pls.size(); ++q) ++n[bucket_of(pls, q)];
  return n;
}

/// Seeding buckets (as ParticleLevelSet::reseed decides them) with more / fewer than ppc
/// particles that reseed keeps (|s*phi| <= band + half a diagonal): what reseed trims and
/// tops up.
struct Fill {
  int over = 0, under = 0;
};
Fill bucket_fill(const ParticleLevelSet& pls, const Array3f& phi) {
  const GridDesc& g = pls.grid();
  int dims = 0;
  for (int a = 0; a < 3; ++a) dims += axis_active(g.res, a) ? 1 : 0;
  const float half_diag = 0.5f * g.dx * std::sqrt(float(dims));
  const float band = pls.params().band_cells * g.dx;
  std::vector<uint32_t> n(2 * phi.count(), 0);
  for (size_t q = 0; q < pls.size(); ++q)
    if (std::fabs(float(pls.sign()[q]) * sample_cell_fast(g, phi, pls.position(q))) <= band + half_diag)
      ++n[bucket_of(pls, q)];
  Fill f;
  for (size_t b = 0; b < n.size(); ++b) {
    const float sp = float(b & 1 ? 1 : -1) * phi[b / 2];
    if (!(sp > -half_diag && sp < band)) continue;
    if (n[b] > uint32_t(pls.particles_per_cell())) ++f.over;
    if (n[b] < uint32_t(pls.particles_per_cell())) ++f.under;
  }
  return f;
}

/// The device set `dev` against the CPU set `cpu`, index by index (both ordered by cell).
void expect_reseed_parity(const Context& ctx, const ParticleLevelSet& cpu, const ParticleLevelSet& dev) {
  ASSERT_EQ(dev.size(), cpu.size());
  EXPECT_EQ(bucket_counts(dev), bucket_counts(cpu));
  EXPECT_EQ(dev.sign(), cpu.sign());
  EXPECT_EQ(dev.state().generation, cpu.state().generation);
  const float tol = kTol * cpu.grid().dx;
  int64_t max_ulps = 0;
  size_t differing = 0;
  for (size_t q = 0; q < cpu.size(); ++q) {
    const float a[4] = {cpu.x()[q], cpu.y()[q], cpu.z()[q], cpu.radius()[q]};
    const float b[4] = {dev.x()[q], dev.y()[q], dev.z()[q], dev.radius()[q]};
    bool same = true;
    for (int c = 0; c < 4; ++c) {
      EXPECT_NEAR(b[c], a[c], tol) << "particle " << q << " component " << c;
      max_ulps = std::max(max_ulps, ulps(a[c], b[c]));
      same = same && a[c] == b[c];
    }
    differing += same ? 0 : 1;
  }
  std::printf("[ info ] %zu particles, %zu differ (max %lld ulps)\n", cpu.size(), differing, (long long)max_ulps);
  // lavapipe runs the shaders through LLVM on this CPU with exact / and sqrt: bitwise.
  if (ctx.info().kind == DeviceKind::Cpu) {
    EXPECT_EQ(differing, 0u);
  }
}

TEST(DeviceReseed, AdvectedSphereMatchesCpuReseedPerCellAndPerParticle) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  const GridDesc g = grid_of({32, 32, 32}, 1.0f / 32.0f);
  const Vec3f c = g.origin + Vec3f(0.5f, 0.45f, 0.5f);
  Array3f phi;
  level_set_from_sdf(g, phi, [&](Vec3f p) { return length(p - c) - 0.26f; });
  ParticleLevelSet cpu(g, 4, 42);
  cpu.seed(phi);
  const MacVelocity vel = swirl(g);
  DeviceMac dvel(*ctx, g);
  dvel.upload(vel);
  DeviceField dphi(*ctx, g.res);
  dphi.upload(phi);
  DeviceParticleLevelSet dev(*ctx, cpu);
  Stream s(*ctx);
  ParticleLevelSet back(g, 4, 0);

  // Two rounds of: advect a few steps (bitwise on both, tested elsewhere), then reseed
  // against the unadvected sphere, so that buckets are over-full, under-full and far.
  for (int round = 0; round < 2; ++round) {
    for (int step = 0; step < 4; ++step) {
      cpu.advect(vel, 0.03f);
      dev.advect(s, dvel, 0.03f);
    }
    s.submit();
    const Fill fill = bucket_fill(cpu, phi);
    EXPECT_GT(fill.over, 10);
    EXPECT_GT(fill.under, 10);
    const size_t before = cpu.size();
    cpu.reseed(phi);
    dev.reseed(s, dphi);
    EXPECT_EQ(dev.size(), uint32_t(cpu.size()));
    EXPECT_EQ(dev.generation(), cpu.state().generation);
    dev.download(back);
    std::printf("[ info ] round %d: %d over-full, %d under-full buckets; %zu -> %zu particles\n", round, fill.over,
                fill.under, before, cpu.size());
    expect_reseed_parity(*ctx, cpu, back);
  }
}

TEST(DeviceReseed, OverFullUnderFullFarAndEscapedParticlesMatchCpuAfterTwoPhaseTake) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  const GridDesc g = grid_of({16, 12, 10}, 0.05f);
  Array3f phi;
  level_set_from_sdf(g, phi, [&](Vec3f p) { return p.y - g.origin.y - 0.3f + 0.04f * std::sin(7.0f * p.x); });
  const int ppc = 3;
  ParticleLevelSet seeded(g, ppc, 5);
  seeded.seed(phi);
  ParticleLevelSet::State st = seeded.state();
  const float h = g.dx;
  // Every 5th bucket loses its particles (under-full); every 7th gets 3 copies of its
  // first particle pushed deeper (over-full; equal copies test the tie by index), plus
  // one escaped particle of its sign placed a cell across the interface (kept by the
  // trim, taken by take_escaped(0) only when escaped by more than 1.5 r); plus far
  // particles 6 cells deep (removed).
  ParticleLevelSet::State mod = st;
  mod.x.clear(), mod.y.clear(), mod.z.clear(), mod.radius.clear(), mod.sign.clear();
  auto push = [&](Vec3f p, float r, int8_t s) {
    mod.x.push_back(p.x), mod.y.push_back(p.y), mod.z.push_back(p.z), mod.radius.push_back(r), mod.sign.push_back(s);
  };
  std::vector<size_t> first_of(2 * phi.count(), SIZE_MAX);
  for (size_t q = 0; q < seeded.size(); ++q) {
    const size_t b = bucket_of(seeded, q);
    if (b % 5 == 0) continue;
    push(seeded.position(q), st.radius[q], st.sign[q]);
    if (first_of[b] == SIZE_MAX) first_of[b] = q;
  }
  int over = 0;
  for (size_t b = 0; b < first_of.size(); b += 7) {
    const size_t q = first_of[b];
    if (q == SIZE_MAX) continue;
    ++over;
    const int8_t s = st.sign[q];
    const Vec3f p = seeded.position(q);
    // Deeper along y (water below, air above), a fraction of a cell, inside the cell.
    const float cell_lo = g.origin.y + std::floor((p.y - g.origin.y) / h) * h;
    const Vec3f deeper(p.x, s > 0 ? std::min(p.y + 0.3f * h, cell_lo + 0.99f * h) : std::max(p.y - 0.3f * h, cell_lo + 0.01f * h), p.z);
    for (int k = 0; k < 3; ++k) push(deeper, st.radius[q], s);
    // Escaped: same cell column, on the other side of the interface.
    push(Vec3f(p.x, p.y - float(s) * 1.2f * h, p.z), 0.1f * h, s);
  }
  for (int i = 0; i < g.res.x; i += 3) {
    push(g.cell_center(i, 0, 4), 0.2f * h, -1);        // deep water, water particle
    push(g.cell_center(i, g.res.y - 1, 5), 0.2f * h, +1);  // high air, air particle
  }
  ParticleLevelSet cpu(g, ppc, 5);
  cpu.restore(mod);
  EXPECT_GT(over, 10);
  const Fill fill = bucket_fill(cpu, phi);
  EXPECT_GT(fill.over, 10);
  EXPECT_GT(fill.under, 10);

  DeviceField dphi(*ctx, g.res);
  dphi.upload(phi);
  ParticleLevelSet back(g, ppc, 0);
  std::vector<ParticleLevelSet> runs;
  for (int run = 0; run < 2; ++run) {
    ParticleLevelSet host(g, ppc, 5);
    host.restore(mod);
    DeviceParticleLevelSet dev(*ctx, host);
    Stream s(*ctx);
    // Simulation::phase_reseed, two-phase: escaped particles leave the set first.
    const std::vector<EscapedParticle> e_dev = dev.take_escaped(s, dphi, 0);
    dev.reseed(s, dphi);
    dev.download(back);
    runs.push_back(back);
    if (run == 0) {
      const std::vector<EscapedParticle> e_cpu = cpu.take_escaped(phi, 0);
      ASSERT_EQ(e_dev.size(), e_cpu.size());
      EXPECT_GT(e_cpu.size(), 0u);
      for (size_t q = 0; q < e_cpu.size(); ++q) {
        EXPECT_TRUE(e_dev[q].position == e_cpu[q].position) << q;
        EXPECT_EQ(e_dev[q].sign, e_cpu[q].sign) << q;
      }
      const size_t before = cpu.size();
      cpu.reseed(phi);
      std::printf("[ info ] %zu escaped taken; %d over-full, %d under-full buckets; %zu -> %zu particles\n",
                  e_cpu.size(), fill.over, fill.under, before, cpu.size());
    }
    expect_reseed_parity(*ctx, cpu, back);
  }
  // Same input, same device: the same bits (integer atomics only; sorts are stable).
  expect_same_particles(runs[0], runs[1]);
}

TEST(DeviceReseed, EmptySetIsSeededLikeCpu) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  // No particles at all (every seeding bucket tops up from zero): the device grows its
  // buffers and gives the CPU's particles. 2-D slab (z inactive): inactive axes stay at
  // the cell centre.
  const GridDesc g = grid_of({20, 16, 1}, 0.05f);
  Array3f phi;
  level_set_from_sdf(g, phi, [&](Vec3f p) { return length(Vec3f(p.x, p.y, 0.0f) - Vec3f(0.4f, 0.45f, 0.0f)) - 0.25f; });
  ParticleLevelSet cpu(g, 5, 11);
  DeviceParticleLevelSet dev(*ctx, cpu);
  ASSERT_EQ(dev.size(), 0u);
  DeviceField dphi(*ctx, g.res);
  dphi.upload(phi);
  Stream s(*ctx);
  cpu.reseed(phi);
  dev.reseed(s, dphi);
  ASSERT_GT(cpu.size(), 500u);
  ParticleLevelSet back(g, 5, 0);
  dev.download(back);
  expect_reseed_parity(*ctx, cpu, back);
}

}  // namespace
}  // namespace bubbles::gpu
