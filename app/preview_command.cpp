#include "app/preview_command.h"

#include <stdexcept>
#include "sim/core/error.h"

#if BUBBLES_HAVE_PREVIEW
#include <unistd.h>
#include <sys/wait.h>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include "app/render_command.h"
#include "app/shell.h"
#include "render/image/image.h"
#include "render/preview/headless_gl.h"
#include "render/preview/preview_renderer.h"
#include "render/preview/water_mesher.h"
#include "sim/core/timer.h"
#include "sim/io/atomic_file.h"
#endif

namespace bubbles {

#if !BUBBLES_HAVE_PREVIEW

// Not bad input: the build lacks the feature (exit 1).
void run_preview(const PreviewCommandOptions& o) {
  throw std::runtime_error("cannot preview " + o.input +
                           ": this build has no `bubbles preview` (OSMesa was not found at configure time; "
                           "install libosmesa6-dev, ./setup.sh, and reconfigure)");
}

#else

namespace fs = std::filesystem;

namespace {

// Encodes DIR/NNNN.png, `count` frames from `first`, into DIR/preview.mp4 (temporary name,
// then renamed). Throws WriteError when ffmpeg fails.
void encode_mp4(const std::string& dir, int first, std::size_t count, double fps) {
  const std::string mp4 = dir + "/preview.mp4", tmp = mp4 + ".tmp.mp4";
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.6g", fps);
  const std::string cmd = "ffmpeg -y -loglevel error -framerate " + std::string(rate) + " -start_number " +
                          std::to_string(first) + " -i " + shell_quote(dir + "/%04d.png") + " -frames:v " +
                          std::to_string(count) + " -pix_fmt yuv420p -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' " +
                          shell_quote(tmp);
  const int status = std::system(cmd.c_str());
  std::error_code ec;
  if (status != 0 || !fs::exists(tmp, ec)) {
    fs::remove(tmp, ec);
    throw WriteError("ffmpeg could not encode " + mp4 + " (exit status " + std::to_string(status) + ")");
  }
  fs::rename(tmp, mp4, ec);
  if (ec) throw WriteError("cannot rename " + tmp + " to " + mp4 + ": " + ec.message());
}

std::vector<int> frames_to_draw(const PreviewCommandOptions& o, const RenderSource& src) {
  if (!src.from_run()) {
    if (o.frames && (o.frames->first != 1 || o.frames->last != 1))
      throw InputError("", 0, "--frames", "a scene file has one still frame", "1 (or preview a run folder)");
    return {1};
  }
  std::vector<int> frames = cached_frames(o.input);
  if (o.frames) {
    std::vector<int> chosen;
    for (int f = o.frames->first; f <= o.frames->last; ++f) {
      if (!std::binary_search(frames.begin(), frames.end(), f))
        throw InputError(o.input + "/cache/" + frame_stem(f) + ".vdb", 0, "--frames",
                         "frame " + std::to_string(f) + " is not in the cache", "frames the run wrote");
      chosen.push_back(f);
    }
    frames = chosen;
  }
  if (frames.empty()) throw InputError(o.input + "/cache", 0, "", "the run folder holds no cached frames");
  return frames;
}

}  // namespace

void run_preview(const PreviewCommandOptions& o) {
  if (o.width && (*o.width < 1 || *o.width > 16384)) throw InputError("", 0, "--width", "out of range", "1..16384");
  if (o.height && (*o.height < 1 || *o.height > 16384)) throw InputError("", 0, "--height", "out of range", "1..16384");
  const RenderSource src = open_render_source(o.input);
  const std::vector<int> frames = frames_to_draw(o, src);
  CameraSettings camera = src.scene.render.camera;
  if (o.width) camera.width = *o.width;
  if (o.height) camera.height = *o.height;
  const render::PreviewLook look = render::preview_look(src.scene.render);

  make_directories(o.out_dir);
  remove_stale_temp_files(o.out_dir);
  std::unique_ptr<render::HeadlessGl> gl = render::make_headless_gl();
  render::PreviewRenderer renderer(*gl);
  nlohmann::json record = {{"input", o.input}, {"width", camera.width}, {"height", camera.height},
                           {"frames", nlohmann::json::array()}};
  Stopwatch wall;
  for (int f : frames) {
    const RenderInput in = load_render_frame(src, f);
    Stopwatch w;
    const render::WaterMesh water = render::mesh_water(in.frame.water);
    const double t_mesh = w.seconds();
    w.reset();
    render::BubbleLodCounts lod;
    const render::PreviewImage img = renderer.draw(in.frame, water, camera, look, &lod);
    const double t_draw = w.seconds();
    w.reset();
    render::write_png(o.out_dir + "/" + frame_stem(f) + ".png", img.width, img.height, img.rgb);
    const double t_write = w.seconds();
    if (!o.quiet) {
      std::printf("frame %d (%s): %zu water triangles, %zu bubbles, %dx%d: mesh %.3f s, draw %.3f s, write %.3f s\n",
                  f, in.label.c_str(), water.triangle_count(), in.frame.bubble_count(), img.width, img.height, t_mesh,
                  t_draw, t_write);
      std::fflush(stdout);
    }
    record["backend"] = renderer.backend();
    record["frames"].push_back({{"frame", f},
                                {"bubbles", in.frame.bubble_count()},
                                {"water_triangles", water.triangle_count()},
                                {"bubble_lod",
                                 {{"sprite", lod.tiny}, {"sphere80", lod.small}, {"sphere320", lod.medium},
                                  {"sphere1280", lod.large}}},
                                {"seconds", {{"mesh", t_mesh}, {"draw", t_draw}, {"write", t_write}}}});
    write_file_atomic(o.out_dir + "/preview.json", record.dump(2) + "\n");
  }
  bool encoded = false;
  if (o.mp4 && executable_on_path("ffmpeg")) {
    encode_mp4(o.out_dir, frames.front(), frames.size(), src.scene.output.fps);
    encoded = true;
  }
  if (!o.quiet)
    std::printf("wrote %zu preview frame%s to %s/%s in %s (%s)\n", frames.size(), frames.size() == 1 ? "" : "s",
                o.out_dir.c_str(), encoded ? " and preview.mp4" : "", format_duration(wall.seconds()).c_str(),
                renderer.backend().c_str());
}

#endif

}  // namespace bubbles
