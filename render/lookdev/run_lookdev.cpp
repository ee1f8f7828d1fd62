// run_lookdev: one Embree scene, every variant rendered, tonemapped, written; the sheet.
#include <cmath>
#include <filesystem>
#include <optional>

#include "render/geometry/embree_csg_scene.h"
#include "render/image/image.h"
#include "render/integrator/path_tracer.h"
#include "render/lookdev/contact_sheet.h"
#include "render/lookdev/lookdev.h"
#include "sim/core/error.h"
#include "sim/core/timer.h"
#include "sim/io/atomic_file.h"

namespace bubbles::render {
namespace {

// Two variants differ only in exposure (which acts after rendering): the radiance is the same.
bool differ_only_in_exposure(const LookdevVariant& a, const LookdevVariant& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].first != b[i].first || (a[i].first != "exposure" && a[i].second != b[i].second)) return false;
  return true;
}

}  // namespace

LookdevResult run_lookdev(const RenderFrame& frame, const RenderSettings& base, const std::vector<LookdevVary>& vary,
                          const std::string& out_dir) {
  return run_lookdev(frame, base, vary, out_dir, LookdevOptions{});
}

LookdevResult run_lookdev(const RenderFrame& frame, const RenderSettings& base, const std::vector<LookdevVary>& vary,
                          const std::string& out_dir, const LookdevOptions& options) {
  // Step: every variant's settings first, so a bad value fails before any work.
  check_vary_keys_unique(vary);
  const std::vector<LookdevVariant> variants = lookdev_variants(vary);
  std::vector<RenderSettings> settings(variants.size(), base);
  bool scales_radii = false;
  for (std::size_t i = 0; i < variants.size(); ++i) {
    apply_lookdev_variant(settings[i], variants[i]);
    scales_radii = scales_radii || settings[i].bubble_radius_scale != base.bubble_radius_scale;
  }
  make_directories(out_dir);
  const std::filesystem::path dir(out_dir);

  LookdevResult result;
  // Step: the scene, built once. Radii are scaled in a working copy of the frame (the
  // scene shares its bubble buffer), made only when some variant scales them.
  std::optional<RenderFrame> work;
  if (scales_radii) {
    BUBBLES_CHECK_GT(base.bubble_radius_scale, 0.0f);
    work.emplace(frame);
  }
  const RenderFrame& drawn = work ? *work : frame;
  Stopwatch build_watch;
  EmbreeCsgScene scene(drawn);
  result.build_seconds += build_watch.seconds();
  result.scene_builds = 1;

  float current_scale = base.bubble_radius_scale;
  std::optional<Environment> env;
  EnvironmentSettings env_settings;
  Image image;
  std::vector<ContactSheetTile> tiles;
  tiles.reserve(variants.size());
  for (std::size_t i = 0; i < variants.size(); ++i) {
    const RenderSettings& s = settings[i];
    // Step: bubbles rebuilt only when the radius scale changes.
    if (s.bubble_radius_scale != current_scale) {
      Stopwatch w;
      const float ratio = s.bubble_radius_scale / base.bubble_radius_scale;
      for (std::size_t b = 3; b < frame.bubbles.size(); b += 4) work->bubbles[b] = frame.bubbles[b] * ratio;
      scene.update_bubbles();
      current_scale = s.bubble_radius_scale;
      ++result.bubble_updates;
      result.build_seconds += w.seconds();
    }
    // Step: the environment rebuilt only when its settings change.
    if (!env || !(s.environment == env_settings)) {
      Stopwatch w;
      env.reset();
      env.emplace(s.environment);
      env_settings = s.environment;
      ++result.environment_builds;
      result.build_seconds += w.seconds();
    }
    // Step: render, unless only the exposure differs from the previous variant.
    if (i == 0 || !differ_only_in_exposure(variants[i], variants[i - 1])) {
      RenderStats stats;
      image = render_image(scene, drawn, s, *env, &stats);
      result.render_seconds += stats.seconds;
      ++result.renders;
    }
    if (options.on_render) options.on_render(i, image);
    // Step: tonemap with the variant's exposure, write the single image, keep its tile.
    Rgb8Image rgb;
    rgb.width = image.width;
    rgb.height = image.height;
    rgb.rgb = tonemap_srgb8(image, s.exposure);
    const std::string path = (dir / lookdev_image_name(i)).string();
    write_png(path, rgb.width, rgb.height, rgb.rgb);
    result.images.push_back(path);
    result.labels.push_back(lookdev_label(variants[i]));
    tiles.push_back({downscale_box(rgb, options.tile_max_width), result.labels.back()});
  }

  // Step: the contact sheet.
  ContactSheetLayout layout;
  layout.columns = lookdev_sheet_columns(tiles.size(), vary.size(), vary.empty() ? 0 : vary.back().values.size());
  layout.label_scale = options.label_scale;
  const Rgb8Image sheet = make_contact_sheet(tiles, layout);
  result.contact_sheet = (dir / "contact_sheet.png").string();
  write_png(result.contact_sheet, sheet.width, sheet.height, sheet.rgb);
  return result;
}

}  // namespace bubbles::render
