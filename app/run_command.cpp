#include "app/run_command.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <nlohmann/json.hpp>
#include "app/progress.h"
#include "app/render_command.h"
#include "app/run_record.h"
#include "render/scene/frame_builder.h"
#include "sim/sph/bubble_system.h"
#include "sim/backend/backend.h"
#include "sim/core/error.h"
#include "sim/core/state_archive.h"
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

// The simulation's bubbles as the cache stores them (position, radius, velocity).
std::vector<CachedBubble> cached_bubbles(const Simulation& sim) {
  std::vector<CachedBubble> out;
  if (!sim.bubbles()) return out;
  const BubbleParticles& p = sim.bubbles()->particles();
  out.resize(p.size());
  for (size_t n = 0; n < p.size(); ++n) out[n] = {p.position(n), p.radius[n], p.velocity(n)};
  return out;
}

// Checkpoints: DIR/checkpoint/NNNN.ckpt, the frame number in the name.
std::vector<std::pair<int, std::string>> checkpoints_in(const std::string& ckpt_dir) {
  std::vector<std::pair<int, std::string>> found;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(ckpt_dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() != 9 || name.substr(4) != ".ckpt") continue;
    if (name.find_first_not_of("0123456789") < 4) continue;
    found.emplace_back(std::stoi(name.substr(0, 4)), e.path().string());
  }
  std::sort(found.begin(), found.end());
  return found;
}

// What a resumed run needs besides the solver state.
struct ResumePoint {
  int frame = 0;            // last frame the checkpoint holds
  int frames_written = 0;
  PhaseTimes phase_totals;
};

// Checks that DIR belongs to `scene` and loads its latest checkpoint into sim.
ResumePoint resume_from(const std::string& dir, const Scene& scene, const std::string& version, Simulation& sim) {
  const std::string run_json = run_record_path(dir);
  const nlohmann::json j = read_run_record(dir, "nothing to resume");
  const std::string hash = j.value("scene_hash", std::string());
  if (hash.empty()) throw InputError(run_json, 0, "scene_hash", "run.json records no scene hash", "a folder written by `bubbles run`");
  if (hash != scene.hash)
    throw InputError(run_json, 0, "scene_hash",
                     "the run folder was written by another scene (" + hash + ", this scene is " + scene.hash + ")",
                     "the scene file the folder was made with, or a new -o folder");
  const auto found = checkpoints_in(dir + "/checkpoint");
  if (found.empty()) return {};
  const StateReader r = StateReader::from_file(found.back().second);
  const nlohmann::json meta = nlohmann::json::parse(r.bytes("meta"), nullptr, false);
  if (meta.is_discarded() || meta.value("scene_hash", "") != scene.hash)
    r.mismatch("meta", "written by another scene");
  if (meta.value("version", "") != version)
    r.mismatch("meta", "written by bubbles " + meta.value("version", "?") + ", this is " + version);
  sim.load_state(r);
  ResumePoint p;
  p.frame = meta["frame"].get<int>();
  p.frames_written = meta["frames_written"].get<int>();
  for (const auto& [name, v] : meta["phase_totals"].items()) p.phase_totals[name] = v.get<double>();
  return p;
}

// Writes frame f's checkpoint, then removes the older ones.
void write_checkpoint(const std::string& ckpt_dir, int f, const Simulation& sim, const Scene& scene,
                      const std::string& version, int frames_written, const PhaseTimes& totals) {
  nlohmann::json meta = {{"scene_hash", scene.hash}, {"version", version}, {"frame", f},
                         {"frames_written", frames_written}, {"time", sim.time()}, {"steps", sim.steps_taken()}};
  meta["phase_totals"] = nlohmann::json::object();
  for (const auto& [name, s] : totals) meta["phase_totals"][name] = s;
  StateWriter w;
  w.put_bytes("meta", meta.dump());
  sim.save_state(w);
  const std::string path = ckpt_dir + "/" + frame_stem(f) + ".ckpt";
  write_file_atomic(path, w.bytes());
  for (const auto& [frame, old] : checkpoints_in(ckpt_dir))
    if (frame != f) std::filesystem::remove(old);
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
  const std::string image_dir = dir + "/frames";
  const std::string ckpt_dir = dir + "/checkpoint";
  const bool checkpoints = scene.output.checkpoint_every > 0 && backend_kind == Backend::Cpu;
  if (o.resume && backend_kind != Backend::Cpu)
    throw InputError("", 0, "--resume", "a run resumes on the CPU backend only (checkpoints hold host state)",
                     "--device cpu");
  Simulation sim(scene, backend_kind);
  ResumePoint resumed;
  if (o.resume) {
    resumed = resume_from(dir, scene, o.version, sim);
    if (resumed.frame == 0) std::printf("no checkpoint in %s: starting from frame 1\n", dir.c_str());
    else std::printf("resuming after frame %d (t=%.3f s)\n", resumed.frame, sim.time());
  }
  make_directories(write_cache ? cache_dir : dir);
  if (write_images) make_directories(image_dir);
  if (checkpoints) make_directories(ckpt_dir);
  remove_stale_temp_files(dir);  // left by a run that was killed mid-write
  if (write_cache) remove_stale_temp_files(cache_dir);
  if (write_images) remove_stale_temp_files(image_dir);
  if (checkpoints) remove_stale_temp_files(ckpt_dir);
  if (scene.output.checkpoint_every > 0 && !checkpoints)
    std::printf("note: checkpoints are written on the CPU backend only; this run writes none\n");
  // The scene's text beside the frames, so `render`/`preview DIR` work where only the run
  // folder is visible (docs/farm.md).
  write_file_atomic(dir + "/scene.toml", scene.source_text);
  StatsLog stats = resumed.frame > 0 ? StatsLog(dir, resumed.frame) : StatsLog(dir);

  RunRecord rec;
  rec.frames_done = resumed.frame;
  rec.frames_written = resumed.frames_written;
  rec.phase_totals = resumed.phase_totals;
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
        {"frames", write_images ? (o.exr ? "frames/NNNN.png, frames/NNNN.exr" : "frames/NNNN.png") : ""},
        {"stats", "stats.jsonl"},
        {"checkpoint", checkpoints ? "checkpoint/NNNN.ckpt (every " + std::to_string(scene.output.checkpoint_every) +
                                         " frames, the latest kept)"
                                   : ""}}},
  };
  if (resumed.frame > 0) rec.head["resumed_after_frame"] = resumed.frame;
  write_run_json(dir, rec.to_json("running"));

  // Step 3: frames. Frames before range.first are simulated (the state needs them) but
  // not cached.
  Progress progress(stdout, Progress::style_for(stdout, o.quiet), range.last, resumed.frame);
  try {
    for (int f = resumed.frame + 1; f <= range.last; ++f) {
      progress.phase(f, "simulate");
      FrameStats fs = sim.advance_frame();
      if (write_cache && f >= range.first) {
        Stopwatch w;
        write_frame_vdb(cache_dir + "/" + frame_file_name(fs.frame), sim.grid(), sim.phi(), cached_bubbles(sim),
                        FrameMeta{fs.frame, fs.time, scene.hash, o.version});
        fs.seconds["write"] = w.seconds();
        ++rec.frames_written;
      }
      if (write_images && f >= range.first) {
        progress.phase(f, "render");
        RenderSettings rs = scene.render;
        rs.seed = scene.seed + uint64_t(f);  // a fresh noise pattern per frame, same for the same run
        const render::RenderFrame frame = render::frame_from_state(
            scene, sim.grid(), sim.phi(), sim.bubbles() ? &sim.bubbles()->particles() : nullptr, fs.frame, fs.time);
        const std::string stem = image_dir + "/" + frame_stem(fs.frame);
        const FrameRenderTimes t = render_frame_to_files(frame, rs, *env, stem + ".png", o.exr ? stem + ".exr" : "");
        fs.seconds["render"] = t.build + t.render + t.write;
      }
      stats.append(frame_stats_json(fs));
      rec.frames_done = f;
      for (const auto& [name, s] : fs.seconds) rec.phase_totals[name] += s;
      if (checkpoints && f % scene.output.checkpoint_every == 0 && f < range.last)
        write_checkpoint(ckpt_dir, f, sim, scene, o.version, rec.frames_written, rec.phase_totals);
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

  std::printf("wrote %d frame%s to %s/ (%scache/, %sframes/, stats.jsonl, run.json) in %s\n", rec.frames_written,
              rec.frames_written == 1 ? "" : "s", dir.c_str(), write_cache ? "" : "no ", write_images ? "" : "no ",
              format_duration(rec.wall.seconds()).c_str());
}

}  // namespace bubbles
