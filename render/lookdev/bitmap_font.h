#pragma once
/// A small fixed-width bitmap font for contact-sheet labels: printable ASCII 32..126,
/// each glyph 5 x 8 glyph pixels (rows 0..6 above the baseline, row 7 for descenders)
/// in a 6 x 9 cell, drawn with an integer scale into an 8-bit RGB buffer.
#include <cstdint>
#include <string_view>
#include <vector>

namespace bubbles::render {

/// Ink box of one glyph (glyph pixels).
inline constexpr int kGlyphWidth = 5;
inline constexpr int kGlyphHeight = 8;
/// Advance and line height (glyph pixels): one blank column right, one blank row below.
inline constexpr int kFontCellWidth = 6;
inline constexpr int kFontCellHeight = 9;

/// An 8-bit RGB colour.
struct Rgb8 {
  uint8_t r = 0, g = 0, b = 0;
};

/// An 8-bit RGB image, 3 bytes per pixel, row 0 at the top (what tonemap_srgb8 returns).
struct Rgb8Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;   ///< size 3 * width * height
  Rgb8Image() = default;
  Rgb8Image(int w, int h, Rgb8 fill = {});
  std::size_t offset(int x, int y) const { return 3 * (std::size_t(y) * std::size_t(width) + std::size_t(x)); }
};

/// Half-open pixel rectangle [x0, x1) x [y0, y1).
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

/// Whether glyph pixel (gx, gy), 0 <= gx < kGlyphWidth, 0 <= gy < kGlyphHeight (row 0 at
/// the top), is inked for character `c`. Characters outside 32..126 draw as '?'.
bool glyph_pixel(char c, int gx, int gy);

/// Inked glyph pixels of `c` (unscaled).
int glyph_ink_count(char c);

/// Width and height (px) of `text` on one line at `scale`: size() * 6 * scale by 9 * scale.
inline int text_width(std::string_view text, int scale) { return int(text.size()) * kFontCellWidth * scale; }
inline int text_height(int scale) { return kFontCellHeight * scale; }

/// Draws `text` on one line with the top-left of its first cell at (x, y) (px), every glyph
/// pixel a scale x scale block of `color`; only pixels inside `clip` intersected with the
/// image are written. Returns how many image pixels were written.
int64_t draw_text(Rgb8Image& image, int x, int y, std::string_view text, int scale, Rgb8 color, PixelRect clip);

/// draw_text clipped to the whole image.
int64_t draw_text(Rgb8Image& image, int x, int y, std::string_view text, int scale, Rgb8 color);

}  // namespace bubbles::render
