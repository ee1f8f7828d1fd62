// Checkpoint and resume (issue 7): a run killed with SIGKILL in the middle of a frame and
// continued with `--resume` writes the same frames as a run that was never interrupted
// (CPU backend, same thread count): every cache frame's level set and bubbles bitwise,
// every stats.jsonl record except its wall-clock seconds. Also: a folder of another scene
// or a damaged checkpoint is refused with exit 2, and nothing is lost.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include "sim/io/vdb_cache.h"
#include "test_dir.h"

extern char** environ;

namespace bubbles {
namespace {

using testing::TestDir;
using testing::read_all;
namespace fs = std::filesystem;

// Bubbles rising in a 16 x 32 x 16 tank with the particle level set on, emitters and
// the disturbance (RNG state), a checkpoint every 2 frames.
const char* kScene = R"(
[scene]
name = "resume"
seed = 11
[domain]
min = [0.0, 0.0, 0.0]
max = [0.16, 0.32, 0.16]
cells = 16
[[water]]
shape = "box"
min = [0.0, 0.0, 0.0]
max = [0.16, 0.26, 0.16]
[bubbles]
pressure_k = 0.1
disturbance = true
disturbance_accel = 1.0
vorticity_confinement = true
vorticity_epsilon = 5.0e-4
cohesion = true
cohesion_k = 1.0e-10
[[emitter]]
min = [0.03, 0.005, 0.03]
max = [0.13, 0.02, 0.13]
rate = 400.0
[output]
frames = 8
fps = 24.0
checkpoint_every = 2
)";

int run_to_end(const TestDir& dir, const std::string& args) {
  const std::string cmd = "cd '" + dir.path().string() + "' && '" BUBBLES_EXE "' " + args + " >>'" +
                          (dir / "stdout.txt") + "' 2>>'" + (dir / "stderr.txt") + "'";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Starts `bubbles ARGS` in dir; returns its pid (the shell execs the binary).
pid_t start(const TestDir& dir, const std::string& args) {
  const std::string cmd = "cd '" + dir.path().string() + "' && exec '" BUBBLES_EXE "' " + args + " >'" +
                          (dir / "killed_stdout.txt") + "' 2>&1";
  const char* argv[] = {"/bin/sh", "-c", cmd.c_str(), nullptr};
  pid_t pid = 0;
  EXPECT_EQ(posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ), 0);
  return pid;
}

bool wait_for_file(const fs::path& p, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!fs::exists(p)) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

// stats.jsonl records without their wall-clock part.
std::vector<nlohmann::json> stats_without_seconds(const fs::path& p) {
  std::vector<nlohmann::json> out;
  std::ifstream in(p);
  for (std::string line; std::getline(in, line);) {
    nlohmann::json j = nlohmann::json::parse(line);
    j.erase("seconds");
    out.push_back(j);
  }
  return out;
}

void expect_same_frame(const std::string& a, const std::string& b) {
  const SurfaceFrame fa = read_surface_vdb(a), fb = read_surface_vdb(b);
  ASSERT_EQ(fa.phi.size(), fb.phi.size()) << b;
  EXPECT_EQ(0, std::memcmp(fa.phi.data(), fb.phi.data(), fa.phi.count() * sizeof(float))) << b << ": level set";
  EXPECT_EQ(fa.meta.frame, fb.meta.frame);
  EXPECT_EQ(fa.meta.time, fb.meta.time) << b;  // bitwise: the same steps were taken
  EXPECT_EQ(fa.meta.scene_hash, fb.meta.scene_hash);
  ASSERT_EQ(fa.bubbles.size(), fb.bubbles.size()) << b << ": bubble count";
  for (size_t n = 0; n < fa.bubbles.size(); ++n) {
    const CachedBubble &p = fa.bubbles[n], &q = fb.bubbles[n];
    ASSERT_EQ(0, std::memcmp(&p, &q, sizeof(CachedBubble))) << b << ": bubble " << n;
  }
}

TEST(Resume, KilledMidFrameAndResumedEqualsAnUninterruptedRun) {
  TestDir dir;
  std::ofstream(dir / "s.toml") << kScene;
  ASSERT_EQ(run_to_end(dir, "simulate s.toml -o whole -q --device cpu"), 0) << read_all(dir / "stderr.txt");

  // Kill the second run in the middle of frame 4 (frames 1-3 done, checkpoint of frame 2
  // on disk): the cache of frame 3 appears, then frame 4 takes a while.
  const pid_t pid = start(dir, "simulate s.toml -o cut -q --device cpu");
  ASSERT_TRUE(wait_for_file(dir / "cut/cache/0003.vdb", 120.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before it was killed";
  ASSERT_FALSE(fs::exists(dir / "cut/cache/0008.vdb"));
  const nlohmann::json killed = nlohmann::json::parse(read_all(dir / "cut/run.json"));
  EXPECT_EQ(killed["status"], "running");
  // No half-written file was left under a final name (temporaries are removed on resume).
  for (const auto& e : fs::recursive_directory_iterator(dir / "cut"))
    if (e.is_regular_file() && e.path().extension() == ".vdb") EXPECT_NO_THROW((void)read_surface_vdb(e.path()));

  ASSERT_EQ(run_to_end(dir, "simulate s.toml -o cut --resume --device cpu"), 0) << read_all(dir / "stderr.txt");
  EXPECT_NE(read_all(dir / "stdout.txt").find("resuming after frame"), std::string::npos) << read_all(dir / "stdout.txt");
  for (int f = 1; f <= 8; ++f)
    expect_same_frame(dir / ("whole/cache/" + frame_file_name(f)), dir / ("cut/cache/" + frame_file_name(f)));
  EXPECT_EQ(stats_without_seconds(dir / "whole/stats.jsonl"), stats_without_seconds(dir / "cut/stats.jsonl"));
  const nlohmann::json done = nlohmann::json::parse(read_all(dir / "cut/run.json"));
  EXPECT_EQ(done["status"], "done");
  EXPECT_EQ(done["frames"]["simulated"], 8);
  // The last checkpoint (frame 6) is the only one kept.
  EXPECT_TRUE(fs::exists(dir / "cut/checkpoint/0006.ckpt"));
  EXPECT_FALSE(fs::exists(dir / "cut/checkpoint/0002.ckpt"));
}

TEST(Resume, AnotherScenesFolderOrADamagedCheckpointExitsTwoAndKeepsTheFrames) {
  TestDir dir;
  std::ofstream(dir / "s.toml") << kScene;
  ASSERT_EQ(run_to_end(dir, "simulate s.toml -o out -q --frames 1-3 --device cpu"), 0) << read_all(dir / "stderr.txt");
  ASSERT_TRUE(fs::exists(dir / "out/checkpoint/0002.ckpt"));
  const std::string before = read_all(dir / "out/stats.jsonl");

  // Another scene (one key changed: another hash).
  std::string other = kScene;
  other.replace(other.find("seed = 11"), 9, "seed = 12");
  std::ofstream(dir / "other.toml") << other;
  EXPECT_EQ(run_to_end(dir, "simulate other.toml -o out --resume --device cpu"), 2);
  EXPECT_NE(read_all(dir / "stderr.txt").find("run.json"), std::string::npos) << read_all(dir / "stderr.txt");

  // A truncated checkpoint.
  const std::string ck = dir / "out/checkpoint/0002.ckpt";
  const std::string bytes = read_all(ck);
  std::ofstream(ck, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 2);
  EXPECT_EQ(run_to_end(dir, "simulate s.toml -o out --resume --device cpu"), 2);
  EXPECT_NE(read_all(dir / "stderr.txt").find("0002.ckpt"), std::string::npos) << read_all(dir / "stderr.txt");
  EXPECT_EQ(read_all(dir / "out/stats.jsonl"), before);  // nothing was lost
  for (int f = 1; f <= 3; ++f) EXPECT_NO_THROW((void)read_surface_vdb(dir / ("out/cache/" + frame_file_name(f))));
}

}  // namespace
}  // namespace bubbles
