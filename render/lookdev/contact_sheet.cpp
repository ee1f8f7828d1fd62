#include "render/lookdev/contact_sheet.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "sim/core/error.h"

namespace bubbles::render {
namespace {

// sRGB transfer function (IEC 61966-2-1), value in [0, 1].
float srgb_to_linear(float v) { return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f); }
float linear_to_srgb(float v) { return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f; }

uint8_t encode_srgb8(float linear) {
  const float v = linear_to_srgb(std::clamp(linear, 0.0f, 1.0f));
  return uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
}

const std::array<float, 256>& srgb8_decode_table() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) t[std::size_t(i)] = srgb_to_linear(float(i) / 255.0f);
    return t;
  }();
  return table;
}

// Overlap of the source interval [i, i+1) with [a, b).
double overlap(int i, double a, double b) { return std::max(0.0, std::min(double(i + 1), b) - std::max(double(i), a)); }

// Characters that fit on a label line of a cell `width` px wide: the margins off, and the
// last glyph needs only its 5 inked columns, not the blank 6th.
int label_chars(int width, const ContactSheetLayout& layout) {
  const int usable = width - 2 * layout.label_margin + layout.label_scale;
  return std::max(1, usable / (kFontCellWidth * layout.label_scale));
}

}  // namespace

Rgb8Image downscale_box(const Rgb8Image& src, int max_width) {
  BUBBLES_CHECK_GE(max_width, 1);
  if (src.width <= max_width) return src;
  const int w = max_width;
  const int h = std::max(1, int(std::lround(double(src.height) * w / src.width)));
  const double sx = double(src.width) / w, sy = double(src.height) / h;
  const auto& decode = srgb8_decode_table();
  Rgb8Image out(w, h);
  for (int y = 0; y < h; ++y) {
    const double ya = y * sy, yb = (y + 1) * sy;
    for (int x = 0; x < w; ++x) {
      const double xa = x * sx, xb = (x + 1) * sx;
      // Step: area-weighted mean over the covered source pixels, in linear light.
      double acc[3] = {0, 0, 0}, wsum = 0;
      for (int j = int(std::floor(ya)); j < std::min(src.height, int(std::ceil(yb))); ++j) {
        const double wy = overlap(j, ya, yb);
        for (int i = int(std::floor(xa)); i < std::min(src.width, int(std::ceil(xb))); ++i) {
          const double wgt = wy * overlap(i, xa, xb);
          const std::size_t o = src.offset(i, j);
          for (int c = 0; c < 3; ++c) acc[c] += wgt * decode[src.rgb[o + std::size_t(c)]];
          wsum += wgt;
        }
      }
      const std::size_t o = out.offset(x, y);
      for (int c = 0; c < 3; ++c) out.rgb[o + std::size_t(c)] = encode_srgb8(float(acc[c] / wsum));
    }
  }
  return out;
}

std::vector<std::string> wrap_label(const std::string& label, int max_chars) {
  const std::size_t n = std::size_t(std::max(1, max_chars));
  // Step: pieces end after each ", " (the separator stays with the piece before it).
  std::vector<std::string> pieces;
  std::size_t start = 0;
  while (start < label.size()) {
    const std::size_t sep = label.find(", ", start);
    const std::size_t end = sep == std::string::npos ? label.size() : sep + 2;
    pieces.push_back(label.substr(start, end - start));
    start = end;
  }
  // Step: greedy fill; trailing spaces do not count against the line.
  auto trimmed = [](std::string s) {
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s;
  };
  std::vector<std::string> lines;
  std::string line;
  for (const std::string& p : pieces) {
    if (!line.empty() && trimmed(line + p).size() > n) {
      lines.push_back(trimmed(line));
      line.clear();
    }
    line += p;
    while (trimmed(line).size() > n) {
      lines.push_back(line.substr(0, n));
      line = line.substr(n);
    }
  }
  if (!trimmed(line).empty()) lines.push_back(trimmed(line));
  return lines;
}

ContactSheetCell contact_sheet_cell(const std::vector<ContactSheetTile>& tiles, const ContactSheetLayout& layout) {
  ContactSheetCell cell;
  for (const ContactSheetTile& t : tiles) {
    cell.width = std::max(cell.width, t.image.width);
    cell.image_height = std::max(cell.image_height, t.image.height);
  }
  const int chars = label_chars(cell.width, layout);
  for (const ContactSheetTile& t : tiles) cell.label_lines = std::max(cell.label_lines, int(wrap_label(t.label, chars).size()));
  cell.label_height = cell.label_lines * text_height(layout.label_scale) + 2 * layout.label_margin;
  return cell;
}

Rgb8Image make_contact_sheet(const std::vector<ContactSheetTile>& tiles, const ContactSheetLayout& layout) {
  BUBBLES_CHECK_GE(layout.columns, 1);
  BUBBLES_CHECK_GE(layout.label_scale, 1);
  const ContactSheetCell cell = contact_sheet_cell(tiles, layout);
  const int cols = layout.columns;
  const int rows = int((tiles.size() + std::size_t(cols) - 1) / std::size_t(cols));
  const int cell_h = cell.image_height + cell.label_height;
  const int pad = layout.padding;
  Rgb8Image sheet(cols * cell.width + (cols + 1) * pad, rows * cell_h + (rows + 1) * pad, layout.background);
  const int chars = label_chars(cell.width, layout);
  for (std::size_t i = 0; i < tiles.size(); ++i) {
    const Rgb8Image& img = tiles[i].image;
    const int cx = pad + int(i % std::size_t(cols)) * (cell.width + pad);
    const int cy = pad + int(i / std::size_t(cols)) * (cell_h + pad);
    // Step: the image, centred horizontally in the cell, top-aligned.
    const int ox = cx + (cell.width - img.width) / 2;
    for (int y = 0; y < img.height; ++y)
      std::copy_n(img.rgb.begin() + std::ptrdiff_t(img.offset(0, y)), 3 * std::size_t(img.width),
                  sheet.rgb.begin() + std::ptrdiff_t(sheet.offset(ox, cy + y)));
    // Step: the label strip under the image row, text clipped to the strip.
    const PixelRect strip{cx, cy + cell.image_height, cx + cell.width, cy + cell_h};
    for (int y = strip.y0; y < strip.y1; ++y)
      for (int x = strip.x0; x < strip.x1; ++x) {
        const std::size_t o = sheet.offset(x, y);
        sheet.rgb[o] = layout.label_background.r;
        sheet.rgb[o + 1] = layout.label_background.g;
        sheet.rgb[o + 2] = layout.label_background.b;
      }
    const std::vector<std::string> lines = wrap_label(tiles[i].label, chars);
    for (std::size_t l = 0; l < lines.size(); ++l)
      draw_text(sheet, strip.x0 + layout.label_margin,
                strip.y0 + layout.label_margin + int(l) * text_height(layout.label_scale), lines[l],
                layout.label_scale, layout.label_color, strip);
  }
  return sheet;
}

int lookdev_sheet_columns(std::size_t n_tiles, std::size_t n_flags, std::size_t last_flag_values) {
  if (n_flags >= 2 && last_flag_values >= 1) return int(last_flag_values);
  int c = 1;
  while (std::size_t(c) * std::size_t(c) < n_tiles) ++c;
  return c;
}

}  // namespace bubbles::render
