// The shipped scenes: every scenes/*.toml loads, the built-in default is the embedded
// scenes/default.toml, and the named scenes have the set-ups their comments promise.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include "sim/core/error.h"
#include "sim/scene/scene_loader.h"

namespace bubbles {
namespace {

const std::string kScenes = std::string(BUBBLES_SOURCE_DIR) + "/scenes";

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(SceneFiles, EverySceneInScenesDirLoads) {
  int count = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(kScenes)) {
    if (entry.path().extension() != ".toml") continue;
    ++count;
    try {
      const Scene s = load_scene_file(entry.path().string());
      EXPECT_FALSE(s.name.empty()) << entry.path();
      EXPECT_GT(s.domain.res.volume(), 0) << entry.path();
    } catch (const InputError& e) {
      ADD_FAILURE() << e.what();
    }
  }
  EXPECT_GE(count, 4);  // default, dam_break, pour, air_pocket at least
}

TEST(SceneFiles, BuiltinDefaultIsTheEmbeddedDefaultToml) {
  const std::string text = read_text(kScenes + "/default.toml");
  EXPECT_EQ(builtin_default_scene_text(), text) << "rebuild: the embedded copy is stale";
  const Scene b = builtin_default_scene();
  const Scene f = load_scene_file(kScenes + "/default.toml");
  EXPECT_EQ(b.source_file, "<builtin>");
  EXPECT_EQ(b.hash, f.hash);
  EXPECT_EQ(b.name, "default");
  EXPECT_EQ(b.domain.res, f.domain.res);
}

TEST(SceneFiles, DefaultSceneIsSmallRisingBubblesThatRendersAndCheckpoints) {
  // Issue 7: the built-in default is rising bubbles at a size that runs in minutes.
  const Scene s = builtin_default_scene();
  EXPECT_LE(int64_t(s.domain.res.x) * s.domain.res.y * s.domain.res.z, 32 * 64 * 32);
  EXPECT_TRUE(s.solver.particle_level_set);
  EXPECT_TRUE(s.bubbles.enabled);
  ASSERT_FALSE(s.bubbles.system.emitters.empty());
  EXPECT_TRUE(s.render.enabled);
  EXPECT_GT(s.output.checkpoint_every, 0);
  ASSERT_EQ(s.water.size(), 1u);
  // Calm water over the whole floor, the emitter near the floor inside it.
  const Shape& w = s.water[0];
  EXPECT_EQ(w.kind, Shape::Kind::Box);
  EXPECT_FLOAT_EQ(w.a.y, s.domain.min.y);
  const auto& e = s.bubbles.system.emitters[0];
  EXPECT_LT(e.hi.y, 0.1f * (w.b.y - w.a.y));
}

TEST(SceneFiles, DamBreakIsAnOpenTopTankWithAnAby2AColumn) {
  // Open top: with a closed lid the splash hangs from it (docs/design.md, Known limits).
  const Scene s = load_scene_file(kScenes + "/dam_break.toml");
  for (int n = 0; n < 6; ++n)
    EXPECT_EQ(s.domain.walls[size_t(n)], n == wall_index(1, 1) ? WallType::Open : WallType::Closed) << n;
  EXPECT_FALSE(s.domain.slab());
  ASSERT_EQ(s.water.size(), 1u);
  const Shape& w = s.water[0];
  EXPECT_FLOAT_EQ(w.b.y - w.a.y, 2.0f * (w.b.x - w.a.x));
  EXPECT_FLOAT_EQ(w.a.x, s.domain.min.x);
  EXPECT_FLOAT_EQ(w.b.z - w.a.z, s.domain.max.z - s.domain.min.z);  // spans the depth
}

TEST(SceneFiles, PourHasATimedDownwardSourceAndAnObstacle) {
  const Scene s = load_scene_file(kScenes + "/pour.toml");
  ASSERT_EQ(s.sources.size(), 1u);
  EXPECT_LT(s.sources[0].velocity.y, 0.0f);
  EXPECT_GT(s.sources[0].velocity.x, 0.0f);
  EXPECT_GE(s.sources[0].end, 2.0f);
  EXPECT_LE(s.sources[0].end, 3.0f);
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_NE(s.obstacles[0].kind, Shape::Kind::Box);
  EXPECT_EQ(s.domain.walls[size_t(wall_index(1, 1))], WallType::Open);
  // The spout sits above the obstacle's top, inside the domain.
  EXPECT_GT(s.sources[0].region.a.y, s.obstacles[0].a.y + s.obstacles[0].radius);
}

TEST(SceneFiles, AirPocketIsATwoPhaseSealedTankWithASubmergedBubble) {
  const Scene s = load_scene_file(kScenes + "/air_pocket.toml");
  EXPECT_EQ(s.name, "air_pocket");
  EXPECT_EQ(s.solver.model, FluidModel::TwoPhase);
  for (int n = 0; n < 6; ++n) EXPECT_EQ(s.domain.walls[size_t(n)], WallType::Closed) << n;
  EXPECT_EQ(s.domain.res, Vec3i(32, 48, 32));
  EXPECT_FLOAT_EQ(s.domain.dx, 0.01f);
  // Physical water and air (20 C): the values the comments promise.
  EXPECT_FLOAT_EQ(s.solver.density, 1000.0f);
  EXPECT_FLOAT_EQ(s.solver.air_density, 1.2f);
  EXPECT_FLOAT_EQ(s.solver.viscosity, 0.0f);  // large scale: off (scene comment)
  EXPECT_FLOAT_EQ(s.solver.air_viscosity, 0.0f);
  EXPECT_FLOAT_EQ(s.solver.surface_tension, 0.0f);
  EXPECT_TRUE(s.solver.volume_correction);
  EXPECT_TRUE(s.solver.particle_level_set);
  EXPECT_EQ(s.solver.advection, AdvectionScheme::MacCormack);
  EXPECT_FLOAT_EQ(s.solver.cfl, 0.5f);
  EXPECT_EQ(s.output.frames, 24);
  EXPECT_FLOAT_EQ(s.output.fps, 24.0f);
  // One water box spanning the tank below y = 0.36 m, with air above it.
  ASSERT_EQ(s.water.size(), 1u);
  const Shape& w = s.water[0];
  EXPECT_EQ(w.kind, Shape::Kind::Box);
  EXPECT_FLOAT_EQ(w.b.y, 0.36f);
  EXPECT_LT(w.b.y, s.domain.max.y);
  for (int a : {0, 2}) {
    EXPECT_FLOAT_EQ(w.a[a], s.domain.min[a]) << a;
    EXPECT_FLOAT_EQ(w.b[a], s.domain.max[a]) << a;
  }
  // One air sphere wholly inside the water, clear of the floor, walls and surface by
  // at least a few cells so the level set resolves the water around it.
  ASSERT_EQ(s.air.size(), 1u);
  const Shape& b = s.air[0];
  EXPECT_EQ(b.kind, Shape::Kind::Sphere);
  EXPECT_FLOAT_EQ(b.radius, 0.06f);
  const float margin = 3.0f * s.domain.dx;
  for (int a = 0; a < 3; ++a) {
    EXPECT_GE(b.a[a] - b.radius, w.a[a] + margin) << a;
    EXPECT_LE(b.a[a] + b.radius, w.b[a] - margin) << a;
  }
  // 18 cm of water above the bubble's top.
  EXPECT_NEAR(w.b.y - (b.a.y + b.radius), 0.18f, 1e-6f);
}

TEST(SceneFiles, StillBubblesIsARenderedPoolWithACloudSurfaceBubblesAndAMergedPair) {
  const Scene s = load_scene_file(kScenes + "/still_bubbles.toml");
  EXPECT_TRUE(s.render.enabled);
  EXPECT_EQ(s.render.camera.width, 640);
  EXPECT_EQ(s.render.camera.height, 360);
  EXPECT_EQ(s.render.spp, 16);
  EXPECT_EQ(s.render.environment.kind, EnvironmentSettings::Kind::Sky);
  EXPECT_TRUE(s.still.floor);
  EXPECT_TRUE(s.still.floor_checker);
  EXPECT_LE(s.still.floor_y, s.domain.min.y);
  // One water box with at least one cell of air between it and every domain face, so the
  // sampled level set closes it (the renderer's lattice ends at the cell centres).
  ASSERT_EQ(s.water.size(), 1u);
  const Shape& w = s.water[0];
  ASSERT_EQ(w.kind, Shape::Kind::Box);
  for (int a = 0; a < 3; ++a) {
    EXPECT_GE(w.a[a] - s.domain.min[a], s.domain.dx * 0.999f) << a;
    EXPECT_GE(s.domain.max[a] - w.b[a], s.domain.dx * 0.999f) << a;
  }
  // A few hundred cloud bubbles, wholly under water.
  ASSERT_EQ(s.still.clouds.size(), 1u);
  const StillBubbleCloud& c = s.still.clouds[0];
  EXPECT_GE(c.count, 100);
  EXPECT_LE(c.count, 1000);
  for (int a = 0; a < 3; ++a) {
    EXPECT_GE(c.min[a] - c.radius_max, w.a[a]) << a;
    EXPECT_LE(c.max[a] + c.radius_max, w.b[a]) << a;
  }
  // Bubbles crossing the surface, and an overlapping pair under water.
  int crossing = 0, overlapping = 0;
  const auto& b = s.still.bubbles;
  for (size_t i = 0; i < b.size(); ++i) {
    crossing += std::fabs(b[i].center.y - w.b.y) < b[i].radius;
    for (size_t j = i + 1; j < b.size(); ++j)
      overlapping += length(b[i].center - b[j].center) < b[i].radius + b[j].radius &&
                     b[i].center.y + b[i].radius < w.b.y && b[j].center.y + b[j].radius < w.b.y;
  }
  EXPECT_GE(crossing, 2);
  EXPECT_GE(overlapping, 1);
  // The camera frames the pool: all 8 corners in front of it and inside the image.
  const CameraSettings& cam = s.render.camera;
  const Vec3f fwd = normalize(cam.target - cam.eye);
  const Vec3f right = normalize(cross(fwd, cam.up));
  const Vec3f up = cross(right, fwd);
  const double ty = std::tan(0.5 * double(cam.fov_y_deg) * M_PI / 180.0);
  const double tx = ty * double(cam.width) / double(cam.height);
  for (int n = 0; n < 8; ++n) {
    const Vec3f p((n & 1) ? w.b.x : w.a.x, (n & 2) ? w.b.y : w.a.y, (n & 4) ? w.b.z : w.a.z);
    const Vec3f q = p - cam.eye;
    const double depth = dot(q, fwd);
    ASSERT_GT(depth, 0.0) << n;
    EXPECT_LT(std::fabs(dot(q, up)) / depth, ty) << n;
    EXPECT_LT(std::fabs(dot(q, right)) / depth, tx) << n;
  }
}

}  // namespace
}  // namespace bubbles
