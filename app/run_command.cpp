#include "app/run_command.h"

#include <cstdio>
#include <filesystem>
#include <optional>
#include <nlohmann/json.hpp>
#include "app/progress.h"
#include "app/render_command.h"
#include "render/scene/frame_builder.h"
#include "sim/sph/bubble_system.h"
#include "sim/backend/backend.h"
#include "sim/core/error.h"
#include "sim/core/timer.h"
#include "sim/io/atomic_file.h"
#include "sim/io/stats_log.h"
#include "sim/io/vdb_cache.h"
#include "sim/scene/scene_loader.h"
#include "sim/solver/simulation.h"

namespace bubbles {

namespace {

// Everything run.json records; rewritten atomically after every frame.
struct RunRecord {
  nlohmann::json head;        // scene, version, backend, seed, frame range
  int frames_done = 0;        // frames simulated so far
  int frames_written = 0;     // cache files written so far
  PhaseTimes phase_totals;    // summed per-frame phase seconds
  Stopwatch wall;

  nlohmann::json to_json(const std::string& status, const std::string& error = {}) const {
    nlohmann::json j = head;
    j["status"] = status;
    if (!error.empty()) j["error"] = error;
    j["frames"]["simulated"] = frames_done;
    j["frames"]["written"] = frames_written;
    nlohmann::json phases = nlohmann::json::object();
    for (const auto& [name, s] : phase_totals) phases[name] = s;
    j["seconds"] = {{"total", wall.seconds()}, {"phases", phases}};
    return j;
  }
};

void write_run_json(const std::string& dir, const nlohmann::json& j) {
  write_file_atomic(dir + "/run.json", j.dump(2) + "\n");
}

}  // namespace

void run_simulation(const RunOptions& o) {
  // Step 1: inputs (all InputError, exit 2, before anything is written).
  const Backend backend_kind = resolve_backend(o.device);  // the one dispatch point
  const std::string backend = backend_name(backend_kind);
  const std::string device = backend_device_name(backend_kind);
  const Scene scene = o.scene_path.empty() ? builtin_default_scene() : load_scene_file(o.scene_path);
  const FrameRange range = o.frames.value_or(FrameRange{1, scene.output.frames});
  const bool write_cache = scene.output.write_vdb;
  const bool write_images = o.render_frames && scene.render.enabled;
  // Built once: an HDR environment is read from disk once per run, not per frame.
  std::optional<render::Environment> env;
  if (write_images) env.emplace(scene.render.environment);

  std::printf("scene: %s (%s)\nbackend: %s (%s)\n", scene.name.c_str(), scene.source_file.c_str(), backend.c_str(),
              device.c_str());
  std::fflush(stdout);

  // Step 2: the output folder.
  const std::string dir = o.out_dir;
  const std::string cache_dir = dir + "/cache";
  const std::string image_dir = dir + "/images";
  make_directories(write_cache ? cache_dir : dir);
  if (write_images) make_directories(image_dir);
  remove_stale_temp_files(dir);  // left by a run that was killed mid-write
  if (write_cache) remove_stale_temp_files(cache_dir);
  if (write_images) remove_stale_temp_files(image_dir);
  StatsLog stats(dir);

  RunRecord rec;
  rec.head = {
      {"scene_file", scene.source_file},
      {"scene_name", scene.name},
      {"scene_hash", scene.hash},
      {"version", o.version},
      {"backend", backend},
      {"device", device},
      {"device_requested", o.device},
      {"seed", scene.seed},
      {"frames", {{"first", range.first}, {"last", range.last}, {"fps", scene.output.fps}}},
      {"grid", {{"res", {scene.domain.res.x, scene.domain.res.y, scene.domain.res.z}}, {"dx", scene.domain.dx},
                {"origin", {scene.domain.min.x, scene.domain.min.y, scene.domain.min.z}}}},
      {"outputs",
       {{"cache", write_cache ? "cache/NNNN.vdb" : ""},
        {"images", write_images ? "images/NNNN.png, images/NNNN.exr" : ""},
        {"stats", "stats.jsonl"}}},
  };
  write_run_json(dir, rec.to_json("running"));

  // Step 3: frames. Frames before range.first are simulated (the state needs them) but
  // not cached.
  Progress progress(stdout, Progress::style_for(stdout, o.quiet), range.last);
  try {
    Simulation sim(scene, backend_kind);
    for (int f = 1; f <= range.last; ++f) {
      FrameStats fs = sim.advance_frame();
      if (write_cache && f >= range.first) {
        Stopwatch w;
        write_surface_vdb(cache_dir + "/" + frame_file_name(fs.frame), sim.grid(), sim.phi(),
                          FrameMeta{fs.frame, fs.time, scene.hash, o.version});
        fs.seconds["write"] = w.seconds();
        ++rec.frames_written;
      }
      if (write_images && f >= range.first) {
        RenderSettings rs = scene.render;
        rs.seed = scene.seed + uint64_t(f);  // a fresh noise pattern per frame, same for the same run
        const render::RenderFrame frame = render::frame_from_state(
            scene, sim.grid(), sim.phi(), sim.bubbles() ? &sim.bubbles()->particles() : nullptr, fs.frame, fs.time);
        const std::string stem = image_dir + "/" + frame_stem(fs.frame);
        const FrameRenderTimes t = render_frame_to_files(frame, rs, *env, stem + ".png", stem + ".exr");
        fs.seconds["render"] = t.build + t.render + t.write;
      }
      stats.append(frame_stats_json(fs));
      rec.frames_done = f;
      for (const auto& [name, s] : fs.seconds) rec.phase_totals[name] += s;
      write_run_json(dir, rec.to_json(f == range.last ? "done" : "running"));
      progress.frame_done(f, fs.time, sim.steps_taken());
    }
  } catch (const std::exception& e) {
    progress.finish();
    // Record the failure beside the frames that did finish; keep the original error
    // if even that cannot be written.
    try {
      write_run_json(dir, rec.to_json("failed", e.what()));
    } catch (const std::exception&) {
    }
    throw;
  }
  progress.finish();

  std::printf("wrote %d frame%s to %s/ (%scache/, %simages/, stats.jsonl, run.json) in %s\n", rec.frames_written,
              rec.frames_written == 1 ? "" : "s", dir.c_str(), write_cache ? "" : "no ", write_images ? "" : "no ",
              format_duration(rec.wall.seconds()).c_str());
}

}  // namespace bubbles
