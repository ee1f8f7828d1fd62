// The memory estimate and the largest resolution the loader suggests.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include "sim/core/error.h"
#include "sim/scene/memory_estimate.h"
#include "sim/scene/scene_loader.h"

namespace bubbles {
namespace {

// The formula of memory_estimate.h written out by hand, as the oracle. `padded` is P, the
// padded cells of all multigrid levels (checked against hand-counted levels below).
uint64_t hand_estimate(int64_t nx, int64_t ny, int64_t nz, bool pls, int ppc, bool two_phase = false,
                       bool viscous = false, uint64_t padded = 0, bool surface_tension = false) {
  const uint64_t n = uint64_t(nx * ny * nz);
  const uint64_t grid = n * 25 * 4;
  const uint64_t mg = grid / 7;
  uint64_t particles = 0;
  if (pls) {
    const uint64_t band = std::min<uint64_t>(n, 6 * 2 * uint64_t(nx * ny + ny * nz + nz * nx));
    particles = 2 * uint64_t(ppc) * band * 32;
  }
  const uint64_t faces = uint64_t((nx + 1) * ny * nz + nx * (ny + 1) * nz + nx * ny * (nz + 1));
  const uint64_t edges = uint64_t(nx * (ny + 1) * (nz + 1) + (nx + 1) * ny * (nz + 1) + (nx + 1) * (ny + 1) * nz);
  uint64_t extra = 0;
  if (two_phase) extra += 3 * 4 * padded;                 // projection coefficients
  if (two_phase || viscous) extra += 4 * faces;           // face densities
  if (viscous) extra += 4 * (4 * faces + n + edges);      // CG scratch, cell + edge viscosity
  if (surface_tension) extra += 4 * n;                    // curvature per cell
  return grid + mg + particles + extra;
}

TEST(MemoryEstimate, MatchesTheStatedFormula) {
  SolverSettings s;
  s.pls_particles_per_cell = 16;
  for (const Vec3i r : {Vec3i(8, 8, 8), Vec3i(64, 32, 32), Vec3i(256, 128, 128), Vec3i(100, 50, 1)}) {
    s.particle_level_set = true;
    EXPECT_EQ(estimate_run_memory(r, s).total(), hand_estimate(r.x, r.y, r.z, true, 16));
    s.particle_level_set = false;
    EXPECT_EQ(estimate_run_memory(r, s).total(), hand_estimate(r.x, r.y, r.z, false, 16));
    EXPECT_EQ(estimate_run_memory(r, s).particles, 0u);
  }
}

TEST(MemoryEstimate, MultigridPaddedCellsMatchHandCountedLevels) {
  // 8^3 -> 4^3 (stop: no axis > 4): 10^3 + 6^3.
  EXPECT_EQ(multigrid_padded_cells(Vec3i(8, 8, 8)), 1000u + 216u);
  // 4^3 is already coarsest: one level.
  EXPECT_EQ(multigrid_padded_cells(Vec3i(4, 4, 4)), 216u);
  // Slab 100 x 50 x 1: 100x50 -> 50x25 -> 25x13 -> 13x7 -> 7x4 -> 4x2, z stays 1 (3 padded).
  EXPECT_EQ(multigrid_padded_cells(Vec3i(100, 50, 1)),
            3u * (102 * 52 + 52 * 27 + 27 * 15 + 15 * 9 + 9 * 6 + 6 * 4));
  // 9 x 5 x 3 -> 5 x 3 x 2 -> 3 x 2 x 1.
  EXPECT_EQ(multigrid_padded_cells(Vec3i(9, 5, 3)), 11u * 7 * 5 + 7u * 5 * 4 + 5u * 4 * 3);
}

TEST(MemoryEstimate, TwoPhaseViscosityAndSurfaceTensionAddTheirArrays) {
  struct Case {
    Vec3i res;
    uint64_t padded;  // hand-counted P (previous test's levels)
  };
  for (const Case c : {Case{Vec3i(8, 8, 8), 1216}, Case{Vec3i(100, 50, 1), 21978}, Case{Vec3i(9, 5, 3), 585}}) {
    ASSERT_EQ(multigrid_padded_cells(c.res), c.padded);
    for (int model = 0; model < 2; ++model)
      for (int visc = 0; visc < 2; ++visc)
        for (int sigma = 0; sigma < 2; ++sigma) {
          SolverSettings s;
          s.model = model ? FluidModel::TwoPhase : FluidModel::FreeSurface;
          s.viscosity = visc ? 1e-3f : 0.0f;
          s.surface_tension = sigma ? 0.0728f : 0.0f;
          const MemoryEstimate m = estimate_run_memory(c.res, s);
          EXPECT_EQ(m.total(), hand_estimate(c.res.x, c.res.y, c.res.z, true, s.pls_particles_per_cell, model == 1,
                                             visc == 1, c.padded, sigma == 1))
              << c.res.x << "x" << c.res.y << "x" << c.res.z << " model " << model << " visc " << visc << " sigma "
              << sigma;
          EXPECT_EQ(m.two_phase > 0, model == 1);
          EXPECT_EQ(m.viscosity > 0, visc == 1);
          EXPECT_EQ(m.curvature > 0, sigma == 1);
        }
  }
}

TEST(MemoryEstimate, ViscositySolveIsOnExactlyWhenAViscosityTheModelUsesIsPositive) {
  SolverSettings s;
  EXPECT_FALSE(viscosity_solve_on(s));  // defaults: inviscid
  s.air_viscosity = 1.8e-5f;
  EXPECT_FALSE(viscosity_solve_on(s));  // free surface ignores the air's viscosity
  s.model = FluidModel::TwoPhase;
  EXPECT_TRUE(viscosity_solve_on(s));
  s.air_viscosity = 0.0f;
  EXPECT_FALSE(viscosity_solve_on(s));
  s.viscosity = 1e-3f;
  EXPECT_TRUE(viscosity_solve_on(s));
  s.model = FluidModel::FreeSurface;
  EXPECT_TRUE(viscosity_solve_on(s));
}

TEST(MemoryEstimate, PhysicalMemoryIsPositive) { EXPECT_GT(physical_memory_bytes(), 0u); }

TEST(MemoryEstimate, LoaderSuggestsTheLargestCellsThatFitTheBudget) {
  // Domain 1 x 0.5 x 0.5 m: ny = nz = cells / 2, whole cells only for even cells.
  const uint64_t budget = 64ull << 20;  // 64 MiB
  SceneLoadOptions opt;
  opt.memory_budget_bytes = budget;
  // Brute-force oracle: the largest even cells whose hand estimate fits.
  int64_t best = 0;
  for (int64_t c = 4; c <= 400; c += 2)
    if (hand_estimate(c, c / 2, c / 2, true, 16) <= budget) best = c;
  ASSERT_GT(best, 4);
  ASSERT_LT(best, 400);
  const std::string water = "[[water]]\nshape = \"box\"\nmin = [0, 0, 0]\nmax = [0.5, 0.25, 0.5]\n";
  auto scene = [&](int64_t c) {
    return "[domain]\nmin = [0, 0, 0]\nmax = [1, 0.5, 0.5]\ncells = " + std::to_string(c) + "\n" + water;
  };
  EXPECT_NO_THROW(load_scene_text(scene(best), "m.toml", opt));
  try {
    load_scene_text(scene(400), "m.toml", opt);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "domain.cells");
    EXPECT_EQ(e.line(), 4);
    EXPECT_NE(e.allowed().find("domain.cells <= " + std::to_string(best) + " "), std::string::npos)
        << e.allowed() << " (oracle " << best << ")";
  }
}

TEST(MemoryEstimate, LoaderCountsTheTwoPhaseViscousArraysInItsLimit) {
  // Same domain and budget with the two-phase model and viscosity: the limit drops to the
  // largest even cells whose full hand estimate fits (P from the tested level count).
  const uint64_t budget = 64ull << 20;
  SceneLoadOptions opt;
  opt.memory_budget_bytes = budget;
  int64_t best = 0;
  for (int64_t c = 4; c <= 400; c += 2) {
    const Vec3i r(int(c), int(c / 2), int(c / 2));
    if (hand_estimate(c, c / 2, c / 2, true, 16, true, true, multigrid_padded_cells(r)) <= budget) best = c;
  }
  int64_t best_free_surface = 0;
  for (int64_t c = 4; c <= 400; c += 2)
    if (hand_estimate(c, c / 2, c / 2, true, 16) <= budget) best_free_surface = c;
  ASSERT_GT(best, 4);
  ASSERT_LT(best, best_free_surface);
  const std::string rest =
      "[[water]]\nshape = \"box\"\nmin = [0, 0, 0]\nmax = [0.5, 0.25, 0.5]\n"
      "[physics]\nmodel = \"two-phase\"\nviscosity = 1e-3\nair_viscosity = 1.8e-5\n";
  auto scene = [&](int64_t c) {
    return "[domain]\nmin = [0, 0, 0]\nmax = [1, 0.5, 0.5]\ncells = " + std::to_string(c) + "\n" + rest;
  };
  EXPECT_NO_THROW(load_scene_text(scene(best), "m.toml", opt));
  try {
    load_scene_text(scene(best_free_surface), "m.toml", opt);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "domain.cells");
    EXPECT_NE(e.allowed().find("domain.cells <= " + std::to_string(best) + " "), std::string::npos)
        << e.allowed() << " (oracle " << best << ")";
    EXPECT_NE(std::string(e.what()).find("two-phase coefficients"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("viscosity"), std::string::npos) << e.what();
  }
}

TEST(MemoryEstimate, TurningPlsOffRaisesTheLimit) {
  SolverSettings on, off;
  off.particle_level_set = false;
  const Vec3i r(128, 64, 64);
  EXPECT_GT(estimate_run_memory(r, on).total(), estimate_run_memory(r, off).total());
}

}  // namespace
}  // namespace bubbles
