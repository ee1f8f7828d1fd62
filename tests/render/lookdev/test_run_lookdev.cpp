// run_lookdev end to end on a tiny frame: files written, the scene built once, bubbles
// and environment rebuilt only when their settings change, exposure after rendering.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include <unistd.h>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>
#pragma GCC diagnostic pop

#include "render/lookdev/lookdev.h"

namespace bubbles::render {
namespace {

// A water ball of radius 0.3 m at the centre of a unit box (16^3 cells) with a bubble
// inside it and one crossing its front surface (z = 0.8, towards the camera), which the
// primary rays see as an opening lined by bubble wall.
RenderFrame tiny_frame() {
  RenderFrame f;
  f.water.grid.res = Vec3i(16, 16, 16);
  f.water.grid.dx = 1.0f / 16.0f;
  f.water.grid.origin = Vec3f(0.0f);
  f.water.phi = Array3f(f.water.grid.res);
  const Vec3f c(0.5f, 0.5f, 0.5f);
  for (int k = 0; k < 16; ++k)
    for (int j = 0; j < 16; ++j)
      for (int i = 0; i < 16; ++i) f.water.phi(i, j, k) = length(f.water.grid.cell_center(i, j, k) - c) - 0.3f;
  f.add_bubble(Vec3f(0.5f, 0.5f, 0.55f), 0.1f);
  f.add_bubble(Vec3f(0.5f, 0.5f, 0.78f), 0.06f);
  return f;
}

RenderSettings tiny_settings() {
  RenderSettings s;
  s.camera.width = 32;
  s.camera.height = 24;
  s.spp = 2;
  s.max_depth = 8;
  s.environment.kind = EnvironmentSettings::Kind::Sky;
  return s;
}

struct Png {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;
};
Png read_png(const std::string& path) {
  Png p;
  int n = 0;
  unsigned char* data = stbi_load(path.c_str(), &p.width, &p.height, &n, 3);
  if (data) {
    p.rgb.assign(data, data + 3 * std::size_t(p.width) * std::size_t(p.height));
    stbi_image_free(data);
  }
  return p;
}

// A new empty folder under the temp dir, unique to this process (builds may test at once).
std::filesystem::path fresh_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  return d;
}

TEST(RunLookdev, TwoByTwoWritesFourImagesAndSheetFromOneScene) {
  const RenderFrame frame = tiny_frame();
  const RenderSettings base = tiny_settings();
  const auto dir = fresh_dir("bubbles_lookdev_2x2");
  std::vector<Image> renders(4);
  LookdevOptions opt;
  opt.on_render = [&](std::size_t i, const Image& img) { renders.at(i) = img; };
  const std::vector<LookdevVary> vary = {parse_vary("exposure=0,2"), parse_vary("bubble_radius_scale=1,1.5")};
  const LookdevResult r = run_lookdev(frame, base, vary, dir.string(), opt);

  ASSERT_EQ(r.images.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(r.images[i], (dir / lookdev_image_name(i)).string());
    const Png p = read_png(r.images[i]);
    EXPECT_EQ(p.width, 32) << r.images[i];
    EXPECT_EQ(p.height, 24) << r.images[i];
  }
  EXPECT_EQ(r.labels[1], "exposure=0, bubble_radius_scale=1.5");
  EXPECT_EQ(r.contact_sheet, (dir / "contact_sheet.png").string());
  const Png sheet = read_png(r.contact_sheet);
  EXPECT_EQ(sheet.width, 2 * 32 + 3 * 4);  // two columns (values of the last flag), padding 4
  EXPECT_GT(sheet.height, 2 * 24 + 3 * 4);  // two rows plus label strips

  // One scene; radius scale 1 -> 1.5 -> 1 -> 1.5 is three bubble rebuilds; one sky.
  EXPECT_EQ(r.scene_builds, 1);
  EXPECT_EQ(r.bubble_updates, 3);
  EXPECT_EQ(r.environment_builds, 1);
  EXPECT_EQ(r.renders, 4);
  EXPECT_GT(r.render_seconds, 0.0);

  // Variants 0 and 2 (and 1 and 3) differ only in exposure and were rendered separately:
  // the same radiance bit for bit (same seed, deterministic), different PNG pixels.
  for (std::size_t a : {0u, 1u}) {
    ASSERT_EQ(renders[a].beauty.size(), 32u * 24u);
    EXPECT_EQ(renders[a].beauty, renders[a + 2].beauty) << a;
    EXPECT_NE(read_png(r.images[a]).rgb, read_png(r.images[a + 2]).rgb) << a;
  }
  // The larger surface-crossing bubble opens the surface wider: more primary rays see
  // bubble wall (mask 2).
  auto walls = [](const Image& img) { return std::count(img.mask.begin(), img.mask.end(), uint8_t(2)); };
  EXPECT_GT(walls(renders[0]), 0);
  EXPECT_GT(walls(renders[1]), walls(renders[0]));
  std::filesystem::remove_all(dir);
}

TEST(RunLookdev, ExposureAsFastestFlagReusesTheRender) {
  const RenderFrame frame = tiny_frame();
  const auto dir = fresh_dir("bubbles_lookdev_exposure");
  const LookdevResult r =
      run_lookdev(frame, tiny_settings(), {parse_vary("ior=1.333,1.5"), parse_vary("exposure=-1,1")}, dir.string());
  EXPECT_EQ(r.images.size(), 4u);
  EXPECT_EQ(r.renders, 2);
  EXPECT_EQ(r.bubble_updates, 0);
  EXPECT_EQ(r.environment_builds, 1);
  EXPECT_NE(read_png(r.images[0]).rgb, read_png(r.images[1]).rgb);
  std::filesystem::remove_all(dir);
}

TEST(RunLookdev, EnvironmentRebuiltOnlyWhenItsSettingsChange) {
  const RenderFrame frame = tiny_frame();
  const auto dir = fresh_dir("bubbles_lookdev_env");
  // environment slowest, spp fastest: sky, sky, uniform, uniform -> two builds.
  const LookdevResult r =
      run_lookdev(frame, tiny_settings(), {parse_vary("environment=sky,uniform"), parse_vary("spp=1,2")}, dir.string());
  EXPECT_EQ(r.environment_builds, 2);
  EXPECT_EQ(r.renders, 4);
  EXPECT_TRUE(std::filesystem::exists(r.contact_sheet));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace bubbles::render
