// The `bubbles` command: parses flags with CLI11 and calls sim/ (thin by design).
// Exit codes: 0 done, 1 failure while running, 2 bad input (scene, flags, cache).
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <CLI/CLI.hpp>
#include "app/bench_command.h"
#ifdef BUBBLES_HAVE_VULKAN
#include "sim/vulkan/vulkan_check.h"
#endif
#include "app/cli_args.h"
#include "app/info_command.h"
#include "app/preview_command.h"
#include "app/render_command.h"
#include "app/run_command.h"
#include "app/validate_command.h"
#include "sim/core/error.h"
#include "render/bench/render_bench.h"
#include "render/lookdev/lookdev.h"
#include "sim/io/atomic_file.h"

#ifndef BUBBLES_VERSION
#error "BUBBLES_VERSION must be defined by the build"
#endif

namespace bubbles {
namespace {

constexpr int kExitOk = 0, kExitFailure = 1, kExitBadInput = 2;

// Flags shared by `run` and `simulate`.
struct RunFlags {
  RunOptions options;
  std::string frames;
};

void add_run_flags(CLI::App* cmd, RunFlags& f) {
  cmd->add_option("-o,--output", f.options.out_dir, "output folder: cache/NNNN.vdb, stats.jsonl, run.json")
      ->capture_default_str();
  cmd->add_option("--frames", f.frames, "frames to write, A-B (1-based, inclusive) or N; default: all of the scene's");
  cmd->add_option("--device", f.options.device, "compute backend: auto (the best available), cpu, vulkan")
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", f.options.quiet, "no progress output");
  cmd->add_flag("--resume", f.options.resume,
                "continue the run in DIR from its latest checkpoint (same scene; CPU backend)");
}

int cli_main(int argc, char** argv) {
  CLI::App app{"bubbles: simulates bubbly water (Hong et al. 2008, \"Bubbles Alive\")", "bubbles"};
  app.set_version_flag("--version", std::string("bubbles ") + BUBBLES_VERSION);
  app.require_subcommand(1);
  app.footer("Exit codes: 0 done, 1 failure while running, 2 bad input (scene, flags, cache).\n"
             "See README.md and docs/ (scenes.md, validation.md, performance.md).");

  // run / simulate
  RunFlags run_flags, sim_flags;
  CLI::App* run = app.add_subcommand("run", "simulate and render a scene (default: the built-in rising bubbles) into DIR");
  run->add_option("SCENE", run_flags.options.scene_path, "scene file (TOML); none: the built-in default scene");
  add_run_flags(run, run_flags);
  bool run_no_exr = false;
  run->add_flag("--no-exr", run_no_exr, "write only the PNG of each frame (no linear EXR with AOVs)");
  CLI::App* simulate = app.add_subcommand("simulate", "simulate a scene file into DIR (cache, stats)");
  simulate->add_option("SCENE", sim_flags.options.scene_path, "scene file (TOML)")->required();
  add_run_flags(simulate, sim_flags);

  // render / lookdev
  RenderCommandOptions render_opts;
  std::string render_frames;
  int render_spp = 0, render_width = 0, render_height = 0;
  bool render_no_exr = false;
  CLI::App* render_cmd = app.add_subcommand("render", "render a scene's still frame, or the frames of a run folder, "
                                                       "to DIR/NNNN.png and NNNN.exr (linear, with depth/normal/mask AOVs)");
  render_cmd->add_option("INPUT", render_opts.input, "scene file (TOML) or a run folder written by `bubbles run`")
      ->required();
  render_cmd->add_option("-o,--output", render_opts.out_dir, "output folder")->capture_default_str();
  render_cmd->add_option("--frames", render_frames, "run folder: frames A-B or N to render (default: all cached)");
  render_cmd->add_option("--spp", render_spp, "samples per pixel (default: the scene's [render] spp)");
  render_cmd->add_option("--width", render_width, "image width in pixels (default: the scene's)");
  render_cmd->add_option("--height", render_height, "image height in pixels (default: the scene's)");
  render_cmd->add_flag("--no-exr", render_no_exr, "write only the PNG");
  render_cmd->add_flag("-q,--quiet", render_opts.quiet, "no progress output");

  LookdevCommandOptions look_opts;
  int look_spp = 0, look_width = 0, look_height = 0;
  CLI::App* lookdev = app.add_subcommand("lookdev", "render one frame under every combination of --vary settings "
                                                    "and write a labelled contact sheet");
  lookdev->add_option("INPUT", look_opts.input, "scene file (TOML) or a run folder")->required();
  lookdev->add_option("--frame", look_opts.frame, "frame of a run folder (a scene file has frame 1)")
      ->check(CLI::Range(1, kMaxFrameNumber))
      ->capture_default_str();
  std::string vary_help = "KEY=V1,V2,... (repeatable); keys:";
  for (const auto& [key, what] : render::lookdev_keys()) vary_help += " " + key;
  lookdev->add_option("--vary", look_opts.vary, vary_help)->required();
  lookdev->add_option("-o,--output", look_opts.out_dir, "output folder")->capture_default_str();
  lookdev->add_option("--spp", look_spp, "samples per pixel (default: the scene's)");
  lookdev->add_option("--width", look_width, "image width in pixels (default: the scene's)");
  lookdev->add_option("--height", look_height, "image height in pixels (default: the scene's)");

  // preview / info
  PreviewCommandOptions preview_opts;
  std::string preview_frames;
  int preview_width = 0, preview_height = 0;
  bool preview_no_mp4 = false;
  CLI::App* preview = app.add_subcommand("preview", "rasterise a scene's still frame, or the frames of a run folder, "
                                                    "headless (OSMesa) to DIR/NNNN.png and DIR/preview.mp4");
  preview->add_option("INPUT", preview_opts.input, "scene file (TOML) or a run folder written by `bubbles run`")
      ->required();
  preview->add_option("-o,--output", preview_opts.out_dir, "output folder")->capture_default_str();
  preview->add_option("--frames", preview_frames, "run folder: frames A-B or N to draw (default: all cached)");
  preview->add_option("--width", preview_width, "image width in pixels (default: the scene's)");
  preview->add_option("--height", preview_height, "image height in pixels (default: the scene's)");
  preview->add_flag("--no-mp4", preview_no_mp4, "do not encode preview.mp4");
  preview->add_flag("-q,--quiet", preview_opts.quiet, "no progress output");
  InfoCommandOptions info_opts;
  CLI::App* info = app.add_subcommand("info", "print what a cache file holds (grids, bubbles, metadata), or a run "
                                              "folder's frames, steps and simulation/render seconds");
  info->add_option("PATH", info_opts.path, "a cache file (DIR/cache/NNNN.vdb) or a run folder (DIR)")->required();
  info->add_flag("--json", info_opts.json, "print exactly one JSON object on stdout");
  info->add_flag("--per-frame", info_opts.per_frame, "run folder: one line per frame");

  // validate
  CLI::App* validate = app.add_subcommand("validate", "run one named accuracy case and print its metrics, or with --all "
                                                       "the whole validation plan and its report");
  std::string case_name;
  bool list_cases = false, validate_json = false;
  std::map<std::string, std::string> validate_values;
  validate->add_option("CASE", case_name, "case name (see --list)");
  validate->add_flag("--list", list_cases, "list the cases and their options");
  validate->add_flag("--json", validate_json, "print exactly one JSON object on stdout");
  bool validate_all = false, validate_quick = false;
  std::string report_dir;
  validate->add_flag("--all", validate_all, "run the whole validation plan (every case, several settings each)");
  validate->add_flag("--quick", validate_quick, "with --all: the quick plan (minutes) instead of the full one");
  CLI::Option* report_opt = validate->add_option(
      "--report", report_dir, "with --all: write DIR/validation.md, DIR/validation/<case>.png and results.json");
  const std::vector<std::string> option_names = validate_option_names();
  std::map<std::string, CLI::Option*> validate_opts;
  std::map<std::string, std::string> validate_raw;
  for (const std::string& name : option_names)
    validate_opts[name] = validate->add_option("--" + name, validate_raw[name], "case option (see --list)");

  // bench
  CLI::App* bench = app.add_subcommand("bench", "performance measurements");
  bench->require_subcommand(1);
  CLI::App* bench_projection = bench->add_subcommand("projection", "time one pressure projection per grid size, "
                                                                   "with the machine's triad bandwidth");
  std::string sizes_text = kDefaultBenchSizes;
  int repeats = 3;
  bool bench_json = false;
  bench_projection->add_option("--sizes", sizes_text, "grid sizes NXxNYxNZ, comma-separated")->capture_default_str();
  bench_projection->add_option("--repeats", repeats, "timed projections per size")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  bench_projection->add_flag("--json", bench_json, "print exactly one JSON object on stdout");
  CLI::App* bench_sph = bench->add_subcommand("sph", "time SPH bubble substeps (neighbours, density, forces, "
                                                     "coupling, reactions, move, pop) per bubble count");
  std::string counts_text = kDefaultSphBenchCounts;
  int sph_repeats = 3, sph_substeps = 10;
  float per_cell = 1.5f;
  bench_sph->add_option("--counts", counts_text, "bubble counts, comma-separated")->capture_default_str();
  bench_sph->add_option("--repeats", sph_repeats, "timed grid steps per count")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  bench_sph->add_option("--substeps", sph_substeps, "substeps per grid step")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  bench_sph->add_option("--per-cell", per_cell, "bubbles per grid cell in the occupied box")
      ->check(CLI::Range(0.01, 100.0))
      ->capture_default_str();
  bench_sph->add_flag("--json", bench_json, "print exactly one JSON object on stdout");
  CLI::App* bench_render = bench->add_subcommand("render", "BVH build and rays per second of the CSG renderer per "
                                                           "bubble count, a full frame, and the OpenVDB voxel baseline");
  render::RenderBenchOptions render_bench;
  std::string render_counts_text = "1000,100000,1000000";
  bool render_bench_no_frame = false, render_bench_no_voxel = false;
  bench_render->add_option("--counts", render_counts_text, "bubble counts, comma-separated")->capture_default_str();
  bench_render->add_option("--width", render_bench.width, "full-frame width")->check(CLI::Range(1, 16384))->capture_default_str();
  bench_render->add_option("--height", render_bench.height, "full-frame height")->check(CLI::Range(1, 16384))->capture_default_str();
  bench_render->add_option("--spp", render_bench.spp, "full-frame samples per pixel")->check(CLI::Range(1, 65536))->capture_default_str();
  bench_render->add_option("--frame-bubbles", render_bench.frame_bubbles, "bubbles in the full frame")
      ->check(CLI::Range(int64_t(0), int64_t(100000000)))
      ->capture_default_str();
  bench_render->add_option("--repeats", render_bench.repeats, "builds timed per count (median)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  bench_render->add_flag("--no-frame", render_bench_no_frame, "skip the full frame");
  bench_render->add_flag("--no-voxel", render_bench_no_voxel, "skip the OpenVDB voxel baseline");
  bench_render->add_flag("--json", bench_json, "print exactly one JSON object on stdout");
  CLI::App* bench_step = bench->add_subcommand("step", "wall seconds per whole grid step of a scene with N "
                                                       "bubbles, on the CPU path or the Vulkan device");
  std::string step_scene, step_device = "vulkan";
  int64_t step_bubbles = 100000;
  int step_steps = 3, step_cells = 0;
  bench_step->add_option("--scene", step_scene, "scene file (default: scenes/rising_bubbles.toml, 128x256x128)");
  bench_step->add_option("--device", step_device, "cpu or vulkan")->capture_default_str();
  bench_step->add_option("--bubbles", step_bubbles, "bubbles emitted in the first step")
      ->check(CLI::Range(int64_t(0), int64_t(100000000)))
      ->capture_default_str();
  bench_step->add_option("--steps", step_steps, "timed steps after the first")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  bench_step->add_option("--cells", step_cells, "cells along x instead of the scene's domain.cells (same box)")
      ->check(CLI::Range(1, 4096));
  bench_step->add_flag("--json", bench_json, "print exactly one JSON object on stdout");
  CLI::App* bench_kernels = bench->add_subcommand("kernels", "per-kernel time and bandwidth of the Vulkan kernel "
                                                             "families, on the CPU path or the device");
  std::string kernels_device = "vulkan", kernels_families;
  int kernels_repeats = 5;
  bool kernels_small = false;
  bench_kernels->add_option("--device", kernels_device, "cpu (the CPU functions the kernels mirror) or vulkan")
      ->capture_default_str();
  bench_kernels->add_option("--families", kernels_families, "kernel families, comma-separated (default: all built)");
  bench_kernels->add_option("--repeats", kernels_repeats, "timed calls per kernel (median)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  bench_kernels->add_flag("--small", kernels_small, "only 128^3 and 100k bubbles (skip 256x128x128 and 1M)");
  bench_kernels->add_flag("--json", bench_json, "print exactly one JSON object on stdout");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help/version (code 0) or the error
    return code == 0 ? kExitOk : kExitBadInput;
  }

  if (run->parsed() || simulate->parsed()) {
    RunFlags& f = run->parsed() ? run_flags : sim_flags;
    if (!f.frames.empty()) f.options.frames = parse_frame_range(f.frames);
    f.options.version = BUBBLES_VERSION;
    f.options.render_frames = run->parsed();
    f.options.exr = !(run->parsed() && run_no_exr);
    run_simulation(f.options);
    return kExitOk;
  }
  if (render_cmd->parsed()) {
    if (!render_frames.empty()) render_opts.frames = parse_frame_range(render_frames);
    if (render_cmd->count("--spp")) render_opts.spp = render_spp;
    if (render_cmd->count("--width")) render_opts.width = render_width;
    if (render_cmd->count("--height")) render_opts.height = render_height;
    render_opts.exr = !render_no_exr;
    run_render(render_opts);
    return kExitOk;
  }
  if (preview->parsed()) {
    if (!preview_frames.empty()) preview_opts.frames = parse_frame_range(preview_frames);
    if (preview->count("--width")) preview_opts.width = preview_width;
    if (preview->count("--height")) preview_opts.height = preview_height;
    preview_opts.mp4 = !preview_no_mp4;
    run_preview(preview_opts);
    return kExitOk;
  }
  if (info->parsed()) {
    run_info(info_opts);
    return kExitOk;
  }
  if (lookdev->parsed()) {
    if (lookdev->count("--spp")) look_opts.spp = look_spp;
    if (lookdev->count("--width")) look_opts.width = look_width;
    if (lookdev->count("--height")) look_opts.height = look_height;
    run_lookdev_command(look_opts);
    return kExitOk;
  }
  if (validate->parsed()) {
    if (!validate_all && (validate_quick || report_opt->count() > 0))
      throw InputError("", 0, validate_quick ? "--quick" : "--report", "is an option of --all only",
                       "bubbles validate --all [--quick] [--report DIR] [--json]");
    if (validate_all) {
      if (!case_name.empty())
        throw InputError("", 0, "CASE", "--all runs the whole plan: give no case name with it ('" + case_name + "')",
                         "bubbles validate --all [--quick] [--report DIR] [--json]");
      if (list_cases) throw InputError("", 0, "--list", "cannot be combined with --all", "one of --list, --all, CASE");
      for (const auto& [name, opt] : validate_opts)
        if (opt->count() > 0)
          throw InputError("", 0, "--" + name, "case options cannot be given with --all (the plan sets them)",
                           "--quick, --report DIR, --json");
      if (report_opt->count() > 0 && report_dir.empty())
        throw InputError("", 0, "--report", "needs a folder", "a writable folder path");
      ValidateAllOptions all;
      all.quick = validate_quick;
      all.report_dir = report_dir;
      all.json = validate_json;
      all.command = "bubbles";
      for (int i = 1; i < argc; ++i) all.command += std::string(" ") + argv[i];
      all.version = BUBBLES_VERSION;
#ifdef BUBBLES_SOURCE_DIR
      all.source_dir = BUBBLES_SOURCE_DIR;
#endif
      return run_validate_all(all);
    }
    if (list_cases) {
      std::fputs(validation_case_list(validate_json).c_str(), stdout);
      return kExitOk;
    }
    if (case_name.empty()) throw InputError("", 0, "CASE", "name a validation case", "see `bubbles validate --list`");
    for (const auto& [name, opt] : validate_opts)
      if (opt->count() > 0) validate_values[name] = validate_raw[name];
    const nlohmann::json result = run_validation_case(case_name, validate_values);
    if (validate_json) std::cout << result.dump(2) << "\n";
    else std::cout << key_value_lines(result);
    return kExitOk;
  }
  if (bench_projection->parsed()) {
    const nlohmann::json result = run_projection_benchmark(parse_grid_sizes(sizes_text), repeats);
    if (bench_json) std::cout << result.dump(2) << "\n";
    else std::cout << projection_bench_text(result);
    return kExitOk;
  }
  if (bench_sph->parsed()) {
    const nlohmann::json result =
        run_sph_benchmark(parse_bubble_counts(counts_text), sph_repeats, sph_substeps, per_cell);
    if (bench_json) std::cout << result.dump(2) << "\n";
    else std::cout << sph_bench_text(result);
    return kExitOk;
  }
  if (bench_step->parsed()) {
    if (step_scene.empty()) {
      step_scene = "scenes/rising_bubbles.toml";
#ifdef BUBBLES_SOURCE_DIR
      if (!std::filesystem::exists(step_scene)) step_scene = std::string(BUBBLES_SOURCE_DIR) + "/" + step_scene;
#endif
    }
    const nlohmann::json result = run_step_benchmark(step_scene, step_device, step_bubbles, step_steps, step_cells);
    if (bench_json) std::cout << result.dump(2) << "\n";
    else std::cout << step_bench_text(result);
    return kExitOk;
  }
  if (bench_kernels->parsed()) {
    std::vector<std::string> families;
    std::stringstream list(kernels_families);
    for (std::string f; std::getline(list, f, ',');)
      if (!f.empty()) families.push_back(f);
    const nlohmann::json result = run_kernel_benchmark(kernels_device, families, kernels_repeats, !kernels_small);
    if (bench_json) std::cout << result.dump(2) << "\n";
    else std::cout << kernel_bench_text(result);
    return kExitOk;
  }
  if (bench_render->parsed()) {
    render_bench.bubble_counts.clear();
    for (size_t n : parse_bubble_counts(render_counts_text)) render_bench.bubble_counts.push_back(int64_t(n));
    render_bench.full_frame = !render_bench_no_frame;
    render_bench.voxel_baseline = !render_bench_no_voxel;
    const nlohmann::json result = render::run_render_bench(render_bench, bench_json);
    if (bench_json) std::cout << result.dump(2) << "\n";
    return kExitOk;
  }
  return kExitBadInput;  // unreachable: a subcommand is required
}

}  // namespace
}  // namespace bubbles

int main(int argc, char** argv) {
  try {
    return bubbles::cli_main(argc, argv);
  } catch (const bubbles::InputError& e) {
    std::fflush(stdout);
    std::cerr << "bubbles: error: " << e.what() << "\n";
    return bubbles::kExitBadInput;
  } catch (const bubbles::NumericalError& e) {
    std::fflush(stdout);
    std::cerr << "bubbles: numerical failure: " << e.what() << "\n"
              << "(every finished frame is on disk)\n";
    return bubbles::kExitFailure;
#ifdef BUBBLES_HAVE_VULKAN
  } catch (const bubbles::gpu::DeviceLostError& e) {
    std::fflush(stdout);
    std::cerr << "bubbles: the Vulkan device was lost: " << e.what() << "\n"
              << "(every finished frame is on disk; rerun with --device cpu to continue without the device)\n";
    return bubbles::kExitFailure;
#endif
  } catch (const bubbles::WriteError& e) {
    std::fflush(stdout);
    std::cerr << "bubbles: write failed: " << e.what() << "\n";
    return bubbles::kExitFailure;
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::cerr << "bubbles: failed: " << e.what() << "\n";
    return bubbles::kExitFailure;
  }
}
