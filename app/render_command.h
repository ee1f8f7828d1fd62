#pragma once
/// `bubbles render SCENE|DIR` and `bubbles lookdev SCENE|DIR`, and the per-frame render
/// of `bubbles run` (DESIGN "The command").
#include <optional>
#include <string>
#include <vector>
#include "app/cli_args.h"
#include "render/integrator/path_tracer.h"
#include "render/scene/render_frame.h"
#include "sim/scene/scene.h"

namespace bubbles {

/// What `render`/`lookdev` draw from: a scene file (its still frame: initial water plus
/// [[bubble]]/[[bubble_cloud]]) or a run folder (DIR/run.json names the scene;
/// DIR/cache/NNNN.vdb holds the frames). Opened once; frames are read from it one by one.
struct RenderSource {
  Scene scene;            ///< render settings, meshes, identity
  std::string run_dir;    ///< the run folder; empty for a scene file
  std::string path;       ///< as given
  bool from_run() const { return !run_dir.empty(); }
};

/// Opens `path` (scene file or run folder). Throws InputError naming the file for a
/// missing or unreadable scene, run.json or folder.
RenderSource open_render_source(const std::string& path);

/// A frame to draw and where it came from.
struct RenderInput {
  render::RenderFrame frame;   ///< what is drawn
  std::string label;           ///< where it came from ("scene still frame", "DIR/cache/0007.vdb")
};

/// Frame `frame` of `src` (a scene file has only its still frame). Throws InputError
/// naming the file for a missing or corrupt cache file, a cache from another scene (hash
/// mismatch) or a missing frame.
RenderInput load_render_frame(const RenderSource& src, int frame);

/// "0007": the 4-digit stem of frame 7's files (cache NNNN.vdb, images NNNN.png/.exr).
std::string frame_stem(int frame);

/// Frames a run folder holds (cache files present), ascending.
std::vector<int> cached_frames(const std::string& run_dir);

/// Flags of `bubbles render`.
struct RenderCommandOptions {
  std::string input;                 ///< scene file or run folder
  std::string out_dir = "render";    ///< gets NNNN.png, NNNN.exr, render.json
  std::optional<FrameRange> frames;  ///< run folder: frames to render (default all cached)
  std::optional<int> spp;            ///< overrides [render] spp
  std::optional<int> width, height;  ///< override [camera]/[render] size
  bool exr = true;                   ///< also write the linear EXR with AOVs
  bool quiet = false;
};

/// Renders the still frame of a scene, or the frames of a run folder, into out_dir.
void run_render(const RenderCommandOptions& o);

/// Renders one frame with `settings` and the environment built from
/// settings.environment (built once per run: an HDR file is read once) to `png_path`
/// (and `exr_path` unless empty); returns the seconds of {build, render, write} and the
/// rays per second.
struct FrameRenderTimes {
  double build = 0, render = 0, write = 0, rays_per_second = 0;
};
FrameRenderTimes render_frame_to_files(const render::RenderFrame& frame, const RenderSettings& settings,
                                       const render::Environment& env, const std::string& png_path,
                                       const std::string& exr_path);

/// Flags of `bubbles lookdev`.
struct LookdevCommandOptions {
  std::string input;                 ///< scene file or run folder
  int frame = 1;
  std::vector<std::string> vary;     ///< "KEY=V1,V2,..." each
  std::string out_dir = "lookdev";
  std::optional<int> spp;
  std::optional<int> width, height;
};

/// Renders the frame under every combination of the varied settings; writes the single
/// images and the contact sheet.
void run_lookdev_command(const LookdevCommandOptions& o);

}  // namespace bubbles
