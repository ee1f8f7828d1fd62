#include "app/render_command.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include "app/progress.h"
#include "app/run_record.h"
#include "render/geometry/embree_csg_scene.h"
#include "render/image/image.h"
#include "render/integrator/path_tracer.h"
#include "render/lookdev/lookdev.h"
#include "render/scene/frame_builder.h"
#include "sim/core/error.h"
#include "sim/core/timer.h"
#include "sim/io/atomic_file.h"
#include "sim/io/vdb_cache.h"
#include "sim/scene/scene_loader.h"

namespace bubbles {

namespace fs = std::filesystem;

namespace {

// The scene a run folder was made from, named by its run.json.
Scene scene_of_run_dir(const std::string& dir) {
  const std::string run_json = run_record_path(dir);
  const nlohmann::json j = read_run_record(dir, "not a run folder");
  const std::string scene_file = j.value("scene_file", std::string());
  if (scene_file.empty()) throw InputError(run_json, 0, "scene_file", "run.json names no scene file");
  if (scene_file == "<builtin>") return builtin_default_scene();
  // The run's own copy (DIR/scene.toml) when the original is not on this machine (a farm
  // node that only sees the run folder); same text, so the same hash.
  if (!fs::exists(scene_file) && fs::exists(dir + "/scene.toml")) return load_scene_file(dir + "/scene.toml");
  return load_scene_file(scene_file);
}

// Settings after the command-line overrides.
RenderSettings settings_with_overrides(const Scene& scene, std::optional<int> spp, std::optional<int> width,
                                       std::optional<int> height) {
  RenderSettings s = scene.render;
  s.seed = scene.seed;
  if (spp) s.spp = *spp;
  if (width) s.camera.width = *width;
  if (height) s.camera.height = *height;
  return s;
}

void check_size_flags(std::optional<int> spp, std::optional<int> width, std::optional<int> height) {
  if (spp && (*spp < 1 || *spp > 65536)) throw InputError("", 0, "--spp", "out of range", "1..65536");
  if (width && (*width < 1 || *width > 16384)) throw InputError("", 0, "--width", "out of range", "1..16384");
  if (height && (*height < 1 || *height > 16384)) throw InputError("", 0, "--height", "out of range", "1..16384");
}

}  // namespace

std::string frame_stem(int frame) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%04d", frame);
  return buf;
}

std::vector<int> cached_frames(const std::string& run_dir) {
  std::vector<int> frames;
  const fs::path cache = fs::path(run_dir) / "cache";
  std::error_code ec;
  if (!fs::is_directory(cache, ec)) return frames;
  for (const fs::directory_entry& e : fs::directory_iterator(cache, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() == 8 && name.substr(4) == ".vdb" && std::all_of(name.begin(), name.begin() + 4, ::isdigit))
      frames.push_back(std::stoi(name.substr(0, 4)));
  }
  std::sort(frames.begin(), frames.end());
  return frames;
}

RenderSource open_render_source(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return RenderSource{scene_of_run_dir(path), path, path};
  if (!fs::exists(path, ec)) throw InputError(path, 0, "", "no such scene file or run folder");
  return RenderSource{load_scene_file(path), "", path};
}

RenderInput load_render_frame(const RenderSource& src, int frame) {
  if (!src.from_run()) return RenderInput{render::still_frame(src.scene), src.path + " (still frame)"};
  const std::string file = src.run_dir + "/cache/" + frame_file_name(frame);
  std::error_code ec;
  if (!fs::exists(file, ec))
    throw InputError(file, 0, "--frame", "frame " + std::to_string(frame) + " is not in the cache",
                     "a frame the run wrote (cache/NNNN.vdb)");
  SurfaceFrame cached = read_surface_vdb(file);
  if (cached.meta.scene_hash != src.scene.hash)
    throw InputError(file, 0, "scene_hash",
                     "the cache was written by another scene (hash " + cached.meta.scene_hash + ", scene " +
                         src.scene.source_file + " has " + src.scene.hash + ")",
                     "a cache of the scene named in run.json");
  return RenderInput{render::frame_from_cache(std::move(cached), &src.scene), file};
}

FrameRenderTimes render_frame_to_files(const render::RenderFrame& frame, const RenderSettings& settings,
                                       const render::Environment& env, const std::string& png_path,
                                       const std::string& exr_path) {
  FrameRenderTimes t;
  Stopwatch w;
  const render::EmbreeCsgScene geometry(frame);
  t.build = w.seconds();
  render::RenderStats rs;
  const render::Image img = render::render_image(geometry, frame, settings, env, &rs);
  t.render = rs.seconds;
  t.rays_per_second = rs.rays_per_second;
  Stopwatch wr;
  render::write_png(png_path, img.width, img.height, render::tonemap_srgb8(img, settings.exposure));
  if (!exr_path.empty()) render::write_exr(exr_path, img);
  t.write = wr.seconds();
  return t;
}

void run_render(const RenderCommandOptions& o) {
  check_size_flags(o.spp, o.width, o.height);
  const RenderSource src = open_render_source(o.input);
  std::vector<int> frames{1};
  if (src.from_run()) {
    frames = cached_frames(o.input);
    if (o.frames) {
      std::vector<int> chosen;
      for (int f = o.frames->first; f <= o.frames->last; ++f) {
        if (!std::binary_search(frames.begin(), frames.end(), f))
          throw InputError(o.input + "/cache/" + frame_file_name(f), 0, "--frames",
                           "frame " + std::to_string(f) + " is not in the cache", "frames the run wrote");
        chosen.push_back(f);
      }
      frames = chosen;
    }
    if (frames.empty()) throw InputError(o.input + "/cache", 0, "", "the run folder holds no cached frames");
  } else if (o.frames && (o.frames->first != 1 || o.frames->last != 1)) {
    throw InputError("", 0, "--frames", "a scene file has one still frame", "1 (or render a run folder)");
  }
  make_directories(o.out_dir);
  remove_stale_temp_files(o.out_dir);
  nlohmann::json record = {{"input", o.input}, {"frames", nlohmann::json::array()}};
  Stopwatch wall;
  const RenderSettings s = settings_with_overrides(src.scene, o.spp, o.width, o.height);
  const render::Environment env(s.environment);
  for (int f : frames) {
    const RenderInput in = load_render_frame(src, f);
    const std::string stem = o.out_dir + "/" + frame_stem(f);
    const FrameRenderTimes t = render_frame_to_files(in.frame, s, env, stem + ".png", o.exr ? stem + ".exr" : "");
    if (!o.quiet)
      std::printf("frame %d (%s): %zu bubbles, %dx%d at %d spp: build %.2f s, render %.2f s (%.3g rays/s)\n", f,
                  in.label.c_str(), in.frame.bubble_count(), s.camera.width, s.camera.height, s.spp, t.build,
                  t.render, t.rays_per_second);
    std::fflush(stdout);
    record["frames"].push_back({{"frame", f},
                                {"bubbles", in.frame.bubble_count()},
                                {"seconds", {{"build", t.build}, {"render", t.render}, {"write", t.write}}},
                                {"rays_per_second", t.rays_per_second}});
    write_file_atomic(o.out_dir + "/render.json", record.dump(2) + "\n");
  }
  if (!o.quiet)
    std::printf("wrote %zu frame%s to %s/ in %s\n", frames.size(), frames.size() == 1 ? "" : "s", o.out_dir.c_str(),
                format_duration(wall.seconds()).c_str());
}

void run_lookdev_command(const LookdevCommandOptions& o) {
  check_size_flags(o.spp, o.width, o.height);
  if (o.vary.empty()) throw InputError("", 0, "--vary", "nothing to vary", "at least one --vary KEY=V1,V2,...");
  std::vector<render::LookdevVary> vary;
  for (const std::string& v : o.vary) vary.push_back(render::parse_vary(v));
  render::check_vary_keys_unique(vary);
  const RenderSource src = open_render_source(o.input);
  const RenderInput in = load_render_frame(src, o.frame);
  const RenderSettings base = settings_with_overrides(src.scene, o.spp, o.width, o.height);
  make_directories(o.out_dir);
  remove_stale_temp_files(o.out_dir);
  const render::LookdevResult r = render::run_lookdev(in.frame, base, vary, o.out_dir);
  std::printf("lookdev: %zu variant%s of %s: build %.2f s, render %.2f s; contact sheet %s\n", r.images.size(),
              r.images.size() == 1 ? "" : "s", in.label.c_str(), r.build_seconds, r.render_seconds,
              r.contact_sheet.c_str());
}

}  // namespace bubbles
