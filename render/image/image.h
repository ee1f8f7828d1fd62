#pragma once
/// A rendered frame: linear RGB beauty plus the AOVs (DESIGN "Rendering"): first-hit
/// distance, first-hit normal and a mask of what the primary ray hit. Row 0 is the top.
#include <cstdint>
#include <string>
#include <vector>
#include "sim/core/vec.h"

namespace bubbles::render {

struct Image {
  int width = 0, height = 0;
  std::vector<Vec3f> beauty;      ///< linear RGB radiance, mean over samples
  std::vector<float> depth;       ///< first-hit distance along the primary ray (m); +inf if none
  std::vector<Vec3f> normal;      ///< first-hit unit normal (scene geometry convention); 0 if none
  std::vector<uint8_t> mask;      ///< HitKind of the first hit (0 none, 1 water, 2 bubble, 3 mesh)

  Image() = default;
  Image(int w, int h)
      : width(w), height(h), beauty(std::size_t(w) * h), depth(std::size_t(w) * h),
        normal(std::size_t(w) * h), mask(std::size_t(w) * h) {}
  std::size_t index(int x, int y) const { return std::size_t(y) * width + x; }
};

/// ACES filmic curve, fitted by Narkowicz 2015: x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14),
/// clamped to [0, 1]. x: linear scene radiance (already exposed), >= 0.
float aces_fitted(float x);

/// sRGB transfer function (IEC 61966-2-1 OETF): linear [0, 1] -> encoded [0, 1].
float srgb_oetf(float linear);

/// 8-bit sRGB pixels (RGB, row 0 at the top) of `img.beauty` scaled by 2^exposure_stops
/// and tonemapped (ACES fitted curve by Narkowicz 2015, then the sRGB transfer function).
std::vector<uint8_t> tonemap_srgb8(const Image& img, float exposure_stops);

/// Writes an RGB8 buffer as PNG atomically (temporary name + rename); WriteError on failure.
void write_png(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb8);

/// Writes `img` as an OpenEXR file atomically: channels R, G, B (beauty, half),
/// Z (depth, float), N.X, N.Y, N.Z (normal, half) and mask (float: 0 none, 1 water surface,
/// 2 bubble wall, 3 mesh). WriteError on failure.
void write_exr(const std::string& path, const Image& img);

/// Reads an EXR written by write_exr back (tests; the channels above). InputError naming
/// the file if it is missing or not such an EXR.
Image read_exr(const std::string& path);

}  // namespace bubbles::render
