// Parity of the device multigrid (DeviceMultigrid) with MultigridPreconditioner: from the
// same fine level (the device projection's classification of a half-full tank with an
// obstacle, copied into the CPU preconditioner) the coarse types, diagonals and folds
// agree exactly, and each V-cycle stage (smoother colour passes, residual, restriction,
// prolongation, coarsest solve) and a whole V-cycle agree to float rounding.
#include <gtest/gtest.h>

#include <cstdio>

#include "sim/grid/multigrid.h"
#include "tests/vulkan/pressure/pressure_test_util.h"
#include "tests/vulkan/vulkan_test_context.h"

namespace bubbles::gpu {
namespace {

using testing::padded_diff;
using testing::random_on_fluid;

/// A device projection run on the tank (fills the device fine level) and a CPU
/// preconditioner built from the same fine type and diagonal.
struct Fixture {
  SloshTank tank;
  std::unique_ptr<DeviceProjection> dp;
  MultigridPreconditioner cpu;
  Fixture(Context& ctx, Vec3i res) : tank(make_slosh_tank(res, true, true)) {
    dp = std::make_unique<DeviceProjection>(ctx, tank.g);
    testing::DeviceTank dt(ctx, tank);
    Stream s(ctx);
    dp->project(s, dt.solids, dt.phi, 0.01f, dt.u, ProjectionSettings{});
    s.submit();
    std::array<bool, 6> open{};
    for (int w = 0; w < 6; ++w) open[size_t(w)] = tank.solids.walls[size_t(w)] == WallType::Open;
    cpu.resize(res, open);
    DeviceLevel& F = dp->multigrid().level(0);
    const std::vector<uint32_t> type = F.type.read<uint32_t>();
    const std::vector<float> diag = F.diag.read<float>();
    PoissonLevel& C = cpu.fine();
    for (size_t c = 0; c < type.size(); ++c) C.type[c] = uint8_t(type[c]);
    C.diag = diag;
    cpu.build();
  }
  DeviceMultigrid& mg() { return dp->multigrid(); }
};

Vec3i kRes{32, 32, 32};

TEST(DeviceMultigrid, CoarseTypesDiagonalsAndFoldsEqualTheCpuHierarchyExactly) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  Fixture f(*ctx, kRes);
  ASSERT_EQ(f.mg().level_count(), f.cpu.level_count());
  for (int l = 0; l < f.cpu.level_count(); ++l) {
    const PoissonLevel& C = f.cpu.level(l);
    const DeviceLevel& D = f.mg().level(l);
    const std::vector<uint32_t> type = D.type.read<uint32_t>();
    const std::vector<float> diag = D.diag.read<float>();
    for (size_t c = 0; c < type.size(); ++c) {
      ASSERT_EQ(type[c], uint32_t(C.type[c])) << "level " << l << " element " << c;
      ASSERT_EQ(diag[c], C.diag[c]) << "level " << l << " element " << c;
    }
    if (l + 1 < f.cpu.level_count()) {
      const std::vector<float> fold = D.fold.read<float>();
      const PaddedLayout& lay = C.layout;
      // Exact: sums of products of 3/4, 1/4 and 1 (all exact in float) in the same order.
      EXPECT_EQ(padded_diff(lay, fold, C.fold).max_abs, 0.0) << "level " << l;
    }
  }
}

TEST(DeviceMultigrid, SmootherPassesMatchCpuGaussSeidelOnEveryLevel) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  Fixture f(*ctx, kRes);
  Stream s(*ctx);
  for (int l = 0; l + 1 < f.cpu.level_count(); ++l) {
    PoissonLevel& C = f.cpu.level_mut(l);
    DeviceLevel& D = f.mg().level(l);
    C.b = random_on_fluid(C.diag, 11 + uint64_t(l));
    D.b.upload(C.b.data(), C.b.size() * 4);
    // First red pass from zero, then black, red, black: each compared.
    const int colours[4] = {2, 1, 0, 1};
    for (int colour : colours) {
      f.cpu.stage_smooth(l, colour);
      f.mg().smooth(s, l, colour);
      s.submit();
      const std::vector<float> x = D.x.read<float>();
      const testing::Diff d = padded_diff(C.layout, x, C.x);
      // Same float operations in the same order (precise, no FMA): equal but for the
      // division, which Vulkan allows 2.5 ulp (lavapipe rounds it exactly: 0 measured);
      // 4 passes of that stay below 8 ulp of the largest value.
      EXPECT_LE(d.max_abs, 1e-6 * d.ref_max) << "level " << l << " colour " << colour;
    }
  }
}

TEST(DeviceMultigrid, ResidualRestrictionAndProlongationMatchCpu) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  Fixture f(*ctx, kRes);
  Stream s(*ctx);
  for (int l = 0; l + 1 < f.cpu.level_count(); ++l) {
    PoissonLevel& C = f.cpu.level_mut(l);
    PoissonLevel& Cc = f.cpu.level_mut(l + 1);
    DeviceLevel& D = f.mg().level(l);
    DeviceLevel& Dc = f.mg().level(l + 1);
    // Residual (A x) of random x, b on fluid cells.
    C.x = random_on_fluid(C.diag, 21 + uint64_t(l));
    C.b = random_on_fluid(C.diag, 31 + uint64_t(l));
    D.x.upload(C.x.data(), C.x.size() * 4);
    D.b.upload(C.b.data(), C.b.size() * 4);
    f.cpu.stage_residual(l);
    f.mg().residual(s, l);
    s.submit();
    const testing::Diff dr = padded_diff(C.layout, D.res.read<float>(), C.res);
    EXPECT_EQ(dr.max_abs, 0.0) << "residual, level " << l;  // adds and multiplies only, same order
    // Restriction of that residual.
    f.cpu.stage_restrict(l);
    f.mg().restrict_residual(s, l);
    s.submit();
    const testing::Diff db = padded_diff(Cc.layout, Dc.b.read<float>(), Cc.b);
    EXPECT_EQ(db.max_abs, 0.0) << "restriction, level " << l;
    // Prolongation of a random coarse x onto the fine x.
    Cc.x = random_on_fluid(Cc.diag, 41 + uint64_t(l));
    Dc.x.upload(Cc.x.data(), Cc.x.size() * 4);
    f.cpu.stage_prolong(l);
    f.mg().prolong_add(s, l);
    s.submit();
    const testing::Diff dp = padded_diff(C.layout, D.x.read<float>(), C.x);
    EXPECT_EQ(dp.max_abs, 0.0) << "prolongation, level " << l;
  }
}

TEST(DeviceMultigrid, CoarsestSolveAndWholeVCycleMatchCpu) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  Fixture f(*ctx, kRes);
  Stream s(*ctx);
  const int last = f.cpu.level_count() - 1;
  PoissonLevel& Cl = f.cpu.level_mut(last);
  DeviceLevel& Dl = f.mg().level(last);
  Cl.b = random_on_fluid(Cl.diag, 51);
  Dl.b.upload(Cl.b.data(), Cl.b.size() * 4);
  f.cpu.stage_solve_coarsest();
  f.mg().solve_coarsest(s);
  s.submit();
  const testing::Diff dc = padded_diff(Cl.layout, Dl.x.read<float>(), Cl.x);
  // Explicit inverse vs two triangular solves, both in double (differences ~1e-15),
  // then rounded to float: at most one float rounding flips, 2^-23 of the value.
  EXPECT_LE(dc.max_abs, 1.2e-7 * dc.ref_max);
  EXPECT_GT(dc.ref_max, 0.0);
  // Whole V-cycle from a random right side.
  const std::vector<float> r = random_on_fluid(f.cpu.fine().diag, 61);
  const float* z = f.cpu.apply(r.data());
  f.mg().level(0).b.upload(r.data(), r.size() * 4);
  f.mg().apply(s);
  s.submit();
  const PaddedLayout& lay = f.cpu.fine().layout;
  const std::vector<float> zd = f.mg().level(0).x.read<float>();
  const testing::Diff dv = padded_diff(lay, zd, std::vector<float>(z, z + lay.count));
  // Differences start at the coarsest solve's last-bit roundings and are propagated
  // (not amplified: the cycle is a contraction-like smoother) by ~30 passes.
  std::printf("  coarsest solve max diff %.3g of %.3g; V-cycle max diff %.3g of %.3g\n", dc.max_abs, dc.ref_max,
              dv.max_abs, dv.ref_max);
  EXPECT_LE(dv.max_abs, 1e-5 * dv.ref_max);
  EXPECT_GT(dv.ref_max, 0.0);
}

TEST(DeviceProjection, MatrixProductMatchesCpuPoissonOperator) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  Fixture f(*ctx, kRes);
  const PoissonLevel& F = f.cpu.fine();
  const PaddedLayout& l = F.layout;
  Pcg32 rng(71);
  std::vector<double> p(size_t(l.count), 0.0), q(size_t(l.count), 0.0);
  for (size_t c = 0; c < p.size(); ++c) {
    const double v = rng.uniform(-1.0f, 1.0f);
    if (F.diag[c] != 0.0f) p[c] = v;
  }
  // The CG product of PressureProjection::project (free surface), in double.
  for (int k = 0; k < l.res.z; ++k)
    for (int j = 0; j < l.res.y; ++j)
      for (int i = 0; i < l.res.x; ++i) {
        const int64_t c = l.index(i, j, k);
        const double s6 = p[size_t(c - 1)] + p[size_t(c + 1)] + p[size_t(c - l.sy)] + p[size_t(c + l.sy)] +
                          p[size_t(c - l.sz)] + p[size_t(c + l.sz)];
        q[size_t(c)] = F.diag[size_t(c)] != 0.0f ? double(F.diag[size_t(c)]) * p[size_t(c)] - s6 : 0.0;
      }
  Buffer pd = Buffer::from<double>(*ctx, p), qd(*ctx, p.size() * 8);
  Stream s(*ctx);
  f.dp->apply_matrix(s, pd, qd);
  s.submit();
  EXPECT_EQ(padded_diff(l, qd.read<double>(), q).max_abs, 0.0);  // same double operations
}

}  // namespace
}  // namespace bubbles::gpu
