// The render sections of a scene ([render], [camera], [environment], [light], [floor],
// [[bubble]], [[bubble_cloud]]): every key read back as written, defaults equal to the
// structs' (render_settings.h), the auto-framed camera, and malformed sections rejected
// with the file, line, dotted key and allowed range (exit code 2: InputError).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include "sim/core/error.h"
#include "tests/scene/bad_scene.h"
#include "sim/scene/scene_loader.h"
#include "sim/scene/scene_schema.h"
#include "sim/scene/scene_sections.h"

namespace bubbles {
namespace {

const std::string& kBase = testing::kBaseScene;  // 8 lines; cases append from line 9

void expect_vec(const Vec3f& got, const Vec3f& want, float tol = 0.0f) {
  EXPECT_NEAR(got.x, want.x, tol);
  EXPECT_NEAR(got.y, want.y, tol);
  EXPECT_NEAR(got.z, want.z, tol);
}

TEST(RenderSections, AbsentSectionsTakeTheStructDefaultsAndStayOff) {
  const std::string text = "[scene]\nseed = 77\n" + kBase;
  const Scene s = load_scene_text(text, "t.toml");
  const RenderSettings d{};
  const StillFrameSettings st{};
  EXPECT_FALSE(s.render.enabled);
  EXPECT_FALSE(s.render.area_light.enabled);
  EXPECT_FALSE(s.still.floor);
  EXPECT_TRUE(s.still.bubbles.empty());
  EXPECT_TRUE(s.still.clouds.empty());
  EXPECT_EQ(s.still.obstacles, st.obstacles);
  EXPECT_EQ(s.render.seed, 77u);  // the scene seed
  EXPECT_EQ(s.render.spp, d.spp);
  EXPECT_EQ(s.render.max_depth, d.max_depth);
  EXPECT_EQ(s.render.rr_depth, d.rr_depth);
  EXPECT_EQ(s.render.exposure, d.exposure);
  EXPECT_EQ(s.render.bubble_radius_scale, d.bubble_radius_scale);
  EXPECT_EQ(s.render.tile_size, d.tile_size);
  EXPECT_EQ(s.render.camera.width, d.camera.width);
  EXPECT_EQ(s.render.camera.height, d.camera.height);
  EXPECT_EQ(s.render.camera.fov_y_deg, d.camera.fov_y_deg);
  expect_vec(s.render.camera.up, d.camera.up);
  EXPECT_EQ(s.render.water.ior, d.water.ior);
  EXPECT_EQ(s.render.water.bubble_ior, d.water.ior);
  expect_vec(s.render.water.absorption, d.water.absorption);
  EXPECT_EQ(s.render.water.absorption_scale, d.water.absorption_scale);
  EXPECT_EQ(s.render.water.roughness, d.water.roughness);
  EXPECT_EQ(s.render.water.bubble_roughness, d.water.bubble_roughness);
  const EnvironmentSettings& e = s.render.environment;
  EXPECT_EQ(e.kind, d.environment.kind);
  expect_vec(e.sky_zenith, d.environment.sky_zenith);
  expect_vec(e.sky_horizon, d.environment.sky_horizon);
  expect_vec(e.ground, d.environment.ground);
  expect_vec(e.sun_direction, d.environment.sun_direction);
  expect_vec(e.sun_radiance, d.environment.sun_radiance);
  EXPECT_EQ(e.sun_angular_radius_deg, d.environment.sun_angular_radius_deg);
  EXPECT_EQ(e.intensity, d.environment.intensity);
  EXPECT_TRUE(e.hdr_path.empty());
  // No [camera]: auto-framed on the domain centre.
  expect_vec(s.render.camera.target, Vec3f(0.5f, 0.25f, 0.25f));
}

TEST(RenderSections, RenderKeysReadBackAsWritten) {
  const Scene s = load_scene_text(kBase +
                                      "[render]\nwidth = 320\nheight = 200\nspp = 64\nmax_depth = 12\nrr_depth = 3\n"
                                      "exposure = -1.5\nbubble_radius_scale = 2.5\ntile_size = 32\nior = 1.5\n"
                                      "bubble_ior = 1.1\nabsorption = [1, 2, 3]\nabsorption_scale = 4\n"
                                      "roughness = 0.25\nbubble_roughness = 0.125\nobstacles = false\n",
                                  "t.toml");
  const RenderSettings& r = s.render;
  EXPECT_TRUE(r.enabled);
  EXPECT_EQ(r.camera.width, 320);
  EXPECT_EQ(r.camera.height, 200);
  EXPECT_EQ(r.spp, 64);
  EXPECT_EQ(r.max_depth, 12);
  EXPECT_EQ(r.rr_depth, 3);
  EXPECT_EQ(r.exposure, -1.5f);
  EXPECT_EQ(r.bubble_radius_scale, 2.5f);
  EXPECT_EQ(r.tile_size, 32);
  EXPECT_EQ(r.water.ior, 1.5f);
  EXPECT_EQ(r.water.bubble_ior, 1.1f);
  expect_vec(r.water.absorption, Vec3f(1, 2, 3));
  EXPECT_EQ(r.water.absorption_scale, 4.0f);
  EXPECT_EQ(r.water.roughness, 0.25f);
  EXPECT_EQ(r.water.bubble_roughness, 0.125f);
  EXPECT_FALSE(s.still.obstacles);
}

TEST(RenderSections, EmptyRenderTableTurnsRenderingOnAndEnabledFalseTurnsItOff) {
  EXPECT_TRUE(load_scene_text(kBase + "[render]\n", "t.toml").render.enabled);
  EXPECT_FALSE(load_scene_text(kBase + "[render]\nenabled = false\n", "t.toml").render.enabled);
}

TEST(RenderSections, BubbleIorDefaultsToTheWrittenIor) {
  const Scene s = load_scene_text(kBase + "[render]\nior = 1.4\n", "t.toml");
  EXPECT_EQ(s.render.water.bubble_ior, 1.4f);
}

TEST(RenderSections, CameraKeysReadBackAsWritten) {
  const Scene s = load_scene_text(kBase + "[camera]\neye = [1, 2, 3]\ntarget = [0.5, 0.1, 0.2]\nup = [0, 0, 1]\n"
                                          "fov = 55\n",
                                  "t.toml");
  const CameraSettings& c = s.render.camera;
  expect_vec(c.eye, Vec3f(1, 2, 3));
  expect_vec(c.target, Vec3f(0.5f, 0.1f, 0.2f));
  expect_vec(c.up, Vec3f(0, 0, 1));
  EXPECT_EQ(c.fov_y_deg, 55.0f);
}

// Tangents of the largest vertical and horizontal angles (from the view axis) at which the
// 8 corners of the box are seen from the camera, computed from eye/target/up alone.
std::pair<double, double> corner_tangents(const CameraSettings& c, const Vec3f& lo, const Vec3f& hi) {
  const Vec3f fwd = normalize(c.target - c.eye);
  const Vec3f right = normalize(cross(fwd, c.up));
  const Vec3f up = cross(right, fwd);
  double ty = 0, tx = 0;
  for (int n = 0; n < 8; ++n) {
    const Vec3f p((n & 1) ? hi.x : lo.x, (n & 2) ? hi.y : lo.y, (n & 4) ? hi.z : lo.z);
    const Vec3f q = p - c.eye;
    const double depth = dot(q, fwd);
    EXPECT_GT(depth, 0.0);
    ty = std::max(ty, std::fabs(dot(q, up)) / depth);
    tx = std::max(tx, std::fabs(dot(q, right)) / depth);
  }
  return {ty, tx};
}

TEST(RenderSections, AutoFramedCameraFitsTheDomainTightlyFromAboveAndInFront) {
  // Wide image (the vertical fov binds) and tall image (the horizontal one binds).
  for (const char* size : {"width = 640\nheight = 360\n", "width = 100\nheight = 400\n"}) {
    const Scene s = load_scene_text(kBase + "[render]\n" + size + "[camera]\nfov = 30\n", "t.toml");
    const CameraSettings& c = s.render.camera;
    const DomainDesc& d = s.domain;
    expect_vec(c.target, (d.min + d.max) * 0.5f);
    // From +z, 15 degrees above the target.
    const Vec3f back = normalize(c.eye - c.target);
    EXPECT_NEAR(back.x, 0.0f, 1e-6f);
    EXPECT_NEAR(std::asin(back.y) * 180.0 / M_PI, 15.0, 1e-4);
    EXPECT_GT(back.z, 0.0f);
    const auto [ty, tx] = corner_tangents(c, d.min, d.max);
    const double half = 0.95 * std::tan(0.5 * 30.0 * M_PI / 180.0);
    const double aspect = double(c.width) / double(c.height);
    // Inside both, and touching the binding one (float eye: 1e-5 relative).
    EXPECT_LE(ty, half * (1 + 1e-5)) << size;
    EXPECT_LE(tx, half * aspect * (1 + 1e-5)) << size;
    EXPECT_NEAR(std::max(ty / half, tx / (half * aspect)), 1.0, 1e-5) << size;
  }
}

TEST(RenderSections, AutoFramingKeepsAWrittenTarget) {
  const Scene s = load_scene_text(kBase + "[camera]\ntarget = [0.2, 0.1, 0.3]\n", "t.toml");
  expect_vec(s.render.camera.target, Vec3f(0.2f, 0.1f, 0.3f));
  const auto [ty, tx] = corner_tangents(s.render.camera, s.domain.min, s.domain.max);
  EXPECT_LE(ty, 0.95 * std::tan(20.0 * M_PI / 180.0) * (1 + 1e-5));
  EXPECT_GT(tx, 0.0);
}

TEST(RenderSections, EnvironmentKeysReadBackAsWritten) {
  const Scene s = load_scene_text(kBase + "[environment]\nkind = \"uniform\"\ncolor = [0.5, 0.25, 2]\n"
                                          "intensity = 3\nrotation = -90\nzenith = [1, 2, 3]\nhorizon = [4, 5, 6]\n"
                                          "ground = [0.1, 0.2, 0.3]\nsun_direction = [0, 1, 0]\n"
                                          "sun_angular_radius = 0.5\nsun_radiance = [100, 90, 80]\n",
                                  "t.toml");
  const EnvironmentSettings& e = s.render.environment;
  EXPECT_EQ(e.kind, EnvironmentSettings::Kind::Uniform);
  expect_vec(e.color, Vec3f(0.5f, 0.25f, 2.0f));
  EXPECT_EQ(e.intensity, 3.0f);
  EXPECT_EQ(e.rotation_deg, -90.0f);
  expect_vec(e.sky_zenith, Vec3f(1, 2, 3));
  expect_vec(e.sky_horizon, Vec3f(4, 5, 6));
  expect_vec(e.ground, Vec3f(0.1f, 0.2f, 0.3f));
  expect_vec(e.sun_direction, Vec3f(0, 1, 0));
  EXPECT_EQ(e.sun_angular_radius_deg, 0.5f);
  expect_vec(e.sun_radiance, Vec3f(100, 90, 80));
}

// A scratch folder under the build tree, removed at the end of the test.
struct ScratchDir {
  std::filesystem::path path;
  explicit ScratchDir(const std::string& name)
      : path(std::filesystem::path(BUBBLES_BINARY_DIR) / "test_scratch" / name) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path / "maps");
  }
  ~ScratchDir() { std::filesystem::remove_all(path); }
};

TEST(RenderSections, HdrFileIsResolvedAgainstTheSceneFilesFolder) {
  ScratchDir dir("render_sections_hdr");
  std::ofstream(dir.path / "maps" / "sky.hdr") << "#?RADIANCE\n";
  const std::string scene_file = (dir.path / "scene.toml").string();
  std::ofstream(scene_file) << kBase << "[environment]\nkind = \"hdr\"\nfile = \"maps/sky.hdr\"\n";
  const Scene s = load_scene_file(scene_file);
  EXPECT_EQ(s.render.environment.kind, EnvironmentSettings::Kind::Hdr);
  EXPECT_TRUE(std::filesystem::equivalent(s.render.environment.hdr_path, dir.path / "maps" / "sky.hdr"))
      << s.render.environment.hdr_path;

  // The same relative name next to a scene in another folder does not exist there.
  const std::string other = (dir.path / "maps" / "scene.toml").string();
  std::ofstream(other) << kBase << "[environment]\nkind = \"hdr\"\nfile = \"maps/sky.hdr\"\n";
  try {
    load_scene_file(other);
    FAIL() << "missing hdr accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "environment.file");
    EXPECT_EQ(e.line(), 11);
    EXPECT_NE(std::string(e.what()).find("maps/maps/sky.hdr"), std::string::npos) << e.what();
  }
}

TEST(RenderSections, LightKeysReadBackAndWritingTheTableTurnsItOn) {
  const Scene s = load_scene_text(kBase + "[light]\ncorner = [0.1, 2, 0.2]\nedge_u = [0.5, 0, 0]\n"
                                          "edge_v = [0, 0, -0.25]\nradiance = [7, 8, 9]\n",
                                  "t.toml");
  const AreaLightSettings& l = s.render.area_light;
  EXPECT_TRUE(l.enabled);
  expect_vec(l.corner, Vec3f(0.1f, 2, 0.2f));
  expect_vec(l.edge_u, Vec3f(0.5f, 0, 0));
  expect_vec(l.edge_v, Vec3f(0, 0, -0.25f));
  expect_vec(l.radiance, Vec3f(7, 8, 9));
  EXPECT_FALSE(load_scene_text(kBase + "[light]\nenabled = false\n", "t.toml").render.area_light.enabled);
}

TEST(RenderSections, FloorKeysReadBackAndYDefaultsToTheDomainBottom) {
  const Scene s = load_scene_text(kBase + "[floor]\ny = -0.01\nalbedo = [0.2, 0.3, 0.4]\nchecker = false\n"
                                          "checker_size = 0.1\n",
                                  "t.toml");
  EXPECT_TRUE(s.still.floor);
  EXPECT_EQ(s.still.floor_y, -0.01f);
  expect_vec(s.still.floor_albedo, Vec3f(0.2f, 0.3f, 0.4f));
  EXPECT_FALSE(s.still.floor_checker);
  EXPECT_EQ(s.still.floor_checker_size, 0.1f);
  const Scene d = load_scene_text(kBase + "[floor]\n", "t.toml");
  EXPECT_TRUE(d.still.floor);
  EXPECT_EQ(d.still.floor_y, d.domain.min.y);
  EXPECT_EQ(d.still.floor_checker, StillFrameSettings{}.floor_checker);
}

TEST(RenderSections, BubblesAndCloudsReadBackInFileOrder) {
  const Scene s = load_scene_text(kBase + "[[bubble]]\ncenter = [0.1, 0.2, 0.3]\nradius = 0.02\n"
                                          "[[bubble_cloud]]\nmin = [0, 0, 0]\nmax = [0.5, 0.2, 0.5]\ncount = 300\n"
                                          "radius_min = 0.001\nradius_max = 0.004\n"
                                          "[[bubble]]\ncenter = [0.4, 0.25, 0.3]\nradius = 1\n",
                                  "t.toml");
  ASSERT_EQ(s.still.bubbles.size(), 2u);
  expect_vec(s.still.bubbles[0].center, Vec3f(0.1f, 0.2f, 0.3f));
  EXPECT_EQ(s.still.bubbles[0].radius, 0.02f);
  EXPECT_EQ(s.still.bubbles[1].radius, 1.0f);  // the domain's largest extent is allowed
  ASSERT_EQ(s.still.clouds.size(), 1u);
  const StillBubbleCloud& c = s.still.clouds[0];
  expect_vec(c.min, Vec3f(0, 0, 0));
  expect_vec(c.max, Vec3f(0.5f, 0.2f, 0.5f));
  EXPECT_EQ(c.count, 300);
  EXPECT_EQ(c.radius_min, 0.001f);
  EXPECT_EQ(c.radius_max, 0.004f);
}

TEST(RenderSections, EveryDocumentedRangeIsEnforcedAtItsBounds) {
  // As SceneSchema.EveryDocumentedRangeIsEnforcedAtItsBounds, for the render sections'
  // single tables: just outside a bound is rejected naming the key, on a closed bound
  // accepted. floor.y's upper bound is cut by the cross-key rule y <= domain min.y.
  const int checked = testing::check_documented_ranges(
      {"render", "camera", "environment", "light", "floor"}, kBase,
      [](const std::string& section, const std::string& key, int side) {
        return section == "floor" && key == "y" && side == 1;
      });
  EXPECT_GE(checked, 30);
}

// ---- Malformed render sections ----

using testing::BadScene;

class MalformedRenderSection : public ::testing::TestWithParam<BadScene> {};

TEST_P(MalformedRenderSection, IsRejectedWithFileLineKeyAndAllowedRange) { testing::expect_rejected(GetParam()); }

const BadScene kBad[] = {
    // [render]
    {"RenderUnknownKey", kBase + "[render]\nspp = 4\nsppp = 8\n", "render.sppp", 11, "width, height, spp",
     "did you mean 'spp'?"},
    {"RenderSppZero", kBase + "[render]\nspp = 0\n", "render.spp", 10, "integer 1 to 1000000", "0 is out of range"},
    {"RenderIorBelowOne", kBase + "[render]\nior = 0.9\n", "render.ior", 10, "1 to 4", "out of range"},
    {"RenderAbsorptionNegative", kBase + "[render]\nabsorption = [0.1, -1, 0]\n", "render.absorption", 10,
     "each 0 to 1000000 1/m", "y = -1 is out of range"},
    {"RenderTooManyPixels", kBase + "[render]\nwidth = 16384\nheight = 16384\n", "render.height", 11,
     "width * height <= 67108864 pixels", "268435456 pixels"},
    // [camera]
    {"CameraUnknownKey", kBase + "[camera]\nfovy = 30\n", "camera.fovy", 10, "eye, target, up, fov",
     "did you mean 'fov'?"},
    {"CameraFov180", kBase + "[camera]\nfov = 180\n", "camera.fov", 10, "> 0 and < 180 deg", "out of range"},
    {"CameraEyeIsTarget", kBase + "[camera]\neye = [1, 1, 1]\ntarget = [1, 1, 1]\n", "camera.eye", 10,
     "a point other than camera.target", "is the same point as target"},
    {"CameraUpAlongView", kBase + "[camera]\neye = [0, 2, 0]\ntarget = [0, 0, 0]\n", "camera.up", 9,
     "not parallel to target - eye = [0, -2, 0]", "is parallel to the view direction"},
    {"CameraUpZero", kBase + "[camera]\nup = [0, 0, 0]\n", "camera.up", 10, "non-zero", "has no direction"},
    // [environment]
    {"EnvironmentUnknownKey", kBase + "[environment]\ncolour = [1, 1, 1]\n", "environment.colour", 10,
     "kind, color, file", "did you mean 'color'?"},
    {"EnvironmentUnknownKind", kBase + "[environment]\nkind = \"hdri\"\n", "environment.kind", 10,
     "\"sky\", \"uniform\" or \"hdr\"", "not a known choice"},
    {"EnvironmentRotationTooLarge", kBase + "[environment]\nrotation = 400\n", "environment.rotation", 10,
     "-360 to 360 deg", "400 is out of range"},
    {"EnvironmentHdrWithoutFile", kBase + "[environment]\nkind = \"hdr\"\n", "environment.file", 9,
     "existing image file, relative to the scene file's folder", "is required with kind = \"hdr\""},
    {"EnvironmentFileWithSky", kBase + "[environment]\nkind = \"sky\"\nfile = \"a.hdr\"\n", "environment.file", 11,
     "absent unless kind = \"hdr\"", "only used with kind = \"hdr\""},
    {"EnvironmentHdrFileMissing", kBase + "[environment]\nkind = \"hdr\"\nfile = \"no_such_sky.hdr\"\n",
     "environment.file", 11, "existing image file", "no such image file: no_such_sky.hdr"},
    {"EnvironmentSunWithoutDirection", kBase + "[environment]\nsun_direction = [0, 0, 0]\n",
     "environment.sun_direction", 10, "sun_angular_radius = 0", "has no direction"},
    // [light]
    {"LightUnknownKey", kBase + "[light]\nradiant = [1, 1, 1]\n", "light.radiant", 10, "corner, edge_u",
     "did you mean 'radiance'?"},
    {"LightNegativeRadiance", kBase + "[light]\nradiance = [1, -1, 1]\n", "light.radiance", 10,
     "each 0 to 1000000000", "y = -1 is out of range"},
    {"LightParallelEdges", kBase + "[light]\nedge_u = [1, 0, 0]\nedge_v = [-2, 0, 0]\n", "light.edge_v", 11,
     "not parallel to edge_u [1, 0, 0] m", "the light has no area"},
    {"LightZeroEdge", kBase + "[light]\nedge_u = [0, 0, 0]\n", "light.edge_u", 10, "non-zero", "is not an edge"},
    // [floor]
    {"FloorUnknownKey", kBase + "[floor]\nheight = -1\n", "floor.height", 10, "enabled, y, albedo",
     "unknown key in [floor]"},
    {"FloorCheckerSizeZero", kBase + "[floor]\nchecker_size = 0\n", "floor.checker_size", 10, "> 0 and <= 10000 m",
     "0 is out of range"},
    {"FloorAlbedoAboveOne", kBase + "[floor]\nalbedo = [0.5, 0.5, 1.5]\n", "floor.albedo", 10, "each 0 to 1",
     "z = 1.5 is out of range"},
    {"FloorAboveDomainBottom", kBase + "[floor]\ny = 0.1\n", "floor.y", 10, "<= domain min.y (0 m)",
     "is above the domain's bottom"},
    // [[bubble]]
    {"BubbleUnknownKey", kBase + "[[bubble]]\ncentre = [0, 0, 0]\nradius = 0.1\n", "bubble[0].centre", 10,
     "center, radius", "did you mean 'center'?"},
    {"BubbleMissingCenter", kBase + "[[bubble]]\nradius = 0.1\n", "bubble[0].center", 9, "[x, y, z]",
     "is required in [[bubble]]"},
    {"BubbleRadiusZero", kBase + "[[bubble]]\ncenter = [0, 0, 0]\nradius = 0\n", "bubble[0].radius", 11,
     "> 0 and <= 10000 m", "0 is out of range"},
    {"BubbleLargerThanDomain", kBase + "[[bubble]]\ncenter = [0, 0, 0]\nradius = 0.1\n[[bubble]]\n"
                                       "center = [0, 0, 0]\nradius = 1.5\n",
     "bubble[1].radius", 14, "<= 1 m (the domain's largest extent)", "is larger than the domain"},
    // [[bubble_cloud]]
    {"CloudUnknownKey", kBase + "[[bubble_cloud]]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\ncount = 5\nradius_min = 0.1\n"
                                "radius_max = 0.2\nradii = 3\n",
     "bubble_cloud[0].radii", 15, "min, max, count", "unknown key in [[bubble_cloud]]"},
    {"CloudCountZero", kBase + "[[bubble_cloud]]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\ncount = 0\nradius_min = 0.1\n"
                               "radius_max = 0.2\n",
     "bubble_cloud[0].count", 12, "integer 1 to 10000000", "0 is out of range"},
    {"CloudCountTooLarge", kBase + "[[bubble_cloud]]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\ncount = 10000001\n"
                                   "radius_min = 0.1\nradius_max = 0.2\n",
     "bubble_cloud[0].count", 12, "integer 1 to 10000000", "10000001 is out of range"},
    {"CloudEmptyBox", kBase + "[[bubble_cloud]]\nmin = [0, 0.5, 0]\nmax = [1, 0.5, 1]\ncount = 5\nradius_min = 0.1\n"
                              "radius_max = 0.2\n",
     "bubble_cloud[0].max", 11, "each component > the same component of bubble_cloud[0].min",
     "max.y = 0.5 m is not greater than min.y = 0.5 m (a bubble cloud needs a box of positive size)"},
    {"CloudRadiiReversed", kBase + "[[bubble_cloud]]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\ncount = 5\n"
                                   "radius_min = 0.2\nradius_max = 0.1\n",
     "bubble_cloud[0].radius_max", 14, ">= radius_min (0.2 m)", "radius_max = 0.1 m is less than radius_min"},
    {"CloudRadiusLargerThanDomain", kBase + "[[bubble_cloud]]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\ncount = 5\n"
                                            "radius_min = 0.2\nradius_max = 2\n",
     "bubble_cloud[0].radius_max", 14, "<= 1 m (the domain's largest extent)", "is larger than the domain"},
};

INSTANTIATE_TEST_SUITE_P(Render, MalformedRenderSection, ::testing::ValuesIn(kBad),
                         [](const ::testing::TestParamInfo<BadScene>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace bubbles
