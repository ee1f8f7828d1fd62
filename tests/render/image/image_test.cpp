// Film output: tonemap curve values, PNG and EXR round trips, error channels.
#include "render/image/image.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#include "stb_image.h"

#include "sim/core/error.h"
#include "sim/io/atomic_file.h"
#include "tests/io/test_dir.h"

namespace bubbles::render {
namespace {

using bubbles::testing::TestDir;

Image gradient_image(int w, int h) {
  Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t i = img.index(x, y);
      img.beauty[i] = Vec3f(0.01f * float(x), 0.5f + 0.1f * float(y), 3.0f + float(x * y));
      img.depth[i] = (x + y) % 5 == 0 ? std::numeric_limits<float>::infinity() : 0.123456f * float(x + 2 * y + 1);
      img.normal[i] = normalize(Vec3f(float(x) - 2.0f, 1.0f, float(y) - 1.5f));
      img.mask[i] = uint8_t((x + y) % 4);
    }
  return img;
}

TEST(Tonemap, SrgbOetfMatchesTheStandardsKnownValues) {
  // IEC 61966-2-1: 0 -> 0, 1 -> 1, the linear-segment knee 0.0031308 -> 0.04045,
  // 0.18 (mid grey) -> 0.46135, 0.5 -> 0.73536 (values of the formula to 5 digits).
  EXPECT_FLOAT_EQ(srgb_oetf(0.0f), 0.0f);
  EXPECT_NEAR(srgb_oetf(1.0f), 1.0f, 1e-6f);
  EXPECT_NEAR(srgb_oetf(0.0031308f), 0.04045f, 2e-5f);
  EXPECT_NEAR(srgb_oetf(0.18f), 0.46135f, 2e-5f);
  EXPECT_NEAR(srgb_oetf(0.5f), 0.73536f, 2e-5f);
}

TEST(Tonemap, AcesFittedMatchesNarkowiczCurve) {
  // f(1) = 2.54 / 3.16; f(0) = 0; f -> 2.51 / 2.43 > 1 for large x, clamped to 1.
  EXPECT_FLOAT_EQ(aces_fitted(0.0f), 0.0f);
  EXPECT_NEAR(aces_fitted(1.0f), 2.54f / 3.16f, 1e-6f);
  EXPECT_FLOAT_EQ(aces_fitted(1e6f), 1.0f);
}

TEST(Tonemap, IsMonotoneInRadianceAndExposure) {
  Image img(2000, 1);
  for (int x = 0; x < 2000; ++x) img.beauty[size_t(x)] = Vec3f(std::pow(10.0f, -4.0f + 0.004f * float(x)));
  const std::vector<uint8_t> px = tonemap_srgb8(img, 0.0f);
  for (int x = 1; x < 2000; ++x) ASSERT_GE(px[3 * size_t(x)], px[3 * size_t(x - 1)]) << x;
  EXPECT_EQ(px[0], 0);          // 1e-4 -> ACES ~2e-5 -> sRGB ~2.8e-4 -> 0
  EXPECT_EQ(px[3 * 1999], 255);  // ~1e4 saturates
  // +1 stop never darkens a pixel.
  const std::vector<uint8_t> brighter = tonemap_srgb8(img, 1.0f);
  for (size_t i = 0; i < px.size(); ++i) ASSERT_GE(brighter[i], px[i]);
}

TEST(Tonemap, PixelIsSrgbOfAcesOfExposedRadiance) {
  Image img(1, 1);
  img.beauty[0] = Vec3f(0.25f, 1.0f, 4.0f);
  const std::vector<uint8_t> px = tonemap_srgb8(img, 1.0f);  // x 2
  for (int c = 0; c < 3; ++c)
    EXPECT_EQ(px[size_t(c)], uint8_t(std::lround(255.0f * srgb_oetf(aces_fitted(2.0f * img.beauty[0][c])))));
  // Independent value (computed in double): 2 * 0.25 = 0.5 -> ACES
  // 0.5 (1.285) / (0.5 (1.805) + 0.14) = 0.616307 -> sRGB 0.807319 -> 205.87 -> 206.
  EXPECT_EQ(px[0], 206);
}

TEST(PngWriter, RoundTripsThroughADecoder) {
  TestDir dir;
  const Image img = gradient_image(7, 5);
  const std::vector<uint8_t> rgb = tonemap_srgb8(img, 0.0f);
  const std::string path = dir / "a.png";
  write_png(path, 7, 5, rgb);
  int w = 0, h = 0, c = 0;
  unsigned char* data = stbi_load(path.c_str(), &w, &h, &c, 3);
  ASSERT_NE(data, nullptr);
  EXPECT_EQ(w, 7);
  EXPECT_EQ(h, 5);
  EXPECT_EQ(std::vector<uint8_t>(data, data + 7 * 5 * 3), rgb);  // PNG is lossless
  stbi_image_free(data);
  EXPECT_EQ(bubbles::testing::count_files(dir.path()), 1);  // no temporary left
}

TEST(PngWriter, MissingFolderIsAWriteError) {
  TestDir dir;
  EXPECT_THROW(write_png(dir / "no/such/dir/a.png", 1, 1, {1, 2, 3}), WriteError);
}

TEST(ExrWriter, RoundTripsEveryChannel) {
  TestDir dir;
  const Image img = gradient_image(9, 4);
  const std::string path = dir / "a.exr";
  write_exr(path, img);
  EXPECT_EQ(bubbles::testing::count_files(dir.path()), 1);  // no temporary left
  const Image back = read_exr(path);
  ASSERT_EQ(back.width, 9);
  ASSERT_EQ(back.height, 4);
  for (size_t i = 0; i < img.beauty.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      // Half: 10 explicit mantissa bits, round to nearest -> relative error <= 2^-11.
      EXPECT_NEAR(back.beauty[i][c], img.beauty[i][c], std::abs(img.beauty[i][c]) * 4.9e-4f + 1e-7f);
      EXPECT_NEAR(back.normal[i][c], img.normal[i][c], 4.9e-4f);
    }
    EXPECT_EQ(back.depth[i], img.depth[i]);  // float channel: exact, +inf kept
    EXPECT_EQ(back.mask[i], img.mask[i]);
  }
}

TEST(ExrWriter, MissingFolderIsAWriteError) {
  TestDir dir;
  EXPECT_THROW(write_exr(dir / "no/such/dir/a.exr", gradient_image(2, 2)), WriteError);
}

TEST(ExrReader, MissingOrForeignFileIsAnInputError) {
  TestDir dir;
  EXPECT_THROW(read_exr(dir / "missing.exr"), InputError);
  write_file_atomic(dir / "junk.exr", "not an exr");
  EXPECT_THROW(read_exr(dir / "junk.exr"), InputError);
}

}  // namespace
}  // namespace bubbles::render
