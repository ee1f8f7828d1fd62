// Valid scenes: every value read back as written, defaults equal to the structs',
// derived grid sizes, slab handling, walls, hashing.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include "sim/core/error.h"
#include "sim/scene/scene_loader.h"
#include "sim/scene/spelling.h"

namespace bubbles {
namespace {

const std::string kMinimal =
    "[domain]\n"
    "min = [0, 0, 0]\n"
    "max = [1, 0.5, 0.5]\n"
    "cells = 20\n"
    "[[water]]\n"
    "shape = \"box\"\n"
    "min = [0, 0, 0]\n"
    "max = [0.5, 0.25, 0.5]\n";

void expect_vec(const Vec3f& got, const Vec3f& want, float tol = 0.0f) {
  EXPECT_NEAR(got.x, want.x, tol);
  EXPECT_NEAR(got.y, want.y, tol);
  EXPECT_NEAR(got.z, want.z, tol);
}

TEST(SceneValues, AbsentKeysTakeTheStructDefaults) {
  const Scene s = load_scene_text(kMinimal, "some/dir/tank.toml");
  const Scene d{};
  const SolverSettings ds{};
  const OutputSettings dout{};
  EXPECT_EQ(s.name, "tank");  // file stem
  EXPECT_EQ(s.source_file, "some/dir/tank.toml");
  EXPECT_EQ(s.seed, d.seed);
  expect_vec(s.gravity, d.gravity);
  EXPECT_EQ(s.solver.cfl, ds.cfl);
  EXPECT_EQ(s.solver.max_dt, ds.max_dt);
  EXPECT_EQ(s.solver.advection, ds.advection);
  EXPECT_EQ(s.solver.density, ds.density);
  EXPECT_EQ(s.solver.model, FluidModel::FreeSurface);
  EXPECT_EQ(s.solver.model, ds.model);
  EXPECT_EQ(s.solver.air_density, ds.air_density);
  EXPECT_EQ(s.solver.viscosity, ds.viscosity);
  EXPECT_EQ(s.solver.air_viscosity, ds.air_viscosity);
  EXPECT_EQ(s.solver.surface_tension, ds.surface_tension);
  EXPECT_EQ(s.solver.pressure_tolerance, ds.pressure_tolerance);
  EXPECT_EQ(s.solver.pressure_max_iterations, ds.pressure_max_iterations);
  EXPECT_EQ(s.solver.particle_level_set, ds.particle_level_set);
  EXPECT_EQ(s.solver.pls_particles_per_cell, ds.pls_particles_per_cell);
  EXPECT_EQ(s.solver.reinit_every, ds.reinit_every);
  EXPECT_EQ(s.solver.extrapolation_layers, ds.extrapolation_layers);
  EXPECT_EQ(s.output.frames, dout.frames);
  EXPECT_EQ(s.output.fps, dout.fps);
  EXPECT_EQ(s.output.write_vdb, dout.write_vdb);
  // Walls: closed except the top (y_max).
  for (int w = 0; w < 6; ++w)
    EXPECT_EQ(s.domain.walls[size_t(w)], w == wall_index(1, 1) ? WallType::Open : WallType::Closed) << w;
  EXPECT_TRUE(s.sources.empty());
  EXPECT_TRUE(s.obstacles.empty());
  EXPECT_TRUE(s.air.empty());
}

TEST(SceneValues, TwoPhasePhysicsIsReadBack) {
  const Scene s = load_scene_text(kMinimal +
                                      "[physics]\nmodel = \"two-phase\"\ndensity = 998.2\nair_density = 1.204\n"
                                      "viscosity = 1.002e-3\nair_viscosity = 1.81e-5\nsurface_tension = 0.0728\n",
                                  "x.toml");
  EXPECT_EQ(s.solver.model, FluidModel::TwoPhase);
  EXPECT_FLOAT_EQ(s.solver.density, 998.2f);
  EXPECT_FLOAT_EQ(s.solver.air_density, 1.204f);
  EXPECT_FLOAT_EQ(s.solver.viscosity, 1.002e-3f);
  EXPECT_FLOAT_EQ(s.solver.air_viscosity, 1.81e-5f);
  EXPECT_FLOAT_EQ(s.solver.surface_tension, 0.0728f);
}

TEST(SceneValues, FreeSurfaceTakesViscosityAndSurfaceTensionAndIgnoresAirDensity) {
  // air_density is used only by the two-phase model, so it is not checked against density here.
  const Scene s = load_scene_text(kMinimal + "[physics]\ndensity = 1\nair_density = 5\nviscosity = 0.5\n"
                                             "surface_tension = 0.03\n",
                                  "x.toml");
  EXPECT_EQ(s.solver.model, FluidModel::FreeSurface);
  EXPECT_FLOAT_EQ(s.solver.density, 1.0f);
  EXPECT_FLOAT_EQ(s.solver.air_density, 5.0f);
  EXPECT_FLOAT_EQ(s.solver.viscosity, 0.5f);
  EXPECT_FLOAT_EQ(s.solver.surface_tension, 0.03f);
}

TEST(SceneValues, TwoPhaseAcceptsAirJustLighterThanWater) {
  // The check is strict "<" on the floats: 1.9 < 2 passes, 2 < 2 does not (scene_errors_test).
  const Scene s = load_scene_text(kMinimal + "[physics]\nmodel = \"two-phase\"\ndensity = 2\nair_density = 1.9\n",
                                  "x.toml");
  EXPECT_FLOAT_EQ(s.solver.air_density, 1.9f);
  EXPECT_THROW(load_scene_text(kMinimal + "[physics]\nmodel = \"two-phase\"\ndensity = 2\nair_density = 2\n", "x.toml"),
               InputError);
}

TEST(SceneValues, AirShapesAreReadBackInFileOrder) {
  const Scene s = load_scene_text(kMinimal +
                                      "[[air]]\nshape = \"sphere\"\ncenter = [0.25, 0.1, 0.25]\nradius = 0.05\n"
                                      "[[air]]\nshape = \"box\"\nmin = [0.1, 0.02, 0.1]\nmax = [0.2, 0.05, 0.3]\n"
                                      "[[air]]\nshape = \"capsule\"\na = [0.3, 0.1, 0.1]\nb = [0.4, 0.15, 0.4]\n"
                                      "radius = 0.02\n",
                                  "x.toml");
  ASSERT_EQ(s.air.size(), 3u);
  EXPECT_EQ(s.air[0].kind, Shape::Kind::Sphere);
  expect_vec(s.air[0].a, Vec3f(0.25f, 0.1f, 0.25f));
  EXPECT_FLOAT_EQ(s.air[0].radius, 0.05f);
  EXPECT_EQ(s.air[1].kind, Shape::Kind::Box);
  expect_vec(s.air[1].a, Vec3f(0.1f, 0.02f, 0.1f));
  expect_vec(s.air[1].b, Vec3f(0.2f, 0.05f, 0.3f));
  EXPECT_EQ(s.air[2].kind, Shape::Kind::Capsule);
  expect_vec(s.air[2].a, Vec3f(0.3f, 0.1f, 0.1f));
  expect_vec(s.air[2].b, Vec3f(0.4f, 0.15f, 0.4f));
  EXPECT_FLOAT_EQ(s.air[2].radius, 0.02f);
  // The air pockets are kept apart from the water and from the obstacles.
  EXPECT_EQ(s.water.size(), 1u);
  EXPECT_TRUE(s.obstacles.empty());
}

TEST(SceneAir, InitialLevelSetCutsTheAirOutOfTheWater) {
  // Water box y < 0.36 over the whole x, z range, air sphere r = 0.06 at (0.16, 0.12, 0.16):
  // max(phi_water, -phi_air) against distances worked out by hand.
  const std::vector<Shape> water{Shape::box(Vec3f(0, 0, 0), Vec3f(0.32f, 0.36f, 0.32f))};
  const std::vector<Shape> air{Shape::sphere(Vec3f(0.16f, 0.12f, 0.16f), 0.06f)};
  const float tol = 1e-6f;
  // Bubble centre: 0.06 m inside the air (positive, gas side).
  EXPECT_NEAR(initial_water_sdf(water, air, Vec3f(0.16f, 0.12f, 0.16f)), 0.06f, tol);
  // Between the bubble's top (y = 0.18) and the surface (y = 0.36): water, distance to the
  // nearer of the two, 0.02 m to the bubble at y = 0.20.
  EXPECT_NEAR(initial_water_sdf(water, air, Vec3f(0.16f, 0.20f, 0.16f)), -0.02f, tol);
  // Just under the surface, far from the bubble: the water's own distance, 0.01 m.
  EXPECT_NEAR(initial_water_sdf(water, air, Vec3f(0.16f, 0.35f, 0.16f)), -0.01f, tol);
  // Above the surface: air, 0.04 m above it.
  EXPECT_NEAR(initial_water_sdf(water, air, Vec3f(0.16f, 0.40f, 0.16f)), 0.04f, tol);
  // On the bubble's surface: 0.
  EXPECT_NEAR(initial_water_sdf(water, air, Vec3f(0.22f, 0.12f, 0.16f)), 0.0f, tol);
  // No air: the water union itself.
  EXPECT_EQ(initial_water_sdf(water, {}, Vec3f(0.16f, 0.12f, 0.16f)), union_sdf(water, Vec3f(0.16f, 0.12f, 0.16f)));
}

TEST(SceneValues, AirSphereCentredOutsideButReachingInIsAccepted) {
  // A sphere centred outside but reaching 1 cm into the box overlaps it.
  const Scene s =
      load_scene_text(kMinimal + "[[air]]\nshape = \"sphere\"\ncenter = [0.5, 0.25, -0.04]\nradius = 0.05\n", "x.toml");
  ASSERT_EQ(s.air.size(), 1u);
}

TEST(SceneValues, EveryWrittenValueIsReadBack) {
  const std::string text =
      "[scene]\nname = \"custom\"\nseed = 12345\n"
      "[domain]\nmin = [-1, -0.5, 2]\nmax = [1, 0.5, 3]\ncells = 40\nslab = false\n"
      "walls = { x_min = \"open\", x_max = \"open\", y_min = \"open\", y_max = \"closed\", z_min = \"open\", "
      "z_max = \"open\" }\n"
      "[physics]\ngravity = [1.5, -3, 0.25]\ndensity = 998.2\n"
      "[solver]\ncfl = 2.5\nmax_dt = 0.005\nadvection = \"semi-lagrangian\"\npressure_tolerance = 1e-7\n"
      "pressure_max_iterations = 321\nparticle_level_set = false\npls_particles_per_cell = 8\n"
      "reinit_every = 3\nextrapolation_layers = 6\n"
      "[output]\nframes = 7\nfps = 30\nwrite_vdb = false\n"
      "[[water]]\nshape = \"sphere\"\ncenter = [0, 0, 2.5]\nradius = 0.2\n"
      "[[water]]\nshape = \"capsule\"\na = [-0.5, 0, 2.5]\nb = [0.5, 0, 2.5]\nradius = 0.1\n"
      "[[source]]\nshape = \"box\"\nmin = [-0.9, 0.3, 2.4]\nmax = [-0.8, 0.4, 2.6]\nvelocity = [2, -1, 0.5]\n"
      "start = 0.5\nend = 2.5\n"
      "[[source]]\nshape = \"sphere\"\ncenter = [0.9, 0.4, 2.5]\nradius = 0.05\n"
      "[[obstacle]]\nshape = \"box\"\nmin = [0.2, -0.5, 2.2]\nmax = [0.4, -0.3, 2.8]\n";
  const Scene s = load_scene_text(text, "x.toml");
  EXPECT_EQ(s.name, "custom");
  EXPECT_EQ(s.seed, 12345u);
  // dx = 2 / 40 = 0.05 m; 1 m / 0.05 = 20 cells in y and z.
  EXPECT_EQ(s.domain.res, Vec3i(40, 20, 20));
  EXPECT_FLOAT_EQ(s.domain.dx, 0.05f);
  expect_vec(s.domain.min, Vec3f(-1, -0.5f, 2));
  expect_vec(s.domain.max, Vec3f(1, 0.5f, 3), 1e-6f);
  EXPECT_FALSE(s.domain.slab());
  for (int w = 0; w < 6; ++w)
    EXPECT_EQ(s.domain.walls[size_t(w)], w == wall_index(1, 1) ? WallType::Closed : WallType::Open) << w;
  expect_vec(s.gravity, Vec3f(1.5f, -3, 0.25f));
  EXPECT_FLOAT_EQ(s.solver.density, 998.2f);
  EXPECT_FLOAT_EQ(s.solver.cfl, 2.5f);
  EXPECT_FLOAT_EQ(s.solver.max_dt, 0.005f);
  EXPECT_EQ(s.solver.advection, AdvectionScheme::SemiLagrangian);
  EXPECT_FLOAT_EQ(s.solver.pressure_tolerance, 1e-7f);
  EXPECT_EQ(s.solver.pressure_max_iterations, 321);
  EXPECT_FALSE(s.solver.particle_level_set);
  EXPECT_EQ(s.solver.pls_particles_per_cell, 8);
  EXPECT_EQ(s.solver.reinit_every, 3);
  EXPECT_EQ(s.solver.extrapolation_layers, 6);
  EXPECT_EQ(s.output.frames, 7);
  EXPECT_FLOAT_EQ(s.output.fps, 30.0f);  // an integer is accepted for a float key
  EXPECT_FALSE(s.output.write_vdb);

  ASSERT_EQ(s.water.size(), 2u);
  EXPECT_EQ(s.water[0].kind, Shape::Kind::Sphere);
  expect_vec(s.water[0].a, Vec3f(0, 0, 2.5f));
  EXPECT_FLOAT_EQ(s.water[0].radius, 0.2f);
  EXPECT_EQ(s.water[1].kind, Shape::Kind::Capsule);
  expect_vec(s.water[1].a, Vec3f(-0.5f, 0, 2.5f));
  expect_vec(s.water[1].b, Vec3f(0.5f, 0, 2.5f));
  EXPECT_FLOAT_EQ(s.water[1].radius, 0.1f);

  ASSERT_EQ(s.sources.size(), 2u);
  EXPECT_EQ(s.sources[0].region.kind, Shape::Kind::Box);
  expect_vec(s.sources[0].region.a, Vec3f(-0.9f, 0.3f, 2.4f));
  expect_vec(s.sources[0].region.b, Vec3f(-0.8f, 0.4f, 2.6f));
  expect_vec(s.sources[0].velocity, Vec3f(2, -1, 0.5f));
  EXPECT_FLOAT_EQ(s.sources[0].start, 0.5f);
  EXPECT_FLOAT_EQ(s.sources[0].end, 2.5f);
  // Omitted: velocity 0, start 0, end never.
  expect_vec(s.sources[1].velocity, Vec3f(0, 0, 0));
  EXPECT_EQ(s.sources[1].start, 0.0f);
  EXPECT_TRUE(std::isinf(s.sources[1].end));

  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_EQ(s.obstacles[0].kind, Shape::Kind::Box);
  expect_vec(s.obstacles[0].b, Vec3f(0.4f, -0.3f, 2.8f));
}

TEST(SceneValues, SourceEndMayBeInfinity) {
  const Scene s = load_scene_text(kMinimal + "[[source]]\nshape = \"sphere\"\ncenter = [0.5, 0.4, 0.25]\n"
                                             "radius = 0.05\nend = inf\n",
                                  "x.toml");
  ASSERT_EQ(s.sources.size(), 1u);
  EXPECT_TRUE(std::isinf(s.sources[0].end));
}

TEST(SceneValues, OnlyASourceIsEnoughWater) {
  const std::string text =
      "[domain]\nmin = [0, 0, 0]\nmax = [1, 0.5, 0.5]\ncells = 20\n"
      "[[source]]\nshape = \"sphere\"\ncenter = [0.5, 0.4, 0.25]\nradius = 0.05\nvelocity = [0, -1, 0]\n";
  const Scene s = load_scene_text(text, "x.toml");
  EXPECT_TRUE(s.water.empty());
  EXPECT_EQ(s.sources.size(), 1u);
}

TEST(SceneDomain, ResolutionFollowsFromCubicCells) {
  // dx = 0.6 / 48 = 0.0125 m; 0.3 / dx = 24, 0.45 / dx = 36.
  const Scene s = load_scene_text(
      "[domain]\nmin = [0.1, 0, -0.2]\nmax = [0.7, 0.3, 0.25]\ncells = 48\n"
      "[[water]]\nshape = \"box\"\nmin = [0.1, 0, -0.2]\nmax = [0.3, 0.2, 0.25]\n",
      "x.toml");
  EXPECT_EQ(s.domain.res, Vec3i(48, 24, 36));
  EXPECT_FLOAT_EQ(s.domain.dx, 0.0125f);
  // max - min == res * dx (float rounding of the stored corners only).
  for (int a = 0; a < 3; ++a)
    EXPECT_NEAR(s.domain.max[a] - s.domain.min[a], float(s.domain.res[a]) * s.domain.dx, 1e-6f) << a;
  const GridDesc g = s.domain.grid();
  EXPECT_EQ(g.res, s.domain.res);
  expect_vec(g.origin, s.domain.min);
}

TEST(SceneDomain, ExtentWithinToleranceOfWholeCellsIsAccepted) {
  // 0.5004 / 0.05 = 10.008 cells: 8e-3 off, rejected; 0.50004 / 0.05 = 10.0008: accepted.
  EXPECT_THROW(load_scene_text("[domain]\nmin = [0, 0, 0]\nmax = [1, 0.5004, 0.5]\ncells = 20\n"
                               "[[water]]\nshape = \"box\"\nmin = [0, 0, 0]\nmax = [0.5, 0.25, 0.5]\n",
                               "x.toml"),
               InputError);
  const Scene s = load_scene_text("[domain]\nmin = [0, 0, 0]\nmax = [1, 0.50004, 0.5]\ncells = 20\n"
                                  "[[water]]\nshape = \"box\"\nmin = [0, 0, 0]\nmax = [0.5, 0.25, 0.5]\n",
                                  "x.toml");
  EXPECT_EQ(s.domain.res.y, 10);
  EXPECT_NEAR(s.domain.max.y, 0.5f, 1e-6f);  // max snapped to whole cells
}

TEST(SceneDomain, SuggestedMaxIsAccepted) {
  // The error's suggestion must itself load: take the first suggested max.y.
  std::string allowed;
  try {
    load_scene_text("[domain]\nmin = [0, 0.013, 0]\nmax = [0.7, 0.4, 0.35]\ncells = 37\n"
                    "[[water]]\nshape = \"box\"\nmin = [0, 0.013, 0]\nmax = [0.3, 0.2, 0.35]\n",
                    "x.toml");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    allowed = e.allowed();
  }
  const size_t at = allowed.find("max.y = ");
  ASSERT_NE(at, std::string::npos) << allowed;
  const std::string y = allowed.substr(at + 8, allowed.find(' ', at + 8) - (at + 8));
  // 0.35 m of z at dx = 0.7/37 is 18.5 cells: fix y only and keep z whole (0.7/37*18 m).
  const double dx = 0.7 / 37;
  const Scene s = load_scene_text("[domain]\nmin = [0, 0.013, 0]\nmax = [0.7, " + y + ", " + std::to_string(18 * dx) +
                                      "]\ncells = 37\n"
                                      "[[water]]\nshape = \"box\"\nmin = [0, 0.013, 0]\nmax = [0.3, 0.2, 0.3]\n",
                                  "x.toml");
  EXPECT_EQ(s.domain.res.x, 37);
  EXPECT_EQ(s.domain.res.z, 18);
}

TEST(SceneDomain, SlabHasOneCellCentredOnTheGivenZRange) {
  const Scene s = load_scene_text(
      "[domain]\nmin = [0, 0, -1]\nmax = [2, 1, 1]\ncells = 100\nslab = true\n"
      "[[water]]\nshape = \"box\"\nmin = [0, 0, -1]\nmax = [0.5, 0.5, 1]\n",
      "slab.toml");
  EXPECT_TRUE(s.domain.slab());
  EXPECT_EQ(s.domain.res, Vec3i(100, 50, 1));
  EXPECT_FLOAT_EQ(s.domain.dx, 0.02f);
  // z range [c - dx/2, c + dx/2] with c = (min.z + max.z) / 2 = 0.
  EXPECT_NEAR(s.domain.min.z, -0.01f, 1e-7f);
  EXPECT_NEAR(s.domain.max.z, 0.01f, 1e-7f);
  EXPECT_EQ(s.domain.walls[size_t(wall_index(2, 0))], WallType::Closed);
  EXPECT_EQ(s.domain.walls[size_t(wall_index(2, 1))], WallType::Closed);
}

TEST(SceneDomain, SlabIgnoresTheWholeCellRuleForZ) {
  // 0.33 m of z is not whole cells of 0.05 m, but a slab has one cell in z whatever the range.
  const Scene s = load_scene_text(
      "[domain]\nmin = [0, 0, 0]\nmax = [1, 0.5, 0.33]\ncells = 20\nslab = true\n"
      "[[water]]\nshape = \"box\"\nmin = [0, 0, 0]\nmax = [0.5, 0.25, 0.33]\n",
      "slab.toml");
  EXPECT_EQ(s.domain.res, Vec3i(20, 10, 1));
}

TEST(SceneWalls, InlineAndTableFormsAgree) {
  const std::string head = "[domain]\nmin = [0, 0, 0]\nmax = [1, 0.5, 0.5]\ncells = 20\n";
  const std::string water = "[[water]]\nshape = \"box\"\nmin = [0, 0, 0]\nmax = [0.5, 0.25, 0.5]\n";
  const Scene inl = load_scene_text(head + "walls = { x_max = \"open\", y_max = \"closed\" }\n" + water, "a.toml");
  const Scene tab = load_scene_text(head + water + "[domain.walls]\nx_max = \"open\"\ny_max = \"closed\"\n", "b.toml");
  for (int w = 0; w < 6; ++w) {
    EXPECT_EQ(inl.domain.walls[size_t(w)], tab.domain.walls[size_t(w)]) << w;
    EXPECT_EQ(inl.domain.walls[size_t(w)], w == wall_index(0, 1) ? WallType::Open : WallType::Closed) << w;
  }
}

TEST(SceneWalls, EachFaceMapsToItsWallIndex) {
  const char* names[6] = {"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"};
  for (int open = 0; open < 6; ++open) {
    std::string walls = "walls = { ";
    for (int w = 0; w < 6; ++w)
      walls += std::string(w ? ", " : "") + names[w] + " = \"" + (w == open ? "open" : "closed") + "\"";
    walls += " }\n";
    const Scene s = load_scene_text("[domain]\nmin = [0, 0, 0]\nmax = [1, 0.5, 0.5]\ncells = 20\n" + walls +
                                        "[[water]]\nshape = \"box\"\nmin = [0, 0, 0]\nmax = [0.5, 0.25, 0.5]\n",
                                    "w.toml");
    for (int w = 0; w < 6; ++w)
      EXPECT_EQ(s.domain.walls[size_t(w)], w == open ? WallType::Open : WallType::Closed) << names[open] << " " << w;
    EXPECT_EQ(wall_index(open / 2, open % 2), open);
  }
}

TEST(SceneWalls, NoSlipMapsToTheNoSlipWallType) {
  const Scene s = load_scene_text("[domain]\nmin = [0, 0, 0]\nmax = [1, 0.5, 0.5]\ncells = 20\n"
                                  "walls = { x_min = \"no-slip\", y_min = \"no-slip\", y_max = \"open\" }\n"
                                  "[[water]]\nshape = \"box\"\nmin = [0, 0, 0]\nmax = [0.5, 0.25, 0.5]\n",
                                  "w.toml");
  const WallType want[6] = {WallType::NoSlip, WallType::Closed, WallType::NoSlip,
                            WallType::Open,   WallType::Closed, WallType::Closed};
  for (int w = 0; w < 6; ++w) EXPECT_EQ(s.domain.walls[size_t(w)], want[w]) << w;
  EXPECT_TRUE(wall_is_solid(s.domain.walls[0]));
}

TEST(SceneWalls, SlabAcceptsNoSlipZWalls) {
  const Scene s = load_scene_text("[domain]\nmin = [0, 0, 0]\nmax = [1, 0.5, 0.5]\ncells = 20\nslab = true\n"
                                  "walls = { z_min = \"no-slip\", z_max = \"closed\" }\n"
                                  "[[water]]\nshape = \"box\"\nmin = [0, 0, 0]\nmax = [0.5, 0.25, 0.5]\n",
                                  "slab.toml");
  EXPECT_EQ(s.domain.walls[size_t(wall_index(2, 0))], WallType::NoSlip);
  EXPECT_EQ(s.domain.walls[size_t(wall_index(2, 1))], WallType::Closed);
}

TEST(SceneHash, IsFnv1a64OfTheText) {
  // Published FNV-1a 64 test vectors (Fowler/Noll/Vo reference test suite).
  EXPECT_EQ(scene_text_hash(""), "cbf29ce484222325");
  EXPECT_EQ(scene_text_hash("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(scene_text_hash("foobar"), "85944171f73967e8");
}

TEST(SceneHash, IsStableAndChangesWithAnyByte) {
  const Scene a = load_scene_text(kMinimal, "a.toml");
  const Scene b = load_scene_text(kMinimal, "other/name.toml");
  const Scene c = load_scene_text(kMinimal + "# a comment\n", "a.toml");
  EXPECT_EQ(a.hash, scene_text_hash(kMinimal));
  EXPECT_EQ(a.hash, b.hash);  // the label does not enter the hash
  EXPECT_NE(a.hash, c.hash);  // the text does, comments included
  EXPECT_EQ(a.hash.size(), 16u);
}

TEST(SceneErrorsDetail, ArrayElementsReportTheirOwnLine) {
  // The third [[obstacle]] (index 2) is outside: its line, not the first's.
  const std::string text = kMinimal +
                           "[[obstacle]]\nshape = \"sphere\"\ncenter = [0.5, 0.1, 0.25]\nradius = 0.05\n"  // 9-12
                           "[[obstacle]]\nshape = \"sphere\"\ncenter = [0.6, 0.1, 0.25]\nradius = 0.05\n"  // 13-16
                           "[[obstacle]]\nshape = \"sphere\"\ncenter = [9, 9, 9]\nradius = 0.05\n";        // 17-20
  try {
    load_scene_text(text, "x.toml");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "obstacle[2].center");
    EXPECT_EQ(e.line(), 19);
  }
}

TEST(Spelling, EditDistanceMatchesHandCount) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3);  // k->s, e->i, +g
  EXPECT_EQ(edit_distance("", "abc"), 3);
  EXPECT_EQ(edit_distance("cfl", "cfl"), 0);
  EXPECT_EQ(closest_name("solvr", {"scene", "solver", "output"}), "solver");
  EXPECT_EQ(closest_name("zzzzzz", {"scene", "solver"}), "");
}

// ---- [bubbles] and [[emitter]] -----------------------------------------------------

const std::string kBubbleBase =
    "[domain]\nmin = [0, 0, 0]\nmax = [1, 0.5, 0.5]\ncells = 20\n"
    "[[water]]\nshape = \"box\"\nmin = [0, 0, 0]\nmax = [1, 0.4, 0.5]\n";

TEST(SceneBubbles, AbsentSectionsLeaveBubblesOff) {
  const Scene s = load_scene_text(kBubbleBase, "t.toml");
  EXPECT_FALSE(s.bubbles.enabled);
}

TEST(SceneBubbles, AnEmitterTurnsBubblesOnWithRadiiOfThePaper) {
  const Scene s = load_scene_text(kBubbleBase + "[[emitter]]\nmin = [0.1, 0, 0.1]\nmax = [0.9, 0.05, 0.4]\nrate = 30\n",
                                  "t.toml");
  ASSERT_TRUE(s.bubbles.enabled);
  ASSERT_EQ(s.bubbles.system.emitters.size(), 1u);
  const BubbleEmitter& e = s.bubbles.system.emitters[0];
  // Paper §5: radii 0.3 to 0.8 of the grid spacing (dx = 0.05 m).
  EXPECT_FLOAT_EQ(e.r_min, 0.015f);
  EXPECT_FLOAT_EQ(e.r_max, 0.04f);
  EXPECT_FLOAT_EQ(e.rate, 30.0f);
  EXPECT_FLOAT_EQ(e.hi.y, 0.05f);
  EXPECT_TRUE(std::isinf(e.end));
  // The physical preset with the scene's fluid.
  const BubblePreset& p = s.bubbles.system.preset;
  EXPECT_TRUE(p.drag_on && p.lift_on && p.buoyancy_on);
  EXPECT_EQ(p.water, WaterKind::kContaminated);
  EXPECT_EQ(p.fluid.rho_w, 1000.0);
  EXPECT_FLOAT_EQ(p.fluid.gravity.y, -9.81f);
}

TEST(SceneBubbles, EnabledFalseWinsOverEmitters) {
  const Scene s = load_scene_text(
      kBubbleBase + "[bubbles]\nenabled = false\n[[emitter]]\nmin = [0.1, 0, 0.1]\nmax = [0.9, 0.05, 0.4]\nrate = 3\n",
      "t.toml");
  EXPECT_FALSE(s.bubbles.enabled);
}

TEST(SceneBubbles, EveryWrittenSwitchAndCoefficientIsReadBack) {
  const Scene s = load_scene_text(kBubbleBase +
                                      "[physics]\ndensity = 998\nair_density = 1.25\n"
                                      "[bubbles]\nmax_bubbles = 321\nradius_min = 0.01\nradius_max = 0.03\n"
                                      "escaped_air = false\ncfl = 0.25\nmin_substeps = 2\nmax_substeps = 9\n"
                                      "water = \"clean\"\nwater_viscosity = 0.002\nsurface_tension = 0.05\n"
                                      "drag = \"constant\"\ndrag_k = 700\nlift = false\nlift_coefficient = 0.3\n"
                                      "added_mass = 0.6\nbuoyancy = \"terminal\"\nterminal_model = \"linear\"\n"
                                      "terminal_slope = 120\nterminal_rate = 50\ndisturbance = true\n"
                                      "disturbance_accel = 0.7\npressure = false\npressure_k = 3\ncohesion = true\n"
                                      "cohesion_k = 2e-9\nvorticity_confinement = true\nvorticity_epsilon = 4e-6\n"
                                      "support_scale = 2.5\nmax_neighbors = 40\nmax_slip_speed = 1.5\n"
                                      "water_feedback = false\nself_induced_correction = false\n"
                                      "shape_drag = \"tomiyama\"\n"
                                      "[[emitter]]\nmin = [0.1, 0, 0.1]\nmax = [0.9, 0.05, 0.4]\nrate = 3\n"
                                      "radius_max = 0.02\nvelocity = [0, 0.1, 0]\nstart = 0.5\nend = 2\n",
                                  "t.toml");
  const BubbleScene& b = s.bubbles;
  EXPECT_TRUE(b.enabled);
  EXPECT_FALSE(b.escaped_air);
  EXPECT_FLOAT_EQ(b.radius_min, 0.01f);
  EXPECT_FLOAT_EQ(b.radius_max, 0.03f);
  const BubbleSystemSettings& st = b.system;
  EXPECT_EQ(st.max_bubbles, 321u);
  EXPECT_FLOAT_EQ(st.cfl, 0.25f);
  EXPECT_EQ(st.min_substeps, 2);
  EXPECT_EQ(st.max_substeps, 9);
  const BubblePreset& p = st.preset;
  EXPECT_EQ(p.water, WaterKind::kClean);
  EXPECT_DOUBLE_EQ(p.fluid.rho_w, 998.0);
  EXPECT_FLOAT_EQ(float(p.fluid.rho_a), 1.25f);
  EXPECT_DOUBLE_EQ(p.fluid.mu_w, 0.002);
  EXPECT_DOUBLE_EQ(p.fluid.sigma, 0.05);
  EXPECT_EQ(p.drag_law, DragLaw::kConstant);
  EXPECT_FLOAT_EQ(p.drag_k, 700.0f);
  EXPECT_FALSE(p.lift_on);
  EXPECT_FLOAT_EQ(p.lift_cl, 0.3f);
  EXPECT_FLOAT_EQ(p.added_mass_cm, 0.6f);
  EXPECT_EQ(p.buoyancy_mode, BuoyancyMode::kTerminal);
  EXPECT_EQ(p.terminal_model, TerminalModel::kLinear);
  EXPECT_FLOAT_EQ(p.terminal_slope, 120.0f);
  EXPECT_FLOAT_EQ(p.terminal_rate, 50.0f);
  EXPECT_TRUE(p.disturbance_on);
  EXPECT_FLOAT_EQ(p.disturbance_accel, 0.7f);
  const SphForceParams& sp = st.sph;
  EXPECT_FALSE(sp.pressure_on);
  EXPECT_FLOAT_EQ(sp.pressure_k, 3.0f);
  EXPECT_TRUE(sp.cohesion_on);
  EXPECT_FLOAT_EQ(sp.cohesion_k, 2e-9f);
  EXPECT_TRUE(sp.vorticity_on);
  EXPECT_FLOAT_EQ(sp.vorticity_eps, 4e-6f);
  EXPECT_FLOAT_EQ(sp.support_scale, 2.5f);
  EXPECT_EQ(sp.max_neighbors, 40);
  EXPECT_FLOAT_EQ(st.max_slip_speed, 1.5f);
  EXPECT_FALSE(st.water_feedback);
  EXPECT_FALSE(st.self_induced_correction);
  EXPECT_EQ(p.shape_drag, ShapeDrag::kTomiyama);
  ASSERT_EQ(st.emitters.size(), 1u);
  const BubbleEmitter& e = st.emitters[0];
  EXPECT_FLOAT_EQ(e.r_min, 0.01f);  // [bubbles] radius_min
  EXPECT_FLOAT_EQ(e.r_max, 0.02f);  // its own
  EXPECT_FLOAT_EQ(e.velocity.y, 0.1f);
  EXPECT_FLOAT_EQ(e.start, 0.5f);
  EXPECT_FLOAT_EQ(e.end, 2.0f);
}

TEST(SceneBubbles, EmitterBoxIsClippedToTheDomain) {
  const Scene s = load_scene_text(kBubbleBase + "[[emitter]]\nmin = [-1, -1, 0.1]\nmax = [0.5, 0.05, 9]\nrate = 3\n",
                                  "t.toml");
  const BubbleEmitter& e = s.bubbles.system.emitters.at(0);
  EXPECT_FLOAT_EQ(e.lo.x, 0.0f);
  EXPECT_FLOAT_EQ(e.lo.y, 0.0f);
  EXPECT_FLOAT_EQ(e.hi.z, 0.5f);
}

}  // namespace
}  // namespace bubbles
