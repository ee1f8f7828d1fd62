// `bubbles validate --all`: convergence orders, the markdown and gnuplot writers on fake
// results, the runner with a fake case runner, the plan against the registered cases, and
// the flag errors of the command. Nothing here runs the plan itself.
#include <cmath>
#include <filesystem>
#include <set>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include "app/validation_report.h"
#include "sim/core/error.h"
#include "run_bubbles.h"
#include "test_dir.h"

namespace bubbles {
namespace {

using testing::contains;
using testing::read_all;
using testing::run_bubbles;
using testing::TestDir;

// A zalesak-like entry: res sequence, two methods, a target at res 100.
PlanEntry fake_convergence_entry() {
  PlanEntry e;
  e.id = "disk";
  e.case_name = "disk";
  e.title = "Fake disk";
  e.measures = "a fake shape error";
  e.reference = "an exact disk";
  e.reference_section = "§1";
  e.parameter = "res";
  e.metrics = {{"shape_error", "shape error", true, false, 1.0}, {"loss", "loss %", true, false, 1.0}};
  ReportBound target;
  target.metric = "loss";
  target.hi = 1.0;
  target.absolute = true;
  target.where = {{"res", "100"}};
  target.text = "loss ≤ 1 % at res 100";
  e.bounds = {target};
  for (const char* m : {"ls", "pls"})
    for (const char* r : {"50", "100"}) e.full.push_back({{"res", r}, {"method", m}});
  e.quick = e.full;
  return e;
}

// An entry with a gate on every run.
PlanEntry fake_gate_entry() {
  PlanEntry e;
  e.id = "tank";
  e.case_name = "tank";
  e.title = "Fake tank";
  e.measures = "spurious velocity";
  e.reference = "u = 0";
  e.parameter = "res";
  e.metrics = {{"max_velocity", "max |u| (m/s)", true, false, 1.0}};
  ReportBound gate;
  gate.metric = "max_velocity";
  gate.hi = 1e-4;
  gate.gate = true;
  gate.text = "max |u| ≤ 1e-4 m/s";
  e.bounds = {gate};
  e.full = {{{"res", "16"}}, {{"res", "32"}}};
  e.quick = e.full;
  return e;
}

RunRecord ok_run(const std::string& id, CaseOptions o, nlohmann::json out) {
  RunRecord r;
  r.entry_id = id;
  r.options = std::move(o);
  r.output = std::move(out);
  r.wall_seconds = r.output.value("seconds", 0.0);
  return r;
}

// Fake results: shape error falls 4x per doubling (order 2 exactly) for both methods; the
// tank's finer run breaks the gate; a third entry's run failed.
ValidationResults fake_results() {
  ValidationResults v;
  v.plan = {fake_convergence_entry(), fake_gate_entry()};
  v.runs.push_back(ok_run("disk", {{"res", "50"}, {"method", "ls"}}, {{"shape_error", 40.0}, {"loss", 2.0}, {"seconds", 0.5}}));
  v.runs.push_back(ok_run("disk", {{"res", "100"}, {"method", "ls"}}, {{"shape_error", 10.0}, {"loss", 0.5}, {"seconds", 2.0}}));
  v.runs.push_back(ok_run("disk", {{"res", "50"}, {"method", "pls"}}, {{"shape_error", 8.0}, {"loss", 1.5}, {"seconds", 0.7}}));
  v.runs.push_back(ok_run("disk", {{"res", "100"}, {"method", "pls"}}, {{"shape_error", 2.0}, {"loss", 0.2}, {"seconds", 3.0}}));
  v.runs.push_back(ok_run("tank", {{"res", "16"}}, {{"max_velocity", 1e-8}, {"seconds", 0.1}}));
  v.runs.push_back(ok_run("tank", {{"res", "32"}}, {{"max_velocity", 5e-3}, {"seconds", 0.2}}));
  v.info.command = "bubbles validate --all --quick --report out";
  v.info.quick = true;
  v.info.date_utc = "2026-12-14 03:00:00 UTC";
  v.info.version = "9.9.9";
  v.info.commit = "0123456789abcdef0123456789abcdef01234567";
  v.info.cpu_model = "Fake CPU";
  v.info.cores = 2;
  v.info.total_seconds = 6.5;
  return v;
}

TEST(ConvergenceOrder, QuarteringTheErrorPerDoublingIsSecondOrder) {
  // log(4)/log(2) = 2; rounding of two logs: well within 1e-12.
  EXPECT_NEAR(convergence_order(0.4, 0.1, 50, 100), 2.0, 1e-12);
  EXPECT_NEAR(convergence_order(0.2, 0.1, 32, 64), 1.0, 1e-12);
  // The errors' magnitudes: a signed error (area gain) gives the same order.
  EXPECT_NEAR(convergence_order(-0.4, 0.1, 50, 100), 2.0, 1e-12);
  // Growing error: negative order. Resolution ratio 1.5: log(2.25)/log(1.5) = 2.
  EXPECT_NEAR(convergence_order(0.1, 0.2, 50, 100), -1.0, 1e-12);
  EXPECT_NEAR(convergence_order(2.25, 1.0, 64, 96), 2.0, 1e-12);
}

TEST(ConvergenceOrder, IsUndefinedForZeroOrNonFiniteErrors) {
  EXPECT_TRUE(std::isnan(convergence_order(0.0, 0.1, 50, 100)));
  EXPECT_TRUE(std::isnan(convergence_order(0.1, 0.0, 50, 100)));
  EXPECT_TRUE(std::isnan(convergence_order(NAN, 0.1, 50, 100)));
  EXPECT_TRUE(std::isnan(convergence_order(0.2, 0.1, 50, 50)));
}

TEST(MeasuredOrders, FollowEachSettingAlongSortedResolutions) {
  ValidationResults v = fake_results();
  std::swap(v.runs[0], v.runs[1]);  // the ls runs out of order: orders must still go 50 -> 100
  const std::vector<MeasuredOrder> orders = measured_orders(v.plan[0], entry_runs(v, "disk"));
  // Two error metrics x two settings x one successive pair.
  ASSERT_EQ(orders.size(), 4u);
  std::map<std::pair<std::string, std::string>, double> got;
  for (const MeasuredOrder& o : orders) {
    EXPECT_EQ(o.res_coarse, 50);
    EXPECT_EQ(o.res_fine, 100);
    got[{o.metric, o.setting}] = o.order;
  }
  EXPECT_NEAR((got[{"shape_error", "method ls"}]), 2.0, 1e-12);   // 40 -> 10
  EXPECT_NEAR((got[{"shape_error", "method pls"}]), 2.0, 1e-12);  // 8 -> 2
  EXPECT_NEAR((got[{"loss", "method ls"}]), 2.0, 1e-12);          // 2 -> 0.5
  EXPECT_NEAR((got[{"loss", "method pls"}]), std::log(7.5) / std::log(2.0), 1e-12);
}

TEST(MeasuredOrders, AreNotComputedAlongANonResolutionParameter) {
  ValidationResults v = fake_results();
  v.plan[0].parameter_is_resolution = false;
  EXPECT_TRUE(measured_orders(v.plan[0], entry_runs(v, "disk")).empty());
}

TEST(ValidationFailures, CountFailedGatesAndFailedRunsButNotMissedTargets) {
  ValidationResults v = fake_results();
  v.runs[0].output["loss"] = 9.0;  // res 50: the target applies at res 100 only
  v.runs[1].output["loss"] = 5.0;  // misses the target at 100: reported, not a failure
  std::vector<std::string> f = validation_failures(v);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_TRUE(contains(f[0], "tank")) << f[0];
  EXPECT_TRUE(contains(f[0], "gate failed")) << f[0];

  v.runs[5].output["max_velocity"] = 1e-9;
  EXPECT_TRUE(validation_failures(v).empty());
  v.runs[4].status = RunStatus::Failed;
  v.runs[4].note = "NaN in velocity";
  f = validation_failures(v);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_TRUE(contains(f[0], "run failed: NaN in velocity")) << f[0];
}

TEST(ValidationMarkdown, HoldsHeaderTablesOrdersAndGateFailureMarks) {
  ValidationResults v = fake_results();
  RunRecord skipped;
  skipped.entry_id = "tank";
  skipped.options = {{"res", "64"}};
  skipped.status = RunStatus::Skipped;
  skipped.note = "no Vulkan device";
  v.runs.push_back(skipped);
  const std::string md = validation_markdown(v, {{"disk", ""}, {"tank", "a single run in this mode"}});
  // Header.
  EXPECT_TRUE(contains(md, "`bubbles validate --all --quick --report out` (quick mode) on 2026-12-14 03:00:00 UTC"));
  EXPECT_TRUE(contains(md, "commit 0123456789abcdef0123456789abcdef01234567"));
  EXPECT_TRUE(contains(md, "Fake CPU, 2 cores"));
  EXPECT_TRUE(contains(md, "Total wall time: 6.5 s"));
  EXPECT_TRUE(contains(md, "**FAIL**"));
  // Summary table: the target met at res 100, shown with the run closest to failing (ls
  // 0.5, not pls 0.2), and the gate failed.
  EXPECT_TRUE(contains(md, "| case | setting | headline error | target | met | seconds |"));
  EXPECT_TRUE(contains(md, "| disk | --res 100 | loss % = 0.5 | loss ≤ 1 % at res 100 | yes | 5 |")) << md;
  EXPECT_TRUE(contains(md, "| tank | every run | max \\|u\\| (m/s) = 0.005 | gate: max \\|u\\| ≤ 1e-4 m/s | **no — GATE FAILED** |"))
      << md;
  // Per-case table with the order columns, the orders' list and the per-run gate marks.
  EXPECT_TRUE(contains(md, "| res | flags | shape error | p | loss % | p | seconds | checks | status |"));
  EXPECT_TRUE(contains(md, "| 100 | `--method pls --res 100` | 2 | 2.00 | 0.2 | 2.91 | 3 |")) << md;
  EXPECT_TRUE(contains(md, "- shape error (method ls): 50 → 100: 2.00"));
  EXPECT_TRUE(contains(md, "**✗ GATE FAILED**"));
  EXPECT_TRUE(contains(md, "skipped: no Vulkan device"));
  // References and plots.
  EXPECT_TRUE(contains(md, "Reference: an exact disk (validation-data.md §1)."));
  EXPECT_TRUE(contains(md, "![disk: error against cost](validation/disk.png)"));
  EXPECT_TRUE(contains(md, "No plot: a single run in this mode."));
}

TEST(ValidationSummaryTable, MarksAFailedRun) {
  ValidationResults v = fake_results();
  v.runs[3].status = RunStatus::Failed;
  v.runs[3].note = "threw";
  v.runs[3].output = nullptr;
  const std::string table = validation_summary_table(v);
  EXPECT_TRUE(contains(table, "| disk | --method pls --res 100 | — | finishes | **no — RUN FAILED**: threw |")) << table;
}

TEST(RunValidationPlan, SkipsUnregisteredCasesAndMatchingInputErrorsAndFailsTheRest) {
  PlanEntry a = fake_gate_entry();  // res 16: fine; res 32: NaN headline
  PlanEntry b = fake_gate_entry();
  b.id = b.case_name = "gpu";
  b.skip_on_input_error = "Vulkan";
  b.skip_reason = "no Vulkan device";
  b.quick = {{{"res", "8"}}, {{"res", "9"}}};  // 8: no device (skip); 9: another InputError (fail)
  PlanEntry c = fake_gate_entry();
  c.id = c.case_name = "missing";
  c.quick = {{{"res", "1"}}};
  PlanEntry d = fake_gate_entry();
  d.id = d.case_name = "throws";
  d.quick = {{{"res", "2"}}};
  int calls = 0;
  auto run = [&](const std::string& name, const CaseOptions& o) -> nlohmann::json {
    ++calls;
    if (name == "gpu" && o.at("res") == "8") throw InputError("", 0, "--device", "no Vulkan device: none found");
    if (name == "gpu") throw InputError("", 0, "--scene", "not found");
    if (name == "throws") throw NumericalError("NaN in velocity at step 3");
    if (o.at("res") == "32") return {{"max_velocity", nullptr}, {"seconds", 0.1}};
    return {{"max_velocity", 1e-9}, {"seconds", 0.25}};
  };
  auto exists = [](const std::string& name) { return name != "missing"; };
  std::ostringstream progress;
  const std::vector<RunRecord> runs = run_validation_plan({a, b, c, d}, true, run, exists, progress);
  ASSERT_EQ(runs.size(), 6u);
  EXPECT_EQ(calls, 5);  // the unregistered case is never called
  EXPECT_EQ(runs[0].status, RunStatus::Ok);
  EXPECT_EQ(runs[1].status, RunStatus::Failed);  // non-finite headline
  EXPECT_TRUE(contains(runs[1].note, "not finite"));
  EXPECT_EQ(runs[2].status, RunStatus::Skipped);
  EXPECT_TRUE(contains(runs[2].note, "no Vulkan device"));
  EXPECT_EQ(runs[3].status, RunStatus::Failed);
  EXPECT_EQ(runs[4].status, RunStatus::Skipped);
  EXPECT_TRUE(contains(runs[4].note, "not registered"));
  EXPECT_EQ(runs[5].status, RunStatus::Failed);
  EXPECT_TRUE(contains(runs[5].note, "NaN in velocity"));
  // One progress line per run, numbered, with the flags and the case's seconds.
  const std::string p = progress.str();
  EXPECT_EQ(std::count(p.begin(), p.end(), '\n'), 6);
  EXPECT_TRUE(contains(p, "[1/6] tank --res 16 … 0.25 s\n")) << p;
  EXPECT_TRUE(contains(p, "[6/6] throws --res 2 … FAILED")) << p;
}

TEST(GnuplotScript, DrawsEverySettingWithLogAxesOnlyWherePositive) {
  ValidationResults v = fake_results();
  const std::vector<const RunRecord*> disk = entry_runs(v, "disk");
  std::vector<std::string> titles;
  const std::string data = gnuplot_data(v.plan[0], disk, &titles);
  ASSERT_EQ(titles, (std::vector<std::string>{"method ls", "method pls"}));
  // Headline (shape error) against seconds, sorted along x, labelled with the resolution;
  // blocks split by two blank lines.
  EXPECT_EQ(data, "# method ls\n0.5 40 50\n2 10 100\n\n\n# method pls\n0.7 8 50\n3 2 100\n");
  const std::string gp = gnuplot_script(v.plan[0], disk, "/tmp/x/plot.dat", "/tmp/x/plot.png");
  EXPECT_TRUE(contains(gp, "set terminal pngcairo size 480,320"));
  EXPECT_TRUE(contains(gp, "set output \"/tmp/x/plot.png\""));
  EXPECT_TRUE(contains(gp, "set logscale x\n"));
  EXPECT_TRUE(contains(gp, "set logscale y\n"));
  EXPECT_TRUE(contains(gp, "\"/tmp/x/plot.dat\" index 0 using 1:2"));
  EXPECT_TRUE(contains(gp, "\"/tmp/x/plot.dat\" index 1 using 1:2"));
  EXPECT_TRUE(contains(gp, "\"/tmp/x/plot.dat\" index 1 using 1:2:3 with labels"));
  EXPECT_TRUE(contains(gp, "title \"method pls\""));
  // A zero error cannot go on a log axis.
  v.runs[0].output["shape_error"] = 0.0;
  EXPECT_FALSE(contains(gnuplot_script(v.plan[0], entry_runs(v, "disk"), "d", "p"), "set logscale y"));
}

TEST(GnuplotPlot, MakesASmallPngWhenGnuplotIsOnPath) {
  if (!gnuplot_on_path()) GTEST_SKIP() << "gnuplot is not on PATH";
  ValidationResults v = fake_results();
  const std::string png = render_plot_png(v.plan[0], entry_runs(v, "disk"));
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_LT(png.size(), 100u * 1024u);  // "small": a 480x320 line plot is ~10-30 kB
}

TEST(WriteValidationReport, WritesMarkdownResultsAndPlotsWithoutTemporaries) {
  TestDir dir;
  ValidationResults v = fake_results();
  const std::string out = dir / "report";
  write_validation_report(v, out);
  const std::string md = read_all(out + "/validation.md");
  EXPECT_TRUE(contains(md, "# Validation report"));
  const nlohmann::json j = nlohmann::json::parse(read_all(out + "/validation/results.json"));
  EXPECT_EQ(j["mode"], "quick");
  ASSERT_EQ(j["entries"].size(), 2u);
  EXPECT_EQ(j["entries"][0]["runs"].size(), 4u);
  EXPECT_EQ(j["entries"][0]["runs"][0]["output"]["shape_error"], 40.0);
  EXPECT_FALSE(j["pass"].get<bool>());
  EXPECT_EQ(j["failures"].size(), 1u);
  if (gnuplot_on_path()) {
    EXPECT_TRUE(std::filesystem::exists(out + "/validation/disk.png"));
    EXPECT_TRUE(contains(md, "(validation/disk.png)"));
  } else {
    EXPECT_TRUE(contains(md, "gnuplot is not on PATH"));
  }
  for (const auto& e : std::filesystem::recursive_directory_iterator(out))
    EXPECT_FALSE(contains(e.path().filename().string(), ".tmp-")) << e.path();
}

TEST(SourceCommit, ReadsTheBranchHeadAndPackedRefs) {
  TestDir dir;
  const std::string hash = "89abcdef0123456789abcdef0123456789abcdef";
  std::filesystem::create_directories(dir.path() / ".git" / "refs" / "heads");
  testing::write_text(dir / ".git/HEAD", "ref: refs/heads/main\n");
  testing::write_text(dir / ".git/packed-refs", "# pack-refs with: peeled\n" + hash + " refs/heads/main\n");
  EXPECT_EQ(source_commit(dir.path().string()), hash);
  const std::string loose = "0000000000111111111122222222223333333333";
  testing::write_text(dir / ".git/refs/heads/main", loose + "\n");
  EXPECT_EQ(source_commit(dir.path().string()), loose);
  EXPECT_EQ(source_commit((dir.path() / "nowhere").string()), "");
}

// The plan names only cases and options the built command accepts (stress may not be
// registered yet: the runner skips it), and each entry is complete.
TEST(ValidationPlan, UsesOnlyRegisteredOptionsAndShowsWhatItBounds) {
  TestDir dir;
  const testing::Result list = run_bubbles(dir, "validate --list --json");
  ASSERT_EQ(list.exit_code, 0) << list.err;
  std::map<std::string, std::set<std::string>> accepted;
  for (const nlohmann::json& c : nlohmann::json::parse(list.out))
    accepted[c["name"]] = c["options"].get<std::set<std::string>>();
  std::set<std::string> ids;
  for (const PlanEntry& e : validation_plan()) {
    EXPECT_TRUE(ids.insert(e.id).second) << "duplicate id " << e.id;
    EXPECT_FALSE(e.quick.empty()) << e.id;
    EXPECT_FALSE(e.full.empty()) << e.id;
    ASSERT_FALSE(e.metrics.empty()) << e.id;
    EXPECT_FALSE(e.reference.empty()) << e.id;
    if (!accepted.count(e.case_name)) {
      EXPECT_EQ(e.case_name, "stress") << "plan names an unknown case";
      continue;
    }
    for (const std::vector<CaseOptions>* mode : {&e.quick, &e.full})
      for (const CaseOptions& o : *mode)
        for (const auto& [k, value] : o) EXPECT_TRUE(accepted[e.case_name].count(k)) << e.id << " --" << k;
    for (const ReportBound& b : e.bounds) {
      bool shown = false;
      for (const ReportMetric& m : e.metrics) shown = shown || m.field == b.metric;
      EXPECT_TRUE(shown) << e.id << ": bound on " << b.metric << " is not a shown metric";
    }
  }
}

TEST(ValidateAllFlags, ReportOrQuickWithoutAllAndAllWithACaseExitTwo) {
  TestDir dir;
  const std::pair<const char*, const char*> cases[] = {
      {"validate --report out", "--report"},
      {"validate --quick", "--quick"},
      {"validate --all zalesak", "CASE"},
      {"validate --all --res 50", "--res"},
      {"validate --all --list", "--list"},
  };
  for (const auto& [args, named] : cases) {
    const testing::Result r = run_bubbles(dir, args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, named)) << args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << args;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));  // nothing written before the flag check
}

}  // namespace
}  // namespace bubbles
