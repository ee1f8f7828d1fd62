// `bubbles info DIR`: the run summary read back from a run folder's run.json and
// stats.jsonl. The records are written here by hand, so every expected figure is known.
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include "app/run_summary.h"
#include "sim/core/error.h"

namespace bubbles {
namespace {

namespace fs = std::filesystem;

std::string fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("bubbles_run_summary_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

void write(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

// Three frames; the second is not rendered (a `simulate` folder later rendered in part).
std::string three_frame_run() {
  const std::string d = fresh_dir("three");
  write(d + "/run.json",
        R"({"scene_name":"tank","status":"done","backend":"cpu","grid":{"res":[8,16,8],"dx":0.01},)"
        R"("seconds":{"total":12.5}})");
  write(d + "/stats.jsonl",
        R"({"frame":1,"time":0.5,"steps":4,"bubbles":10,"bubbles_popped":0,"seconds":{"total":2.0,"advect":1.0,"render":3.0}})"
        "\n"
        R"({"frame":2,"time":1.0,"steps":5,"bubbles":30,"bubbles_popped":2,"seconds":{"total":4.0,"advect":2.5}})"
        "\n"
        R"({"frame":3,"time":1.5,"steps":6,"bubbles":20,"bubbles_popped":7,"seconds":{"total":3.0,"advect":1.5,"render":1.0}})"
        "\n");
  return d;
}

TEST(RunSummary, TotalsMediansAndPeaksComeFromTheStatsLines) {
  const RunSummary s = summarise_run(three_frame_run());
  ASSERT_EQ(s.frames.size(), 3u);
  EXPECT_EQ(s.steps, 15);
  EXPECT_EQ(s.popped, 9);
  EXPECT_EQ(s.bubbles_max, 30);
  EXPECT_EQ(s.bubbles_max_frame, 2);
  EXPECT_DOUBLE_EQ(s.animation_seconds, 1.5);
  EXPECT_DOUBLE_EQ(s.simulate.total, 9.0);
  EXPECT_DOUBLE_EQ(s.simulate.median, 3.0);
  EXPECT_DOUBLE_EQ(s.simulate.min, 2.0);
  EXPECT_DOUBLE_EQ(s.simulate.max, 4.0);
  EXPECT_DOUBLE_EQ(s.phase_totals.at("advect"), 5.0);
}

TEST(RunSummary, RenderSpreadCountsOnlyRenderedFrames) {
  const RunSummary s = summarise_run(three_frame_run());
  EXPECT_EQ(s.frames_rendered, 2);
  EXPECT_DOUBLE_EQ(s.render.total, 4.0);
  EXPECT_DOUBLE_EQ(s.render.median, 2.0);  // of {1, 3}; the unrendered frame is not a 0
  EXPECT_DOUBLE_EQ(s.render.min, 1.0);
}

TEST(RunSummary, JsonHoldsEveryFrameWhenAsked) {
  const RunSummary s = summarise_run(three_frame_run());
  const nlohmann::json j = run_summary_json(s, true);
  EXPECT_EQ(j["frames"], 3);
  EXPECT_EQ(j["scene_name"], "tank");
  EXPECT_DOUBLE_EQ(j["wall_seconds"].get<double>(), 12.5);
  ASSERT_EQ(j["per_frame"].size(), 3u);
  EXPECT_DOUBLE_EQ(j["per_frame"][2]["render"].get<double>(), 1.0);
  EXPECT_FALSE(run_summary_json(s, false).contains("per_frame"));
  const std::string text = run_summary_text(s, true);
  EXPECT_NE(text.find("grid: 8 x 16 x 8 cells"), std::string::npos) << text;
  EXPECT_NE(text.find("at most 30 (frame 2)"), std::string::npos) << text;
}

TEST(RunSummary, MedianOfAnEvenCountIsTheMeanOfTheMiddleTwo) {
  const SpreadStats s = spread_of({4.0, 1.0, 3.0, 2.0});
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.total, 10.0);
  EXPECT_DOUBLE_EQ(spread_of({}).max, 0.0);
}

TEST(RunSummary, ABrokenStatsLineIsAnInputErrorNamingItsLine) {
  const std::string d = three_frame_run();
  write(d + "/stats.jsonl", "{\"frame\":1,\"seconds\":{\"total\":1}}\nnot json\n");
  try {
    summarise_run(d);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("stats.jsonl:2"), std::string::npos) << e.what();
  }
}

TEST(RunSummary, AFolderWithoutRunJsonIsAnInputError) {
  EXPECT_THROW(summarise_run(fresh_dir("empty")), InputError);
}

}  // namespace
}  // namespace bubbles
