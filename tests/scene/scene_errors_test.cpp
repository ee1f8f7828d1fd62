// Malformed scenes: each must be rejected with an InputError that names the file, the
// line of the offending key, the dotted key and the allowed range.
#include <gtest/gtest.h>

#include <string>
#include "sim/core/error.h"
#include "tests/scene/bad_scene.h"
#include "sim/scene/memory_estimate.h"
#include "sim/scene/scene_loader.h"

namespace bubbles {
namespace {

const std::string& kBase = testing::kBaseScene;  // 8 lines; cases append from line 9

using testing::BadScene;

class MalformedScene : public ::testing::TestWithParam<BadScene> {};

TEST_P(MalformedScene, IsRejectedWithFileLineKeyAndAllowedRange) { testing::expect_rejected(GetParam()); }

std::string with_domain(const std::string& domain_lines) {
  return "[domain]\n" + domain_lines +
         "[[water]]\n"
         "shape = \"box\"\n"
         "min = [0, 0, 0]\n"
         "max = [0.5, 0.25, 0.5]\n";
}

std::string water_only(const std::string& water_lines) {
  return "[domain]\n"            // 1
         "min = [0, 0, 0]\n"     // 2
         "max = [1, 0.5, 0.5]\n" // 3
         "cells = 20\n"          // 4
         "[[water]]\n" +         // 5
         water_lines;            // 6..
}

const BadScene kCases[] = {
    {"UnknownTable", kBase + "[solvr]\ncfl = 1\n", "solvr", 9, "[solver]", "did you mean 'solver'?"},
    {"UnknownKey", kBase + "[solver]\ncfll = 1\n", "solver.cfll", 10, "cfl, max_dt", "did you mean 'cfl'?"},
    {"TopLevelKey", "cfl = 1\n" + kBase, "cfl", 1, "[solver]", "it is a key of [solver]"},
    {"FloatGivenString", kBase + "[solver]\ncfl = \"fast\"\n", "solver.cfl", 10, "> 0 and <= 10",
     "expected a number, got the string \"fast\""},
    {"FloatIsNan", kBase + "[solver]\ncfl = nan\n", "solver.cfl", 10, "> 0 and <= 10", "is nan"},
    {"FloatIsInf", kBase + "[solver]\nmax_dt = inf\n", "solver.max_dt", 10, "> 0 and <= 1 s", "is infinite"},
    {"FloatZero", kBase + "[solver]\ncfl = 0\n", "solver.cfl", 10, "> 0 and <= 10", "0 is out of range"},
    {"FloatTooLarge", kBase + "[output]\nfps = 5000.0\n", "output.fps", 10, "> 0 and <= 1000", "out of range"},
    {"ToleranceTooSmall", kBase + "[solver]\npressure_tolerance = 1e-20\n", "solver.pressure_tolerance", 10,
     "1e-10 to 0.1", "out of range"},
    {"NegativeRadius", water_only("shape = \"sphere\"\ncenter = [0.5, 0.2, 0.25]\nradius = -0.1\n"),
     "water[0].radius", 8, "> 0 and <= 10000 m", "-0.1 is out of range"},
    {"ZeroRadius", water_only("shape = \"capsule\"\na = [0.2, 0.2, 0.2]\nb = [0.4, 0.2, 0.2]\nradius = 0.0\n"),
     "water[0].radius", 9, "> 0 and <= 10000 m", "out of range"},
    {"DomainMinNotBelowMax", with_domain("min = [0, 0, 0]\nmax = [1, 0.5, 0]\ncells = 20\n"), "domain.max", 3,
     "each component > the same component of domain.min", "max.z = 0 m is not greater than min.z = 0 m"},
    {"BoxMinNotBelowMax", water_only("shape = \"box\"\nmin = [0.5, 0, 0]\nmax = [0.2, 0.3, 0.5]\n"), "water[0].max",
     8, "each component > the same component of water[0].min", "max.x = 0.2 m is not greater than min.x"},
    {"Vec3TooShort", with_domain("min = [0, 0]\nmax = [1, 0.5, 0.5]\ncells = 20\n"), "domain.min", 2,
     "[x, y, z], each -10000 to 10000 m", "expected 3 numbers [x, y, z], got 2"},
    {"Vec3NotANumber", kBase + "[physics]\ngravity = [0, \"down\", 0]\n", "physics.gravity", 10,
     "each -1000 to 1000 m/s^2", "expected a number y, got the string \"down\""},
    {"Vec3ComponentNan", kBase + "[physics]\ngravity = [0, nan, 0]\n", "physics.gravity", 10,
     "each -1000 to 1000 m/s^2", "y is nan"},
    {"IntTooSmall", with_domain("min = [0, 0, 0]\nmax = [1, 0.5, 0.5]\ncells = 2\n"), "domain.cells", 4,
     "integer 4 to 65536", "2 is out of range"},
    {"IntGivenFloat", with_domain("min = [0, 0, 0]\nmax = [1, 0.5, 0.5]\ncells = 20.5\n"), "domain.cells", 4,
     "integer 4 to 65536", "expected an integer, got the float 20.5"},
    {"IterationsZero", kBase + "[solver]\npressure_max_iterations = 0\n", "solver.pressure_max_iterations", 10,
     "integer 1 to 100000", "out of range"},
    {"NegativeSeed", kBase + "[scene]\nseed = -3\n", "scene.seed", 10, "integer >= 0", "-3 is out of range"},
    {"EmptyName", kBase + "[scene]\nname = \"\"\n", "scene.name", 10, "a non-empty string", "is empty"},
    {"BoolGivenString", kBase + "[output]\nwrite_vdb = \"yes\"\n", "output.write_vdb", 10, "true or false",
     "expected true or false"},
    {"WaterOutsideDomain", water_only("shape = \"sphere\"\ncenter = [5, 5, 5]\nradius = 0.1\n"), "water[0].center",
     7, "overlaps the domain box [0, 0, 0] to [1, 0.5, 0.5] m", "lies entirely outside the domain"},
    {"ObstacleOutsideDomain",
     kBase + "[[obstacle]]\nshape = \"capsule\"\na = [2, 0, 0]\nb = [3, 0, 0]\nradius = 0.5\n", "obstacle[0].a", 11,
     "overlaps the domain box", "outside the domain"},
    {"BoxTouchingDomainOnly", kBase + "[[obstacle]]\nshape = \"box\"\nmin = [1, 0, 0]\nmax = [2, 1, 1]\n",
     "obstacle[0].min", 11, "overlaps the domain box", "outside the domain"},
    {"HeightNotWholeCells", with_domain("min = [0, 0, 0]\nmax = [1, 0.51, 0.5]\ncells = 20\n"), "domain.max", 3,
     "max.y = 0.5 or 0.55", "is 10.2 cells of dx = 0.05 m"},
    {"DepthNotWholeCells", with_domain("min = [0, 0, 0]\nmax = [1, 0.5, 0.33]\ncells = 20\n"), "domain.max", 3,
     "max.z = 0.3 or 0.35", "must be a whole number of cells"},
    {"HeightBelowOneCell", with_domain("min = [0, 0, 0]\nmax = [1, 0.01, 0.5]\ncells = 20\n"), "domain.max", 3,
     "max.y >= 0.05", "less than one cell"},
    {"ChoiceMisspelt", kBase + "[solver]\nadvection = \"maccormak\"\n", "solver.advection", 10,
     "\"semi-lagrangian\" or \"maccormack\"", "did you mean 'maccormack'?"},
    {"WallBadValue", with_domain("min = [0, 0, 0]\nmax = [1, 0.5, 0.5]\ncells = 20\nwalls = { x_min = \"shut\" }\n"),
     "domain.walls.x_min", 5, "\"closed\", \"open\" or \"no-slip\"", "\"shut\" is not a known choice"},
    {"WallNoSlipMisspelt", kBase + "[domain.walls]\ny_min = \"noslip\"\n", "domain.walls.y_min", 10,
     "\"closed\", \"open\" or \"no-slip\"", "did you mean 'no-slip'?"},
    {"WallUnknownKey", kBase + "[domain.walls]\nx_mn = \"open\"\n", "domain.walls.x_mn", 10, "x_min, x_max",
     "did you mean 'x_min'?"},
    {"SlabWithOpenZ",
     with_domain("min = [0, 0, 0]\nmax = [1, 0.5, 0.5]\ncells = 20\nslab = true\n"
                 "walls = { z_max = \"open\" }\n"),
     "domain.walls.z_max", 6, "\"closed\" or \"no-slip\" when domain.slab = true",
     "must be a solid wall in a slab (domain.slab = true), not \"open\""},
    {"SlabWithOpenZMin",
     with_domain("min = [0, 0, 0]\nmax = [1, 0.5, 0.5]\ncells = 20\nslab = true\n"
                 "walls = { z_min = \"open\", z_max = \"no-slip\" }\n"),
     "domain.walls.z_min", 6, "\"closed\" or \"no-slip\" when domain.slab = true", "must be a solid wall in a slab"},
    // [physics]: fluid model, second phase, viscosity, surface tension.
    {"ModelMisspelt", kBase + "[physics]\nmodel = \"two_phase\"\n", "physics.model", 10,
     "\"free-surface\" or \"two-phase\"", "did you mean 'two-phase'?"},
    {"ModelGivenBool", kBase + "[physics]\nmodel = true\n", "physics.model", 10, "\"free-surface\" or \"two-phase\"",
     "expected a string, got the boolean true"},
    {"AirDensityZero", kBase + "[physics]\nair_density = 0\n", "physics.air_density", 10, "> 0 and <= 100000 kg/m^3",
     "0 is out of range"},
    {"AirDensityNegative", kBase + "[physics]\nmodel = \"two-phase\"\nair_density = -1.2\n", "physics.air_density", 11,
     "> 0 and <= 100000 kg/m^3", "-1.2 is out of range"},
    {"AirDensityNotBelowDensity",
     kBase + "[physics]\nmodel = \"two-phase\"\ndensity = 800\nair_density = 900\n", "physics.air_density", 12,
     "> 0 and < density (800 kg/m^3) when model = \"two-phase\"",
     "air_density = 900 kg/m^3 is not less than density = 800 kg/m^3"},
    {"AirDensityEqualToDefaultDensity", kBase + "[physics]\nair_density = 1000\nmodel = \"two-phase\"\n",
     "physics.air_density", 10, "> 0 and < density (1000 kg/m^3)",
     "air_density = 1000 kg/m^3 is not less than density = 1000 kg/m^3 (default)"},
    {"DensityBelowDefaultAirDensity", kBase + "[physics]\nmodel = \"two-phase\"\ndensity = 1\n", "physics.density",
     11, "> air_density (1.2 kg/m^3) and <= 100000 kg/m^3 when model = \"two-phase\"",
     "air_density = 1.2 kg/m^3 (default) is not less than density = 1 kg/m^3"},
    {"VolumeCorrectionWithOpenWall", kBase + "[solver]\nvolume_correction = true\n", "solver.volume_correction", 10,
     "false unless every [domain.walls] face is closed or no-slip", "with an open wall"},
    {"VolumeCorrectionWithSource",
     kBase + "[domain.walls]\ny_max = \"closed\"\n[solver]\nvolume_correction = true\n[[source]]\nshape = \"sphere\"\n"
             "center = [0.5, 0.4, 0.25]\nradius = 0.05\n",
     "solver.volume_correction", 12, "false when the scene has a [[source]]", "with [[source]] inflow"},
    {"ViscosityNegative", kBase + "[physics]\nviscosity = -1e-3\n", "physics.viscosity", 10, "0 to 10000 Pa s",
     "-0.001 is out of range"},
    {"ViscosityIsInf", kBase + "[physics]\nviscosity = inf\n", "physics.viscosity", 10, "0 to 10000 Pa s",
     "is infinite"},
    {"AirViscosityTooLarge", kBase + "[physics]\nmodel = \"two-phase\"\nair_viscosity = 2e4\n",
     "physics.air_viscosity", 11, "0 to 10000 Pa s", "20000 is out of range"},
    {"AirViscosityGivenString", kBase + "[physics]\nair_viscosity = \"1.8e-5\"\n", "physics.air_viscosity", 10,
     "0 to 10000 Pa s", "expected a number, got the string \"1.8e-5\""},
    {"SurfaceTensionNegative", kBase + "[physics]\nsurface_tension = -0.0728\n", "physics.surface_tension", 10,
     "0 to 100 N/m", "-0.0728 is out of range"},
    {"SurfaceTensionTooLarge", kBase + "[physics]\nsurface_tension = 150\n", "physics.surface_tension", 10,
     "0 to 100 N/m", "150 is out of range"},
    {"SurfaceTensionIsNan", kBase + "[physics]\nsurface_tension = nan\n", "physics.surface_tension", 10,
     "0 to 100 N/m", "is nan"},
    {"ViscosityUnderSolver", kBase + "[solver]\nviscosity = 1e-3\n", "solver.viscosity", 10, "keys of [solver]",
     "unknown key in [solver]"},
    // [[air]]: shapes cut out of the initial water.
    {"AirOutsideDomain", kBase + "[[air]]\nshape = \"sphere\"\ncenter = [0.5, 2, 0.25]\nradius = 0.1\n",
     "air[0].center", 11, "overlaps the domain box [0, 0, 0] to [1, 0.5, 0.5] m", "lies entirely outside the domain"},
    {"AirBoxOutsideDomain",
     kBase + "[[air]]\nshape = \"box\"\nmin = [0.1, 0.1, 0.1]\nmax = [0.2, 0.2, 0.2]\n"
             "[[air]]\nshape = \"box\"\nmin = [0.1, 0.1, -0.5]\nmax = [0.2, 0.2, 0]\n",
     "air[1].min", 15, "overlaps the domain box", "the box lies entirely outside the domain"},
    {"AirCapsuleOutsideDomain",
     kBase + "[[air]]\nshape = \"capsule\"\na = [-1, 0.2, 0.2]\nb = [-0.5, 0.2, 0.2]\nradius = 0.2\n", "air[0].a",
     11, "overlaps the domain box", "the capsule lies entirely outside the domain"},
    {"AirZeroRadius", kBase + "[[air]]\nshape = \"sphere\"\ncenter = [0.25, 0.1, 0.25]\nradius = 0\n",
     "air[0].radius", 12, "> 0 and <= 10000 m", "0 is out of range"},
    {"AirKeyOfOtherShape",
     kBase + "[[air]]\nshape = \"sphere\"\ncenter = [0.25, 0.1, 0.25]\nradius = 0.05\nmax = [1, 1, 1]\n",
     "air[0].max", 13, "keys of a sphere: shape, center, radius", "is not a key of shape \"sphere\""},
    {"AirShapeMissing", kBase + "[[air]]\ncenter = [0.25, 0.1, 0.25]\nradius = 0.05\n", "air[0].shape", 9,
     "\"box\", \"sphere\" or \"capsule\"", "is required in [[air]]"},
    {"AirBoxInverted", kBase + "[[air]]\nshape = \"box\"\nmin = [0.2, 0.2, 0.2]\nmax = [0.3, 0.1, 0.3]\n",
     "air[0].max", 12, "each component > the same component of air[0].min", "max.y = 0.1 m is not greater than min.y"},
    {"AirAsSingleTable", kBase + "[air]\nshape = \"sphere\"\n", "air", 9, "[[air]] tables",
     "write [[air]], not [air]"},
    {"AirUnknownKey",
     kBase + "[[air]]\nshape = \"sphere\"\ncenter = [0.25, 0.1, 0.25]\nradius = 0.05\ndensity = 1.2\n",
     "air[0].density", 13, "keys of [[air]]: shape, min, max", "unknown key in [[air]]"},
    {"MissingCells", "[domain]\nmin = [0, 0, 0]\nmax = [1, 0.5, 0.5]\n[[water]]\nshape = \"box\"\n"
                     "min = [0, 0, 0]\nmax = [0.5, 0.25, 0.5]\n",
     "domain.cells", 1, "integer 4 to 65536", "is required in [domain]"},
    {"MissingDomain", "[[water]]\nshape = \"box\"\nmin = [0, 0, 0]\nmax = [0.5, 0.25, 0.5]\n", "domain", 1,
     "a [domain] table", "the scene has no [domain] table"},
    {"KeyOfOtherShape", water_only("shape = \"box\"\nmin = [0, 0, 0]\nmax = [0.5, 0.25, 0.5]\nradius = 0.1\n"),
     "water[0].radius", 9, "keys of a box: shape, min, max", "is not a key of shape \"box\""},
    {"ShapeKeyMissing", water_only("shape = \"sphere\"\ncenter = [0.5, 0.2, 0.25]\n"), "water[0].radius", 5,
     "> 0 and <= 10000 m", "is required for shape \"sphere\""},
    {"SecondWaterBad",
     kBase + "[[water]]\nshape = \"sphere\"\ncenter = [0.5, 0.2, 0.25]\nradius = 0.1\nvelocity = [1, 0, 0]\n",
     "water[1].velocity", 13, "keys of [[water]]", "unknown key in [[water]]"},
    {"WaterAsSingleTable",
     "[domain]\nmin = [0, 0, 0]\nmax = [1, 0.5, 0.5]\ncells = 20\n[water]\nshape = \"box\"\n", "water", 5,
     "[[water]] tables", "write [[water]], not [water]"},
    {"SolverAsArray", kBase + "[[solver]]\ncfl = 1\n", "solver", 9, "one [solver] table",
     "write [solver], not [[solver]]"},
    {"SourceEndBeforeStart",
     kBase + "[[source]]\nshape = \"sphere\"\ncenter = [0.5, 0.4, 0.25]\nradius = 0.05\nstart = 2.0\nend = 1.0\n",
     "source[0].end", 14, "> start (2 s), or inf", "end = 1 s is not after start = 2 s"},
    {"SourceNegativeStart",
     kBase + "[[source]]\nshape = \"sphere\"\ncenter = [0.5, 0.4, 0.25]\nradius = 0.05\nstart = -1.0\n",
     "source[0].start", 13, ">= 0 s", "-1 is out of range"},
    {"SourceTooFast",
     kBase + "[[source]]\nshape = \"sphere\"\ncenter = [0.5, 0.4, 0.25]\nradius = 0.05\nvelocity = [0, -500, 0]\n",
     "source[0].velocity", 13, "each -100 to 100 m/s", "y = -500 is out of range"},
    {"NoWaterNoSource", "[domain]\nmin = [0, 0, 0]\nmax = [1, 0.5, 0.5]\ncells = 20\n", "water", 1,
     "at least one [[water]] or [[source]]", "there is no water"},
    {"SlabShapeOutsideSlab",
     "[domain]\nmin = [0, 0, 0]\nmax = [1, 0.5, 0.5]\ncells = 20\nslab = true\n"
     "[[water]]\nshape = \"box\"\nmin = [0, 0, 0]\nmax = [0.5, 0.25, 0.2]\n",
     "water[0].min", 8, "overlaps the domain box [0, 0, 0.225] to [1, 0.5, 0.275] m", "outside the domain"},
    // [bubbles] and [[emitter]] (dx = 0.05 m in kBase).
    {"BubbleRadiusAboveTwoCells", kBase + "[bubbles]\nradius_max = 0.2\n", "bubbles.radius_max", 10,
     "0.0005 to 0.1 m (0.01 to 2 dx, dx = 0.05 m)", "radius_max = 0.2 m is outside the sub-grid bubble range"},
    {"BubbleRadiusMinAboveDefaultMax", kBase + "[bubbles]\nradius_min = 0.05\n", "bubbles.radius_min", 10,
     "radius_max >= radius_min", "radius_max = 0.04 m is less than radius_min = 0.05 m"},
    {"BubbleSubstepsInverted", kBase + "[bubbles]\nmin_substeps = 8\nmax_substeps = 4\n", "bubbles.max_substeps",
     11, ">= min_substeps (8)", "max_substeps = 4 is less than min_substeps = 8"},
    {"BubbleConstantDragWithoutK", kBase + "[bubbles]\ndrag = \"constant\"\n", "bubbles.drag_k", 9, "> 0 kg/m^3",
     "drag = \"constant\" needs drag_k > 0"},
    {"BubbleUnknownDrag", kBase + "[bubbles]\ndrag = \"stokes\"\n", "bubbles.drag", 10,
     "\"tomiyama\", \"constant\" or \"off\"", "stokes"},
    {"BubbleBuoyancyWithoutGravity", kBase + "[physics]\ngravity = [0, 0, 0]\n[bubbles]\nlift = false\n",
     "bubbles.buoyancy", 11, "\"off\" when gravity = [0, 0, 0]", "needs gravity"},
    {"BubbleEscapedAirWithoutPls",
     kBase + "[solver]\nparticle_level_set = false\n[bubbles]\nescaped_air = true\n", "bubbles.escaped_air", 12,
     "false when particle_level_set = false", "needs the particle level set"},
    {"BubbleNegativeCohesion", kBase + "[bubbles]\ncohesion_k = -1\n", "bubbles.cohesion_k", 10, "0 to 1000000000",
     "-1 is out of range"},
    {"BubbleUnknownKey", kBase + "[bubbles]\nradius = 0.01\n", "bubbles.radius", 10, "keys of [bubbles]",
     "unknown key in [bubbles]"},
    {"EmitterWithoutRate", kBase + "[[emitter]]\nmin = [0.1, 0, 0.1]\nmax = [0.2, 0.05, 0.2]\n", "emitter[0].rate",
     9, "0 to 1000000000 1/s", "is required in [[emitter]]"},
    {"EmitterBoxInverted", kBase + "[[emitter]]\nmin = [0.1, 0.1, 0.1]\nmax = [0.2, 0.05, 0.2]\nrate = 10\n",
     "emitter[0].max", 11, "each component > the same component of emitter[0].min",
     "max.y = 0.05 m is not greater than min.y = 0.1 m"},
    {"EmitterOutsideDomain", kBase + "[[emitter]]\nmin = [2, 0, 0]\nmax = [3, 0.1, 0.1]\nrate = 10\n",
     "emitter[0].min", 10, "overlaps the domain box [0, 0, 0] to [1, 0.5, 0.5] m", "lies entirely outside the domain"},
    {"EmitterRadiusTooSmall",
     kBase + "[[emitter]]\nmin = [0.1, 0, 0.1]\nmax = [0.2, 0.05, 0.2]\nrate = 10\nradius_min = 0.0001\n",
     "emitter[0].radius_min", 13, "0.01 to 2 dx", "radius_min = 0.0001 m is outside the sub-grid bubble range"},
    {"EmitterEndBeforeStart",
     kBase + "[[emitter]]\nmin = [0.1, 0, 0.1]\nmax = [0.2, 0.05, 0.2]\nrate = 10\nstart = 1\nend = 0.5\n",
     "emitter[0].end", 14, "> start (1 s), or inf", "end = 0.5 s is not after start = 1 s"},
    {"EmitterAsSingleTable", kBase + "[emitter]\nrate = 1\n", "emitter", 9, "[[emitter]] tables",
     "write [[emitter]], not [emitter]"},
    {"CellsBeyondIndexRange", with_domain("min = [0, 0, 0]\nmax = [1, 1, 1]\ncells = 65536\n"), "domain.cells", 4,
     "domain.cells <=", "more than the"},
};

INSTANTIATE_TEST_SUITE_P(Scene, MalformedScene, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<BadScene>& p) { return std::string(p.param.name); });

TEST(SceneErrors, SyntaxErrorNamesFileAndLine) {
  try {
    load_scene_text(kBase + "[solver]\ncfl = = 1\n", "syntax.toml");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "syntax.toml");
    EXPECT_EQ(e.line(), 10);
    EXPECT_NE(std::string(e.what()).find("TOML syntax error"), std::string::npos) << e.what();
  }
}

TEST(SceneErrors, DuplicateKeyIsRejected) {
  EXPECT_THROW(load_scene_text(kBase + "[solver]\ncfl = 1\ncfl = 2\n", "dup.toml"), InputError);
}

TEST(SceneErrors, MissingFileNamesThePath) {
  try {
    load_scene_file("/nonexistent/dir/scene.toml");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/dir/scene.toml");
    EXPECT_NE(std::string(e.what()).find("no such scene file"), std::string::npos) << e.what();
  }
}

TEST(SceneErrors, MachineMemoryLimitRejectsHugeGridBeforeAllocating) {
  // 2000 x 1000 x 1000 cells (within the int index range) needs ~270 GiB by the estimate;
  // the loader must reject it against this machine's memory without allocating anything.
  if (physical_memory_bytes() > (300ull << 30)) GTEST_SKIP() << "machine has more than 300 GiB";
  try {
    load_scene_text(with_domain("min = [0, 0, 0]\nmax = [1, 0.5, 0.5]\ncells = 2000\n"), "big.toml");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "domain.cells");
    EXPECT_EQ(e.line(), 4);
    EXPECT_NE(e.allowed().find("domain.cells <= "), std::string::npos) << e.allowed();
    EXPECT_NE(std::string(e.what()).find("needs an estimated"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("of this machine's"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace bubbles
