#include "sim/io/stats_log.h"

#include <fstream>
#include <gtest/gtest.h>
#include "sim/io/atomic_file.h"
#include "test_dir.h"

namespace bubbles {
namespace {

using testing::TestDir;
using testing::count_files;

FrameStats sample_stats(int frame) {
  FrameStats s;
  s.frame = frame;
  s.time = frame / 24.0;
  s.steps = 3 + frame;
  s.dt_min = 0.0125;
  s.dt_max = 0.0138;
  s.water_volume = 0.0625;
  s.max_speed = 1.75;
  s.pressure_iterations_max = 14;
  s.pressure_iterations_total = 40;
  s.pressure_residual_max = 8.5e-6;
  s.viscosity_iterations_max = 3;
  s.escaped_particles = 12;
  s.bubbles = 2600;
  s.bubble_substeps_max = 4;
  s.bubbles_emitted = 30;
  s.bubbles_from_air = 7;
  s.bubbles_popped = 21;
  s.bubbles_refused = 1;
  s.bubbles_neighbor_capped = 2;
  s.bubbles_slip_capped = 3;
  s.bubbles_reactions_capped = 4;
  s.backend = "cpu";
  s.seconds = {{"advect", 0.5}, {"project", 1.25}};
  return s;
}

TEST(StatsLog, RecordHasEveryDocumentedFieldWithItsValue) {
  const nlohmann::json j = frame_stats_json(sample_stats(2));
  EXPECT_EQ(j.at("frame"), 2);
  EXPECT_DOUBLE_EQ(j.at("time").get<double>(), 2 / 24.0);
  EXPECT_EQ(j.at("steps"), 5);
  EXPECT_EQ(j.at("dt_min"), 0.0125);
  EXPECT_EQ(j.at("dt_max"), 0.0138);
  EXPECT_EQ(j.at("water_volume"), 0.0625);
  EXPECT_EQ(j.at("max_velocity"), 1.75);
  EXPECT_EQ(j.at("pressure_iterations_max"), 14);
  EXPECT_EQ(j.at("pressure_iterations_total"), 40);
  EXPECT_EQ(j.at("pressure_residual_max"), 8.5e-6);
  EXPECT_EQ(j.at("viscosity_iterations_max"), 3);
  EXPECT_EQ(j.at("escaped_particles"), 12);
  EXPECT_EQ(j.at("bubbles"), 2600);
  EXPECT_EQ(j.at("bubble_substeps_max"), 4);
  EXPECT_EQ(j.at("bubbles_emitted"), 30);
  EXPECT_EQ(j.at("bubbles_from_air"), 7);
  EXPECT_EQ(j.at("bubbles_popped"), 21);
  EXPECT_EQ(j.at("bubbles_refused"), 1);
  EXPECT_EQ(j.at("bubbles_neighbor_capped"), 2);
  EXPECT_EQ(j.at("bubbles_slip_capped"), 3);
  EXPECT_EQ(j.at("bubbles_reactions_capped"), 4);
  EXPECT_EQ(j.at("backend"), "cpu");
  EXPECT_EQ(j.at("seconds").at("advect"), 0.5);
  EXPECT_EQ(j.at("seconds").at("project"), 1.25);
  EXPECT_EQ(j.size(), 23u);
}

TEST(StatsLog, EachAppendAddsOneLineThatParsesBack) {
  TestDir dir;
  StatsLog log(dir.path().string());
  for (int f = 1; f <= 3; ++f) {
    nlohmann::json rec = frame_stats_json(sample_stats(f));
    rec["note"] = "a string with a\nnewline";  // must stay escaped inside its line
    log.append(rec);
  }
  std::ifstream in(log.path());
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const nlohmann::json j = nlohmann::json::parse(line);  // throws on a half line
    EXPECT_EQ(j.at("frame"), n);
    EXPECT_EQ(j.at("note"), "a string with a\nnewline");
  }
  EXPECT_EQ(n, 3);
  EXPECT_EQ(log.lines(), 3u);
  EXPECT_EQ(count_files(dir.path()), 1);  // no temp file left behind
}

TEST(StatsLog, StartsEmptyReplacingAPreviousRun) {
  TestDir dir;
  { std::ofstream(dir / "stats.jsonl") << "{\"frame\":1}\n{\"frame\":2}\n"; }
  StatsLog log(dir.path().string());
  EXPECT_EQ(testing::read_all(log.path()), "");
}

TEST(StatsLog, FailedAppendKeepsTheCompleteLinesSoFar) {
  TestDir dir;
  StatsLog log(dir.path().string());
  log.append(frame_stats_json(sample_stats(1)));
  const std::string before = testing::read_all(log.path());
  std::filesystem::create_directory(atomic_temp_path(log.path()));  // blocks the temp name
  EXPECT_THROW(log.append(frame_stats_json(sample_stats(2))), WriteError);
  EXPECT_EQ(testing::read_all(log.path()), before);
  EXPECT_EQ(log.lines(), 1u);
}

}  // namespace
}  // namespace bubbles
