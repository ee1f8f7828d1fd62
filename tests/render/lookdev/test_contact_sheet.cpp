// Contact sheet: box downscale, label wrapping, and the sheet's layout.
#include <gtest/gtest.h>

#include <cmath>

#include "render/lookdev/contact_sheet.h"
#include "sim/core/rng.h"

namespace bubbles::render {
namespace {

double srgb8_to_linear(uint8_t v) {
  const double c = v / 255.0;
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

Rgb8Image filled(int w, int h, Rgb8 c) { return Rgb8Image(w, h, c); }

TEST(DownscaleBox, ConstantImageStaysConstant) {
  const Rgb8Image src = filled(100, 60, {200, 100, 50});
  const Rgb8Image out = downscale_box(src, 40);
  EXPECT_EQ(out.width, 40);
  EXPECT_EQ(out.height, 24);  // 60 * 40 / 100
  for (std::size_t i = 0; i < out.rgb.size(); i += 3) {
    ASSERT_EQ(out.rgb[i], 200);
    ASSERT_EQ(out.rgb[i + 1], 100);
    ASSERT_EQ(out.rgb[i + 2], 50);
  }
}

TEST(DownscaleBox, LeavesAnImageNoWiderThanTheLimitUnchanged) {
  const Rgb8Image src = filled(30, 20, {1, 2, 3});
  const Rgb8Image out = downscale_box(src, 30);
  EXPECT_EQ(out.width, 30);
  EXPECT_EQ(out.rgb, src.rgb);
}

TEST(DownscaleBox, HalvingAveragesEachBlockInLinearLight) {
  // 4x4, one white pixel in each 2x2 block: linear mean 0.25 -> sRGB
  // 255 * (1.055 * 0.25^(1/2.4) - 0.055) = 136.96 -> 137 (0.04 from a rounding edge).
  Rgb8Image src(4, 4, {0, 0, 0});
  for (int by = 0; by < 2; ++by)
    for (int bx = 0; bx < 2; ++bx)
      for (int c = 0; c < 3; ++c) src.rgb[src.offset(2 * bx + (bx ^ by), 2 * by) + std::size_t(c)] = 255;
  const Rgb8Image out = downscale_box(src, 2);
  ASSERT_EQ(out.width, 2);
  ASSERT_EQ(out.height, 2);
  for (uint8_t v : out.rgb) EXPECT_EQ(v, 137);
}

TEST(DownscaleBox, NonIntegerRatioKeepsTheMeanLinearLight) {
  // Output pixels cover equal areas that partition the source, so the mean linear value is
  // kept exactly before 8-bit rounding. Rounding moves each output value by <= 0.5 code
  // values; the steepest slope of the sRGB decode is 2.4 / 1.055 * (1.055 / 1.055)^1.4 ~
  // 2.28 (at 1), so each pixel, hence the mean, moves by <= 0.5 / 255 * 2.28 = 4.5e-3.
  Pcg32 rng(7);
  Rgb8Image src(37, 23);
  for (uint8_t& v : src.rgb) v = uint8_t(rng.next_u32() & 255u);
  const Rgb8Image out = downscale_box(src, 16);
  EXPECT_EQ(out.width, 16);
  EXPECT_EQ(out.height, 10);  // round(23 * 16 / 37) = round(9.95)
  double in_mean = 0, out_mean = 0;
  for (uint8_t v : src.rgb) in_mean += srgb8_to_linear(v);
  for (uint8_t v : out.rgb) out_mean += srgb8_to_linear(v);
  in_mean /= double(src.rgb.size());
  out_mean /= double(out.rgb.size());
  EXPECT_NEAR(out_mean, in_mean, 4.5e-3);
}

TEST(WrapLabel, BreaksAfterSeparatorsAndCutsLongPieces) {
  EXPECT_EQ(wrap_label("ior=1.5, exposure=2", 40), (std::vector<std::string>{"ior=1.5, exposure=2"}));
  EXPECT_EQ(wrap_label("ior=1.5, exposure=2", 10), (std::vector<std::string>{"ior=1.5,", "exposure=2"}));
  EXPECT_EQ(wrap_label("environment=/a/long/path.hdr", 12),
            (std::vector<std::string>{"environment=", "/a/long/path", ".hdr"}));
  for (int n = 1; n <= 30; ++n)
    for (const std::string& line : wrap_label("ior=1.5, exposure=-2, spp=16, environment=sky", n))
      EXPECT_LE(int(line.size()), n) << line;
  EXPECT_TRUE(wrap_label("", 10).empty());
}

TEST(ContactSheet, SizeForNTiles) {
  ContactSheetLayout layout;
  layout.columns = 3;
  layout.padding = 4;
  layout.label_margin = 2;
  for (int n = 1; n <= 7; ++n) {
    std::vector<ContactSheetTile> tiles(std::size_t(n), ContactSheetTile{filled(40, 30, {9, 9, 9}), "a=1"});
    const Rgb8Image sheet = make_contact_sheet(tiles, layout);
    const int rows = (n + 2) / 3;
    const int label_h = 1 * 9 + 2 * 2;  // "a=1" fits one line of a 40 px cell
    EXPECT_EQ(sheet.width, 3 * 40 + 4 * 4) << n;
    EXPECT_EQ(sheet.height, rows * (30 + label_h) + (rows + 1) * 4) << n;
    EXPECT_EQ(sheet.rgb.size(), 3u * std::size_t(sheet.width) * std::size_t(sheet.height));
  }
}

TEST(ContactSheet, LabelStripGrowsToTheLongestWrappedLabel) {
  ContactSheetLayout layout;
  layout.columns = 2;
  // 40 px cell, margins 2: (40 - 4 + 1) / 6 = 6 characters per line.
  std::vector<ContactSheetTile> tiles = {{filled(40, 30, {}), "a=1"}, {filled(40, 30, {}), "ior=1.5, spp=2"}};
  const ContactSheetCell cell = contact_sheet_cell(tiles, layout);
  EXPECT_EQ(cell.label_lines, 3);  // "ior=1.", "5,", "spp=2"
  EXPECT_EQ(cell.label_height, 3 * 9 + 4);
}

TEST(ContactSheet, TilesLandInTheirCellsWithLabelInk) {
  ContactSheetLayout layout;
  layout.columns = 2;
  std::vector<ContactSheetTile> tiles;
  for (int i = 0; i < 3; ++i) tiles.push_back({filled(20, 10, {uint8_t(50 * (i + 1)), 7, 7}), "k=" + std::to_string(i)});
  const Rgb8Image sheet = make_contact_sheet(tiles, layout);
  const ContactSheetCell cell = contact_sheet_cell(tiles, layout);
  const int cell_h = cell.image_height + cell.label_height;
  for (int i = 0; i < 3; ++i) {
    const int cx = layout.padding + (i % 2) * (20 + layout.padding);
    const int cy = layout.padding + (i / 2) * (cell_h + layout.padding);
    // Every image pixel is the tile's colour.
    for (int y = 0; y < 10; ++y)
      for (int x = 0; x < 20; ++x) ASSERT_EQ(sheet.rgb[sheet.offset(cx + x, cy + y)], 50 * (i + 1));
    // The strip below holds label ink and nothing of it leaves the strip.
    int ink = 0;
    for (int y = cy + 10; y < cy + cell_h; ++y)
      for (int x = cx; x < cx + 20; ++x) ink += sheet.rgb[sheet.offset(x, y)] == layout.label_color.r ? 1 : 0;
    EXPECT_EQ(ink, glyph_ink_count('k') + glyph_ink_count('=') + glyph_ink_count(char('0' + i))) << i;
  }
  // The empty fourth cell is background.
  const int x4 = layout.padding + 20 + layout.padding + 5, y4 = layout.padding + cell_h + layout.padding + 5;
  EXPECT_EQ(sheet.rgb[sheet.offset(x4, y4)], layout.background.r);
}

TEST(LookdevSheetColumns, LastFlagValuesOrSquareGrid) {
  EXPECT_EQ(lookdev_sheet_columns(6, 2, 3), 3);
  EXPECT_EQ(lookdev_sheet_columns(24, 3, 4), 4);
  EXPECT_EQ(lookdev_sheet_columns(9, 1, 9), 3);
  EXPECT_EQ(lookdev_sheet_columns(10, 1, 10), 4);
  EXPECT_EQ(lookdev_sheet_columns(1, 0, 0), 1);
}

}  // namespace
}  // namespace bubbles::render
