#pragma once
/// `bubbles lookdev`: one frame rendered under every combination of varied settings, a
/// labelled contact sheet, and the single images. The Embree scene is built once and
/// reused; a variant that changes the bubble radius scale rebuilds only the bubbles.
#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>
#include "render/image/image.h"
#include "render/scene/render_frame.h"
#include "sim/scene/render_settings.h"

namespace bubbles::render {

/// One `--vary KEY=V1,V2,...` flag.
struct LookdevVary {
  std::string key;
  std::vector<std::string> values;
};

/// Parses "KEY=V1,V2,..."; InputError naming the flag on a bad form or unknown key.
/// Spaces around the key and each value are ignored. Every value is checked with
/// apply_lookdev_value (so an out-of-range value fails here, before any rendering); a
/// value repeated within the flag is an error.
LookdevVary parse_vary(const std::string& text);

/// InputError if two flags vary the same key (the caller's check across --vary flags).
void check_vary_keys_unique(const std::vector<LookdevVary>& vary);

/// Keys `--vary` accepts, with what each sets (for --help and errors): ior, bubble_ior,
/// absorption_scale, roughness, bubble_roughness, environment (sky|uniform|PATH.hdr),
/// env_intensity, exposure, bubble_radius_scale, spp, ...
std::vector<std::pair<std::string, std::string>> lookdev_keys();

/// Sets `key` to `value` in `s`; InputError naming the key, the value and the allowed range.
/// `ior` also sets bubble_ior when the two were equal (physical water); `environment` =
/// sky | uniform (colour kept from `s`) | PATH.hdr (must exist).
void apply_lookdev_value(RenderSettings& s, const std::string& key, const std::string& value);

/// Most variants one lookdev renders (file names have three digits: lookdev_001..999).
inline constexpr std::size_t kMaxLookdevVariants = 999;

/// One combination of varied settings: (key, value) per --vary flag, in flag order.
using LookdevVariant = std::vector<std::pair<std::string, std::string>>;

/// The cartesian product of `vary`, first flag slowest (the last flag's value changes
/// from one variant to the next). No flags: one empty variant (the base settings).
/// InputError if the product has more than kMaxLookdevVariants variants.
std::vector<LookdevVariant> lookdev_variants(const std::vector<LookdevVary>& vary);

/// Applies every (key, value) of `variant` to `s` in the order lookdev_keys() lists the
/// keys (so `ior`, which bubble walls follow, comes before `bubble_ior`), whatever the
/// flag order. InputError as apply_lookdev_value.
void apply_lookdev_variant(RenderSettings& s, const LookdevVariant& variant);

/// The tile label of a variant: "key=value, key=value" in flag order ("base" if empty).
std::string lookdev_label(const LookdevVariant& variant);

/// File name of variant `index` (0-based): "lookdev_NNN.png" with NNN = index + 1.
std::string lookdev_image_name(std::size_t index);

struct LookdevResult {
  std::vector<std::string> images;   ///< paths of the single images, one per variant
  std::string contact_sheet;         ///< path of the contact sheet PNG
  double build_seconds = 0, render_seconds = 0;  ///< scene + bubble + environment builds; render_image
  // Added by lookdev (what was reused between variants):
  int scene_builds = 0;              ///< EmbreeCsgScene constructions (1)
  int bubble_updates = 0;            ///< EmbreeCsgScene::update_bubbles calls (radius scale changed)
  int environment_builds = 0;        ///< Environment constructions (environment settings changed)
  int renders = 0;                   ///< render_image calls (a variant differing from the previous one
                                     ///< only in exposure reuses its radiance)
  std::vector<std::string> labels;   ///< tile label per variant (lookdev_label)
};

/// Knobs of run_lookdev beyond the settings (defaults are what `bubbles lookdev` uses).
struct LookdevOptions {
  int tile_max_width = 320;          ///< contact-sheet tiles are box-downscaled to at most this (px)
  int label_scale = 1;               ///< integer scale of the 6x9 px label font
  /// Called after each variant's render with its 0-based index and the linear image
  /// (beauty and AOVs), before tonemapping; for tests and tools. May be empty.
  std::function<void(std::size_t, const Image&)> on_render;
};

/// Renders `frame` under base settings with every combination of `vary` (the cartesian
/// product, first flag slowest), writes DIR/lookdev_NNN.png per variant and
/// DIR/contact_sheet.png with each tile labelled "key=value, ...".
/// `frame`'s radii already carry base.bubble_radius_scale (frame_builder.h); a variant's
/// bubble_radius_scale s renders radii r * s / base.bubble_radius_scale.
LookdevResult run_lookdev(const RenderFrame& frame, const RenderSettings& base, const std::vector<LookdevVary>& vary,
                          const std::string& out_dir);

/// run_lookdev with options.
LookdevResult run_lookdev(const RenderFrame& frame, const RenderSettings& base, const std::vector<LookdevVary>& vary,
                          const std::string& out_dir, const LookdevOptions& options);

}  // namespace bubbles::render
