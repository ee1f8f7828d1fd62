// The label font: glyph data sanity, exact ink counts, and drawing that stays in its box.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "render/lookdev/bitmap_font.h"

namespace bubbles::render {
namespace {

constexpr Rgb8 kWhite{255, 255, 255};

// Pixels of `img` equal to `c`, and their bounding box.
struct Coverage {
  int64_t count = 0;
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;  // inclusive box of hits
};
Coverage coverage(const Rgb8Image& img, Rgb8 c) {
  Coverage cov;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const std::size_t o = img.offset(x, y);
      if (img.rgb[o] == c.r && img.rgb[o + 1] == c.g && img.rgb[o + 2] == c.b) {
        ++cov.count;
        cov.x0 = std::min(cov.x0, x);
        cov.y0 = std::min(cov.y0, y);
        cov.x1 = std::max(cov.x1, x);
        cov.y1 = std::max(cov.y1, y);
      }
    }
  return cov;
}

TEST(BitmapFont, EveryPrintableGlyphHasInkAndSpaceHasNone) {
  EXPECT_EQ(glyph_ink_count(' '), 0);
  for (int c = 33; c <= 126; ++c) EXPECT_GT(glyph_ink_count(char(c)), 0) << char(c);
}

TEST(BitmapFont, AllGlyphsAreDistinct) {
  std::set<std::string> bitmaps;
  for (int c = 32; c <= 126; ++c) {
    std::string bits;
    for (int gy = 0; gy < kGlyphHeight; ++gy)
      for (int gx = 0; gx < kGlyphWidth; ++gx) bits += glyph_pixel(char(c), gx, gy) ? '#' : '.';
    EXPECT_TRUE(bitmaps.insert(bits).second) << "glyph '" << char(c) << "' repeats an earlier one";
  }
}

TEST(BitmapFont, HandCountedGlyphsHaveTheirInk) {
  // Counted from the glyph designs: '-' one row of 5; '.' a 2x2 dot; '|' 7 rows of 1;
  // 'H' 2+2+2+5+2+2+2; 'I' 3+1+1+1+1+1+3; '=' two rows of 5.
  EXPECT_EQ(glyph_ink_count('-'), 5);
  EXPECT_EQ(glyph_ink_count('.'), 4);
  EXPECT_EQ(glyph_ink_count('|'), 7);
  EXPECT_EQ(glyph_ink_count('H'), 17);
  EXPECT_EQ(glyph_ink_count('I'), 11);
  EXPECT_EQ(glyph_ink_count('='), 10);
  // Only descender glyphs use row 7.
  for (int c = 32; c <= 126; ++c) {
    bool row7 = false;
    for (int gx = 0; gx < kGlyphWidth; ++gx) row7 = row7 || glyph_pixel(char(c), gx, 7);
    EXPECT_EQ(row7, std::string(",gjpqy").find(char(c)) != std::string::npos) << char(c);
  }
}

TEST(BitmapFont, NonPrintableDrawsAsQuestionMark) {
  for (int gy = 0; gy < kGlyphHeight; ++gy)
    for (int gx = 0; gx < kGlyphWidth; ++gx) {
      EXPECT_EQ(glyph_pixel('\n', gx, gy), glyph_pixel('?', gx, gy));
      EXPECT_EQ(glyph_pixel(char(200), gx, gy), glyph_pixel('?', gx, gy));
    }
}

TEST(BitmapFont, DrawsInkTimesScaleSquaredInsideTheTextBox) {
  // "H-I.|" has 17 + 5 + 11 + 4 + 7 = 44 inked glyph pixels; at scale 3 each is 9 px.
  const int scale = 3, x = 7, y = 5;
  Rgb8Image img(120, 40);
  const int64_t written = draw_text(img, x, y, "H-I.|", scale, kWhite);
  const Coverage cov = coverage(img, kWhite);
  EXPECT_EQ(written, 44 * scale * scale);
  EXPECT_EQ(cov.count, 44 * scale * scale);
  // Nothing outside the ink box: 5 cells, the last one without its blank column, 8 rows.
  EXPECT_GE(cov.x0, x);
  EXPECT_GE(cov.y0, y);
  EXPECT_LT(cov.x1, x + (5 * kFontCellWidth - 1) * scale);
  EXPECT_LT(cov.y1, y + kGlyphHeight * scale);
  EXPECT_EQ(text_width("H-I.|", scale), 5 * 6 * scale);
  EXPECT_EQ(text_height(scale), 9 * scale);
}

TEST(BitmapFont, ClipsToTheRectangleAndTheImage) {
  const std::string text = "key=1.5, Ag";
  const int scale = 2, x = -5, y = 3;
  const PixelRect clip{4, 6, 60, 17};
  Rgb8Image img(50, 30);  // the clip reaches past the image's right edge
  const int64_t written = draw_text(img, x, y, text, scale, kWhite, clip);
  // Oracle: every scaled glyph pixel, kept if inside clip and image.
  int64_t want = 0;
  for (std::size_t i = 0; i < text.size(); ++i)
    for (int gy = 0; gy < kGlyphHeight; ++gy)
      for (int gx = 0; gx < kGlyphWidth; ++gx)
        if (glyph_pixel(text[i], gx, gy))
          for (int py = y + gy * scale; py < y + (gy + 1) * scale; ++py)
            for (int px = x + int(i) * 6 * scale + gx * scale; px < x + int(i) * 6 * scale + (gx + 1) * scale; ++px)
              want += (px >= 4 && px < 50 && py >= 6 && py < 17) ? 1 : 0;
  const Coverage cov = coverage(img, kWhite);
  EXPECT_GT(want, 0);
  EXPECT_EQ(written, want);
  EXPECT_EQ(cov.count, want);
  EXPECT_GE(cov.x0, 4);
  EXPECT_GE(cov.y0, 6);
  EXPECT_LT(cov.y1, 17);
}

}  // namespace
}  // namespace bubbles::render
