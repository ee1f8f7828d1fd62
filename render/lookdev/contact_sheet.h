#pragma once
/// The lookdev contact sheet: variant images as downscaled tiles in a grid, each with a
/// label strip under it ("key=value, key=value"), on a plain background.
#include <cstddef>
#include <string>
#include <vector>
#include "render/lookdev/bitmap_font.h"

namespace bubbles::render {

/// `src` box-filtered down to width `max_width` (px) and height
/// max(1, round(height * max_width / width)), each output pixel the area-weighted mean of
/// the source pixels it covers, averaged in linear light (sRGB decoded, mean, re-encoded).
/// Returned unchanged if src.width <= max_width.
Rgb8Image downscale_box(const Rgb8Image& src, int max_width);

/// `label` split into lines of at most `max_chars` characters: breaks after ", "
/// separators where possible, a piece longer than a line is cut into max_chars chunks.
/// Separator spaces at line ends are dropped. max_chars < 1 is treated as 1.
std::vector<std::string> wrap_label(const std::string& label, int max_chars);

/// One tile: its (already downscaled) image and label.
struct ContactSheetTile {
  Rgb8Image image;
  std::string label;
};

/// Layout of the sheet (px).
struct ContactSheetLayout {
  int columns = 1;               ///< tiles per row (>= 1); rows = ceil(n / columns)
  int padding = 4;               ///< gap between cells and around the sheet
  int label_scale = 1;           ///< font scale of the labels
  int label_margin = 2;          ///< blank pixels around the label text in its strip
  Rgb8 background{32, 32, 32};
  Rgb8 label_background{16, 16, 16};
  Rgb8 label_color{230, 230, 230};
};

/// Size of a sheet cell: the widest / tallest tile plus the label strip, whose height fits
/// the most label lines any tile needs (wrap_label at the characters that fit the cell
/// width less 2 * label_margin).
struct ContactSheetCell {
  int width = 0;          ///< px, max tile width
  int image_height = 0;   ///< px, max tile height
  int label_lines = 0;
  int label_height = 0;   ///< px: label_lines * 9 * scale + 2 * label_margin
};
ContactSheetCell contact_sheet_cell(const std::vector<ContactSheetTile>& tiles, const ContactSheetLayout& layout);

/// The sheet: tiles left to right, top to bottom, tile i at column i % columns, row
/// i / columns; each tile centred horizontally in its cell, its label strip under the
/// image row. Size: columns * cell.width + (columns + 1) * padding by
/// rows * (cell.image_height + cell.label_height) + (rows + 1) * padding.
Rgb8Image make_contact_sheet(const std::vector<ContactSheetTile>& tiles, const ContactSheetLayout& layout);

/// Columns of a lookdev sheet: with two or more --vary flags the value count of the last
/// flag (one row per combination of the others); otherwise ceil(sqrt(n_tiles)).
int lookdev_sheet_columns(std::size_t n_tiles, std::size_t n_flags, std::size_t last_flag_values);

}  // namespace bubbles::render
