// `bubbles preview` as a user runs it: the built binary, its exit codes and files.
#include <sys/wait.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include "run_bubbles.h"
#include "test_dir.h"

namespace bubbles {
namespace {

using testing::TestDir;
using testing::read_all;
using testing::Result;
using testing::run_bubbles;

// A 12^3 pool with two bubbles, a floor and a camera: a still frame that draws in well
// under a second.
const char* kTinyScene = R"(
[scene]
name = "tiny-preview"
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
center = [0.04, 0.04, 0.05]
radius = 0.006
[render]
width = 32
height = 24
[camera]
eye = [0.06, 0.12, 0.3]
target = [0.06, 0.04, 0.06]
fov = 40
[floor]
[output]
frames = 1
fps = 24.0
)";

// Width and height from a PNG's IHDR chunk (big-endian at bytes 16 and 20).
std::pair<int, int> png_size(const std::string& bytes) {
  if (bytes.size() < 24 || bytes.compare(1, 3, "PNG") != 0) return {-1, -1};
  const auto be32 = [&](std::size_t at) {
    return (int(uint8_t(bytes[at])) << 24) | (int(uint8_t(bytes[at + 1])) << 16) | (int(uint8_t(bytes[at + 2])) << 8) |
           int(uint8_t(bytes[at + 3]));
  };
  return {be32(16), be32(20)};
}

TEST(PreviewCommand, WritesAPngOfTheRequestedSizeAndPerFrameTimes) {
  TestDir dir;
  std::ofstream(dir / "tiny.toml") << kTinyScene;
  const Result r = run_bubbles(dir, "preview tiny.toml -o out --no-mp4 --width 64 --height 40");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(png_size(read_all(dir / "out/0001.png")), std::make_pair(64, 40));
  EXPECT_FALSE(std::filesystem::exists(dir / "out/preview.mp4"));  // --no-mp4
  const nlohmann::json j = nlohmann::json::parse(read_all(dir / "out/preview.json"));
  ASSERT_EQ(j["frames"].size(), 1u);
  EXPECT_EQ(j["frames"][0]["frame"], 1);
  EXPECT_EQ(j["frames"][0]["bubbles"], 2);
  EXPECT_GT(j["frames"][0]["water_triangles"].get<int>(), 0);
  for (const char* phase : {"mesh", "draw", "write"}) EXPECT_GE(j["frames"][0]["seconds"][phase].get<double>(), 0.0);
}

TEST(PreviewCommand, SameSceneGivesIdenticalPngBytes) {
  TestDir dir;
  std::ofstream(dir / "tiny.toml") << kTinyScene;
  ASSERT_EQ(run_bubbles(dir, "preview tiny.toml -o a --no-mp4 -q").exit_code, 0);
  ASSERT_EQ(run_bubbles(dir, "preview tiny.toml -o b --no-mp4 -q").exit_code, 0);
  const std::string a = read_all(dir / "a/0001.png"), b = read_all(dir / "b/0001.png");
  EXPECT_FALSE(a.empty());
  EXPECT_TRUE(a == b);
}

// ffmpeg is replaced by a script that records its arguments and writes its output file, so
// the test checks what the command asks of ffmpeg and that the result is renamed into place.
TEST(PreviewCommand, EncodesTheFramesWithFfmpegWhenItIsOnThePath) {
  TestDir dir;
  std::ofstream(dir / "tiny.toml") << kTinyScene;
  std::filesystem::create_directories(dir / "bin");
  std::ofstream(dir / "bin/ffmpeg") << "#!/bin/sh\necho \"$@\" > \"" << (dir / "ffmpeg_args.txt")
                                    << "\"\nfor last; do :; done\necho mp4 > \"$last\"\n";
  std::filesystem::permissions(dir / "bin/ffmpeg", std::filesystem::perms::owner_all);
  const Result r = run_bubbles(dir, "preview tiny.toml -o out -q", "PATH=" + (dir / "bin") + ":/usr/bin:/bin");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(read_all(dir / "out/preview.mp4"), "mp4\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "out/preview.mp4.tmp.mp4"));
  const std::string args = read_all(dir / "ffmpeg_args.txt");
  EXPECT_NE(args.find("-framerate 24 "), std::string::npos) << args;  // [output] fps
  EXPECT_NE(args.find("-start_number 1 "), std::string::npos) << args;
  EXPECT_NE(args.find("out/%04d.png"), std::string::npos) << args;
  EXPECT_NE(args.find("-pix_fmt yuv420p"), std::string::npos) << args;
}

TEST(PreviewCommand, NoMp4SkipsFfmpeg) {
  TestDir dir;
  std::ofstream(dir / "tiny.toml") << kTinyScene;
  std::filesystem::create_directories(dir / "bin");
  std::ofstream(dir / "bin/ffmpeg") << "#!/bin/sh\ntouch \"" << (dir / "ffmpeg_ran") << "\"\n";
  std::filesystem::permissions(dir / "bin/ffmpeg", std::filesystem::perms::owner_all);
  const Result r = run_bubbles(dir, "preview tiny.toml -o out -q --no-mp4", "PATH=" + (dir / "bin") + ":/usr/bin:/bin");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "ffmpeg_ran"));
  EXPECT_FALSE(std::filesystem::exists(dir / "out/preview.mp4"));
}

TEST(PreviewCommand, DrawsTheChosenFramesOfARunFolder) {
  TestDir dir;
  std::ofstream(dir / "tiny.toml") << kTinyScene;
  const Result sim = run_bubbles(dir, "simulate tiny.toml -o run --frames 1-2 --device cpu -q");
  ASSERT_EQ(sim.exit_code, 0) << sim.out << sim.err;
  const Result r = run_bubbles(dir, "preview run -o out --frames 2 --no-mp4");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(png_size(read_all(dir / "out/0002.png")), std::make_pair(32, 24));  // the scene's [render] size
  EXPECT_FALSE(std::filesystem::exists(dir / "out/0001.png"));
  const Result missing = run_bubbles(dir, "preview run -o out --frames 5 --no-mp4");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("0005.vdb"), std::string::npos) << missing.err;
}

TEST(PreviewCommand, MissingSceneFileExitsTwoNamingIt) {
  TestDir dir;
  const Result r = run_bubbles(dir, "preview no_such_scene.toml -o out --no-mp4");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no_such_scene.toml"), std::string::npos) << r.err;
}

TEST(PreviewCommand, ABadSizeFlagExitsTwoNamingIt) {
  TestDir dir;
  std::ofstream(dir / "tiny.toml") << kTinyScene;
  const Result r = run_bubbles(dir, "preview tiny.toml -o out --width 0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--width"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace bubbles
