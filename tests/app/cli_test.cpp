// Runs the built `bubbles` binary and checks what a user sees: exit codes (0 done,
// 1 failure, 2 bad input), messages and the files a run leaves.
#include <sys/wait.h>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include "sim/io/vdb_cache.h"
#include "sim/validation/validation.h"
#include "run_bubbles.h"
#include "test_dir.h"

namespace bubbles {
namespace {

using testing::TestDir;
using testing::read_all;
using testing::Result;
using testing::contains;
using testing::run_bubbles;
using testing::write_text;

// A 16 x 16 x 1 slab dam break: two frames take well under a second.
const char* kTinyScene = R"(
[scene]
name = "tiny"
seed = 3
[domain]
min = [0.0, 0.0, 0.0]
max = [0.4, 0.4, 0.025]
cells = 16
slab = true
[[water]]
shape = "box"
min = [0.0, 0.0, 0.0]
max = [0.15, 0.25, 0.025]
[output]
frames = 2
fps = 24.0
)";

// A 3D 12^3 pool with two bubbles and tiny render settings: renders in well under a second.
const char* kTinyRenderScene = R"(
[scene]
name = "tiny-render"
seed = 5
[domain]
min = [0.0, 0.0, 0.0]
max = [0.12, 0.12, 0.12]
cells = 12
[[water]]
shape = "box"
min = [0.02, 0.02, 0.02]
max = [0.10, 0.07, 0.10]
[[bubble]]
center = [0.06, 0.05, 0.06]
radius = 0.008
[[bubble]]
center = [0.066, 0.05, 0.06]
radius = 0.008
[render]
width = 24
height = 16
spp = 2
[floor]
[output]
frames = 2
fps = 24.0
)";

TEST(Cli, HelpOfTheCommandAndEachSubcommandExitsZero) {
  TestDir dir;
  const Result top = run_bubbles(dir, "--help");
  EXPECT_EQ(top.exit_code, 0) << top.err;
  for (const char* sub : {"run", "simulate", "render", "lookdev", "validate", "bench"})
    EXPECT_TRUE(contains(top.out, sub)) << sub;
  for (const char* sub : {"run", "simulate", "render", "lookdev", "validate", "bench", "bench projection",
                          "bench sph", "bench render"}) {
    const Result r = run_bubbles(dir, std::string(sub) + " --help");
    EXPECT_EQ(r.exit_code, 0) << sub << ": " << r.err;
    EXPECT_TRUE(contains(r.out, "Usage")) << sub << ": " << r.out;
  }
}

TEST(Cli, VersionPrintsTheProjectVersion) {
  TestDir dir;
  const Result r = run_bubbles(dir, "--version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(contains(r.out, BUBBLES_VERSION)) << r.out;
}

TEST(Cli, MissingSubcommandAndUnknownFlagsExitTwo) {
  TestDir dir;
  EXPECT_EQ(run_bubbles(dir, "").exit_code, 2);
  EXPECT_EQ(run_bubbles(dir, "frobnicate").exit_code, 2);
  EXPECT_EQ(run_bubbles(dir, "run --no-such-flag").exit_code, 2);
  EXPECT_EQ(run_bubbles(dir, "simulate").exit_code, 2);  // SCENE is required
}

TEST(Cli, BadSceneFileExitsTwoNamingTheKey) {
  TestDir dir;
  write_text(dir / "bad.toml", std::string(kTinyScene) + "\n[solver]\nfrobnicate_factor = 2.0\n");
  const Result r = run_bubbles(dir, "run bad.toml -o out");
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_TRUE(contains(r.err, "frobnicate_factor")) << r.err;
  EXPECT_TRUE(contains(r.err, "bad.toml")) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out/run.json"));  // nothing written
}

TEST(Cli, MissingSceneFileExitsTwoNamingIt) {
  TestDir dir;
  const Result r = run_bubbles(dir, "simulate no_such_scene.toml -o out");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "no_such_scene.toml")) << r.err;
}

TEST(Cli, VulkanWithoutADeviceExitsTwoBeforeWritingAnything) {
  TestDir dir;
  // Point the Vulkan loader at a driver list that does not exist: no device at all.
  const Result r = run_bubbles(dir, "run --device vulkan -o out",
                               "VK_ICD_FILENAMES=/nonexistent/icd.json VK_DRIVER_FILES=/nonexistent/icd.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "Vulkan")) << r.err;
  EXPECT_TRUE(contains(r.err, "--device")) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  EXPECT_EQ(run_bubbles(dir, "run --device quantum -o out").exit_code, 2);
}

// A lost device (injected: the loader's real driver, told to fail its Nth submission)
// ends the run with exit 1 and a message naming the loss; every frame finished before
// stays on disk, whole, and run.json says the run failed. The submission count per
// frame is not fixed, so N doubles until some run fails after writing a frame.
TEST(Cli, LostVulkanDeviceEndsTheRunKeepingTheFinishedFrames) {
  TestDir probe;
  write_text(probe / "tiny.toml", kTinyScene);
  const Result ok = run_bubbles(probe, "run tiny.toml --device vulkan -o out --quiet");
  if (ok.exit_code == 2 && contains(ok.err, "no Vulkan device")) GTEST_SKIP() << "no Vulkan device: " << ok.err;
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  bool seen_partial = false;
  for (int n = 1; n < (1 << 20) && !seen_partial; n *= 2) {
    TestDir dir;
    write_text(dir / "tiny.toml", kTinyScene);
    const Result r = run_bubbles(dir, "run tiny.toml --device vulkan -o out --quiet",
                                 "BUBBLES_VULKAN_LOSE_DEVICE_AFTER=" + std::to_string(n));
    if (r.exit_code == 0) break;  // n is past the run's last submission
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_TRUE(contains(r.err, "device was lost")) << r.err;
    if (!std::filesystem::exists(dir / "out/run.json")) continue;  // lost before the first write
    const nlohmann::json run = nlohmann::json::parse(read_all(dir / "out/run.json"));
    EXPECT_EQ(run.at("status"), "failed");
    const int written = run.at("frames").at("written").get<int>();
    if (written == 0) continue;
    seen_partial = true;
    for (int f = 1; f <= written; ++f) {
      char name[32];
      std::snprintf(name, sizeof name, "out/cache/%04d.vdb", f);
      EXPECT_TRUE(std::filesystem::exists(dir / name)) << name;
    }
    for (const auto& e : std::filesystem::recursive_directory_iterator(dir.path() / "out"))
      EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
  }
  EXPECT_TRUE(seen_partial) << "no injected loss fell after the first frame";
}

TEST(Cli, BenchStepTimesWholeStepsWithTheRequestedBubbles) {
  TestDir dir;
  write_text(dir / "tiny.toml", kTinyScene);
  const Result r = run_bubbles(dir, "bench step --scene tiny.toml --bubbles 50 --steps 2 --device cpu --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("device"), "cpu");
  EXPECT_EQ(j.at("step_seconds").size(), 2u);
  EXPECT_GT(j.at("median_step_seconds").get<double>(), 0.0);
  // 50 emitted over the lower half of the slab: those in the dam's water stay, those in
  // air pop at once (the dam fills 3/8 of the width).
  EXPECT_GT(j.at("bubbles_live").get<int>(), 5);
  EXPECT_LE(j.at("bubbles_live").get<int>(), 50);
  EXPECT_EQ(j.at("bubbles_requested"), 50);
  EXPECT_EQ(run_bubbles(dir, "bench step --scene tiny.toml --device quantum").exit_code, 2);
}

TEST(Cli, VulkanDeviceRunsTheSceneAndRecordsTheBackend) {
  TestDir dir;
  write_text(dir / "tiny.toml", kTinyScene);
  const Result r = run_bubbles(dir, "run tiny.toml --device vulkan -o out --quiet");
  if (r.exit_code == 2 && contains(r.err, "no Vulkan device")) GTEST_SKIP() << "no Vulkan device: " << r.err;
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "backend: vulkan")) << r.out;
  const nlohmann::json run = nlohmann::json::parse(read_all(dir / "out/run.json"));
  EXPECT_EQ(run["backend"], "vulkan");
  EXPECT_FALSE(run["device"].get<std::string>().empty());
  std::istringstream stats(read_all(dir / "out/stats.jsonl"));
  std::string line;
  int frames = 0;
  while (std::getline(stats, line)) {
    const nlohmann::json f = nlohmann::json::parse(line);
    EXPECT_EQ(f["backend"], "vulkan");
    EXPECT_TRUE(f.contains("device_phases") && f.contains("transfer_bytes")) << line;
    ++frames;
  }
  EXPECT_GT(frames, 0);
}

TEST(Cli, BadFrameRangeExitsTwoNamingTheFlag) {
  TestDir dir;
  const Result r = run_bubbles(dir, "run --frames 5-2 -o out");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "--frames")) << r.err;
}

TEST(Cli, ValidateListShowsEveryRegisteredCase) {
  TestDir dir;
  const Result r = run_bubbles(dir, "validate --list");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  ASSERT_FALSE(validation_cases().empty());
  for (const ValidationCase& c : validation_cases()) EXPECT_TRUE(contains(r.out, c.name)) << c.name;

  const Result j = run_bubbles(dir, "validate --list --json");
  EXPECT_EQ(j.exit_code, 0) << j.err;
  const nlohmann::json list = nlohmann::json::parse(j.out);
  // The simulation's cases in their order, then the renderer's (render-csg, ...).
  ASSERT_GT(list.size(), validation_cases().size());
  for (size_t n = 0; n < validation_cases().size(); ++n) EXPECT_EQ(list[n].at("name"), validation_cases()[n].name);
  EXPECT_EQ(list[validation_cases().size()].at("name"), "render-csg");
}

TEST(Cli, ValidateOptionTheCaseDoesNotTakeExitsTwoNamingFlagAndAccepted) {
  TestDir dir;
  // Find a (case, flag) pair from the registry: a flag `validate` knows that the case
  // does not accept. "ratio" belongs to no issue-2 case.
  const ValidationCase& c = validation_cases().front();
  ASSERT_EQ(std::count(c.options.begin(), c.options.end(), "ratio"), 0);
  const Result r = run_bubbles(dir, "validate " + c.name + " --ratio 3");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_TRUE(contains(r.err, "--ratio")) << r.err;
  for (const std::string& o : c.options) EXPECT_TRUE(contains(r.err, "--" + o)) << r.err;

  EXPECT_EQ(run_bubbles(dir, "validate no-such-case").exit_code, 2);
  EXPECT_EQ(run_bubbles(dir, "validate").exit_code, 2);
  EXPECT_EQ(run_bubbles(dir, "validate " + c.name + " --not-a-flag 1").exit_code, 2);
}

TEST(Cli, BenchRejectsBadSizes) {
  TestDir dir;
  const Result r = run_bubbles(dir, "bench projection --sizes 8x8");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "--sizes")) << r.err;
  EXPECT_EQ(run_bubbles(dir, "bench").exit_code, 2);  // names no benchmark
}

// Files of a finished run: cache/NNNN.vdb per written frame, stats.jsonl with one
// parseable line per simulated frame, run.json, and no temporary files anywhere.
TEST(Cli, TinySceneForTwoFramesWritesCacheStatsAndRunJson) {
  TestDir dir;
  write_text(dir / "tiny.toml", kTinyScene);
  const Result r = run_bubbles(dir, "run tiny.toml -o out");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "backend: cpu")) << r.out;
  EXPECT_TRUE(contains(r.out, "frame 1/2")) << r.out;  // not a TTY: one line per frame
  EXPECT_TRUE(contains(r.out, "frame 2/2")) << r.out;
  EXPECT_TRUE(contains(r.out, "out/")) << r.out;

  const nlohmann::json run = nlohmann::json::parse(read_all(dir / "out/run.json"));
  EXPECT_EQ(run.at("status"), "done");
  EXPECT_EQ(run.at("backend"), "cpu");
  EXPECT_EQ(run.at("scene_name"), "tiny");
  EXPECT_EQ(run.at("seed"), 3);
  EXPECT_EQ(run.at("version"), BUBBLES_VERSION);
  EXPECT_EQ(run.at("frames").at("written"), 2);
  EXPECT_TRUE(run.at("seconds").at("phases").is_object());
  EXPECT_GE(run.at("seconds").at("total").get<double>(), 0.0);

  std::ifstream stats(dir / "out/stats.jsonl");
  std::string line;
  int n = 0;
  while (std::getline(stats, line)) {
    ++n;
    const nlohmann::json j = nlohmann::json::parse(line);
    EXPECT_EQ(j.at("frame"), n);
    EXPECT_EQ(j.at("backend"), "cpu");
    EXPECT_NEAR(j.at("time").get<double>(), n / 24.0, 1e-9);  // frames end on 1/fps
    EXPECT_GE(j.at("steps").get<int>(), 1);
  }
  EXPECT_EQ(n, 2);

  for (int f = 1; f <= 2; ++f) {
    const SurfaceFrame vdb = read_surface_vdb(dir / ("out/cache/" + frame_file_name(f)));
    EXPECT_EQ(vdb.meta.frame, f);
    EXPECT_EQ(vdb.meta.scene_hash, run.at("scene_hash").get<std::string>());
    EXPECT_EQ(vdb.grid.res, Vec3i(16, 16, 1));
    EXPECT_GT(vdb.active_voxels, 0);
  }
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir / "out"))
    EXPECT_FALSE(contains(e.path().filename().string(), ".tmp-")) << e.path();
}

TEST(Cli, FrameRangeWritesOnlyItsFramesAndQuietHidesProgress) {
  TestDir dir;
  write_text(dir / "tiny.toml", kTinyScene);
  const Result r = run_bubbles(dir, "simulate tiny.toml -o out --frames 2-2 --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_FALSE(contains(r.out, "frame 1/2")) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "out/cache/0001.vdb"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out/cache/0002.vdb"));
  const nlohmann::json run = nlohmann::json::parse(read_all(dir / "out/run.json"));
  EXPECT_EQ(run.at("frames").at("first"), 2);
  EXPECT_EQ(run.at("frames").at("written"), 1);
}

TEST(Cli, UnwritableOutputExitsOne) {
  TestDir dir;
  write_text(dir / "tiny.toml", kTinyScene);
  write_text(dir / "taken", "a file where the output folder should go");
  const Result r = run_bubbles(dir, "run tiny.toml -o taken");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_TRUE(contains(r.err, "taken")) << r.err;
}

// `render SCENE`: the still frame as PNG + EXR (with AOVs) and render.json; nothing
// temporary left behind.
// A full disk (simulated: every write past the first N bytes fails with ENOSPC, the
// error a full disk gives) ends the run with exit 1 and the message, and every frame
// finished before is intact and readable; nothing half-written is left behind.
TEST(Cli, FullDiskExitsOneAndKeepsTheEarlierFrames) {
  TestDir dir;
  std::string scene = kTinyScene;
  scene.replace(scene.find("frames = 2"), 10, "frames = 6");
  write_text(dir / "tiny.toml", scene);
  ASSERT_EQ(run_bubbles(dir, "simulate tiny.toml -o whole -q").exit_code, 0);
  // A budget of about three frames' worth of files (cache + stats + run.json).
  uintmax_t per_frame = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir / "whole/cache")) per_frame += e.file_size();
  per_frame /= 6;
  const Result r = run_bubbles(dir, "simulate tiny.toml -o full -q",
                               "BUBBLES_TEST_DISK_FULL_AFTER_BYTES=" + std::to_string(3 * per_frame + 4000));
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_TRUE(contains(r.err, "No space left on device")) << r.err;
  int kept = 0;
  for (int f = 1; f <= 6; ++f) {
    const std::string p = dir / ("full/cache/" + frame_file_name(f));
    if (!std::filesystem::exists(p)) break;
    EXPECT_NO_THROW((void)read_surface_vdb(p)) << p;
    ++kept;
  }
  EXPECT_GE(kept, 1);
  EXPECT_LT(kept, 6);
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir / "full"))
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
}

TEST(Cli, RenderOfASceneWritesItsStillFrameAsPngAndExr) {
  TestDir dir;
  write_text(dir / "pool.toml", kTinyRenderScene);
  const Result r = run_bubbles(dir, "render pool.toml -o img");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "2 bubbles")) << r.out;
  EXPECT_GT(std::filesystem::file_size(dir / "img/0001.png"), 0u);
  EXPECT_GT(std::filesystem::file_size(dir / "img/0001.exr"), 0u);
  const nlohmann::json rec = nlohmann::json::parse(read_all(dir / "img/render.json"));
  EXPECT_EQ(rec.at("frames").size(), 1u);
  EXPECT_EQ(rec.at("frames")[0].at("bubbles"), 2);
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir / "img"))
    EXPECT_FALSE(contains(e.path().filename().string(), ".tmp-")) << e.path();
}

TEST(Cli, RenderOfAMissingInputOrBadFlagExitsTwo) {
  TestDir dir;
  const Result missing = run_bubbles(dir, "render nowhere.toml -o img");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_TRUE(contains(missing.err, "nowhere.toml")) << missing.err;
  write_text(dir / "pool.toml", kTinyRenderScene);
  const Result spp = run_bubbles(dir, "render pool.toml -o img --spp 0");
  EXPECT_EQ(spp.exit_code, 2);
  EXPECT_TRUE(contains(spp.err, "--spp")) << spp.err;
  const Result frames = run_bubbles(dir, "render pool.toml -o img --frames 2-3");
  EXPECT_EQ(frames.exit_code, 2);
  EXPECT_TRUE(contains(frames.err, "--frames")) << frames.err;
}

// `run` of a scene with [render] renders every written frame into DIR/frames/; `render
// DIR` renders the cached frames again; a cache of another scene is refused by name.
TEST(Cli, RunRendersEachFrameAndRenderReadsTheRunFolder) {
  TestDir dir;
  write_text(dir / "pool.toml", kTinyRenderScene);
  const Result r = run_bubbles(dir, "run pool.toml -o out");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "out/frames/0001.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out/frames/0002.exr"));
  std::ifstream stats(dir / "out/stats.jsonl");
  std::string line;
  std::getline(stats, line);
  EXPECT_TRUE(nlohmann::json::parse(line).at("seconds").contains("render")) << line;

  const Result again = run_bubbles(dir, "render out -o again --frames 2");
  ASSERT_EQ(again.exit_code, 0) << again.out << again.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "again/0001.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "again/0002.png"));

  const Result absent = run_bubbles(dir, "render out -o again --frames 5");
  EXPECT_EQ(absent.exit_code, 2);
  EXPECT_TRUE(contains(absent.err, "0005.vdb")) << absent.err;

  // The same run folder, pointed at a different scene file: the hash check refuses it.
  std::string other = kTinyRenderScene;
  other.replace(other.find("seed = 5"), 8, "seed = 6");
  write_text(dir / "pool.toml", other);
  const Result foreign = run_bubbles(dir, "render out -o again");
  EXPECT_EQ(foreign.exit_code, 2);
  EXPECT_TRUE(contains(foreign.err, "0001.vdb")) << foreign.err;
  EXPECT_TRUE(contains(foreign.err, "another scene")) << foreign.err;

  // --no-exr: PNGs only.
  const Result png_only = run_bubbles(dir, "run pool.toml -o pngonly --no-exr -q");
  ASSERT_EQ(png_only.exit_code, 0) << png_only.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "pngonly/frames/0002.png"));
  EXPECT_FALSE(std::filesystem::exists(dir / "pngonly/frames/0002.exr"));

  // `simulate` never renders.
  const Result sim = run_bubbles(dir, "simulate pool.toml -o simonly");
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "simonly/frames"));
}

// Farm jobs (docs/farm.md): `render DIR --frames A-B` needs only the run folder. The run
// keeps a copy of its scene (DIR/scene.toml), used when the original file is gone.
TEST(Cli, RenderOfAMovedRunFolderNeedsOnlyTheFolder) {
  TestDir dir;
  write_text(dir / "pool.toml", kTinyRenderScene);
  ASSERT_EQ(run_bubbles(dir, "simulate pool.toml -o out -q").exit_code, 0);
  EXPECT_EQ(read_all(dir / "out/scene.toml"), kTinyRenderScene);
  std::filesystem::remove(dir / "pool.toml");
  std::filesystem::rename(dir / "out", dir / "moved");
  const Result r = run_bubbles(dir, "render moved -o part --frames 2-2 --no-exr -q");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "part/0002.png"));
  EXPECT_FALSE(std::filesystem::exists(dir / "part/0001.png"));
}

TEST(Cli, LookdevWritesEveryVariantAndALabelledContactSheet) {
  TestDir dir;
  write_text(dir / "pool.toml", kTinyRenderScene);
  const Result r = run_bubbles(dir, "lookdev pool.toml --vary ior=1.2,1.333 --vary exposure=0,1 -o look");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  for (int i = 1; i <= 4; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "look/lookdev_%03d.png", i);
    EXPECT_TRUE(std::filesystem::exists(dir / name)) << name;
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "look/contact_sheet.png"));
  const Result bad = run_bubbles(dir, "lookdev pool.toml --vary iro=1.2 -o look");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_TRUE(contains(bad.err, "ior")) << bad.err;  // did you mean
  const Result range = run_bubbles(dir, "lookdev pool.toml --vary roughness=2 -o look");
  EXPECT_EQ(range.exit_code, 2);
  EXPECT_TRUE(contains(range.err, "roughness")) << range.err;
}

}  // namespace
}  // namespace bubbles
