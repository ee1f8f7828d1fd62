// The `bubbles` command: parses flags with CLI11 and calls sim/ (thin by design).
// Exit codes: 0 done, 1 failure while running, 2 bad input (scene, flags, cache).
#include <cstdio>
#include <iostream>
#include <map>
#include <string>
#include <CLI/CLI.hpp>
#include "app/bench_command.h"
#include "app/cli_args.h"
#include "app/run_command.h"
#include "app/validate_command.h"
#include "sim/core/error.h"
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
}

int cli_main(int argc, char** argv) {
  CLI::App app{"bubbles: simulates bubbly water (Hong et al. 2008, \"Bubbles Alive\")", "bubbles"};
  app.set_version_flag("--version", std::string("bubbles ") + BUBBLES_VERSION);
  app.require_subcommand(1);
  app.footer("Exit codes: 0 done, 1 failure while running, 2 bad input (scene, flags, cache).\n"
             "See README.md and docs/ (scenes.md, validation.md, performance.md).");

  // run / simulate
  RunFlags run_flags, sim_flags;
  CLI::App* run = app.add_subcommand("run", "simulate a scene (default: the built-in dam break) into DIR");
  run->add_option("SCENE", run_flags.options.scene_path, "scene file (TOML); none: the built-in default scene");
  add_run_flags(run, run_flags);
  CLI::App* simulate = app.add_subcommand("simulate", "simulate a scene file into DIR (cache, stats)");
  simulate->add_option("SCENE", sim_flags.options.scene_path, "scene file (TOML)")->required();
  add_run_flags(simulate, sim_flags);

  // validate
  CLI::App* validate = app.add_subcommand("validate", "run one named accuracy case and print its metrics");
  std::string case_name;
  bool list_cases = false, validate_json = false;
  std::map<std::string, std::string> validate_values;
  validate->add_option("CASE", case_name, "case name (see --list)");
  validate->add_flag("--list", list_cases, "list the cases and their options");
  validate->add_flag("--json", validate_json, "print exactly one JSON object on stdout");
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
    run_simulation(f.options);
    if (run->parsed())
      std::printf("images: none yet; the renderer arrives in a later issue (run == simulate for now)\n");
    return kExitOk;
  }
  if (validate->parsed()) {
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
