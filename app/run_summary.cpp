#include "app/run_summary.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include "app/cli_args.h"
#include "app/run_record.h"
#include "sim/core/error.h"

namespace bubbles {

SpreadStats spread_of(std::vector<double> values) {
  SpreadStats s;
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  s.min = values.front();
  s.max = values.back();
  const size_t n = values.size();
  s.median = n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
  for (double v : values) s.total += v;
  return s;
}

RunSummary summarise_run(const std::string& dir) {
  RunSummary s;
  s.dir = dir;
  s.record = read_run_record(dir, "not a run folder");
  const std::string stats_path = dir + "/stats.jsonl";
  std::ifstream in(stats_path);
  if (!in) throw InputError(stats_path, 0, "", "stats.jsonl is missing", "a folder written by `bubbles run`");
  std::string line;
  int line_no = 0;
  std::vector<double> sim, render;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("frame") || !j.contains("seconds") ||
        !j["seconds"].is_object())
      throw InputError(stats_path, line_no, "", "not a stats record (a JSON object with frame and seconds)",
                       "one line per frame as `bubbles run` writes them");
    RunFrameTimes f;
    f.frame = j["frame"].get<int>();
    f.time = j.value("time", 0.0);
    f.steps = j.value("steps", 0);
    f.bubbles = j.value("bubbles", int64_t(0));
    f.popped = j.value("bubbles_popped", int64_t(0));
    const nlohmann::json& sec = j["seconds"];
    f.simulate_seconds = sec.value("total", 0.0);
    f.render_seconds = sec.value("render", 0.0);
    f.write_seconds = sec.value("write", 0.0);
    for (const auto& [name, v] : sec.items())
      if (v.is_number()) s.phase_totals[name] += v.get<double>();
    s.steps += f.steps;
    s.popped += f.popped;
    if (f.bubbles > s.bubbles_max || s.frames.empty()) {
      s.bubbles_max = f.bubbles;
      s.bubbles_max_frame = f.frame;
    }
    s.animation_seconds = f.time;
    sim.push_back(f.simulate_seconds);
    if (sec.contains("render")) render.push_back(f.render_seconds);
    s.frames.push_back(f);
  }
  s.simulate = spread_of(sim);
  s.render = spread_of(render);
  s.frames_rendered = int(render.size());
  return s;
}

namespace {

nlohmann::json spread_json(const SpreadStats& s) {
  return {{"min", s.min}, {"median", s.median}, {"max", s.max}, {"total", s.total}};
}

}  // namespace

nlohmann::json run_summary_json(const RunSummary& s, bool per_frame) {
  nlohmann::json j;
  j["dir"] = s.dir;
  j["scene_name"] = s.record.value("scene_name", std::string());
  j["status"] = s.record.value("status", std::string());
  j["backend"] = s.record.value("backend", std::string());
  if (s.record.contains("grid")) j["grid"] = s.record["grid"];
  j["frames"] = int64_t(s.frames.size());
  j["animation_seconds"] = s.animation_seconds;
  j["steps"] = s.steps;
  j["bubbles_max"] = s.bubbles_max;
  j["bubbles_max_frame"] = s.bubbles_max_frame;
  j["bubbles_popped"] = s.popped;
  j["simulate_seconds"] = spread_json(s.simulate);
  j["render_seconds"] = spread_json(s.render);
  j["frames_rendered"] = s.frames_rendered;
  j["phase_totals"] = s.phase_totals;
  j["wall_seconds"] = s.record.contains("seconds") ? s.record["seconds"].value("total", 0.0) : 0.0;
  if (per_frame) {
    nlohmann::json rows = nlohmann::json::array();
    for (const RunFrameTimes& f : s.frames)
      rows.push_back({{"frame", f.frame}, {"time", f.time}, {"steps", f.steps}, {"bubbles", f.bubbles},
                      {"popped", f.popped}, {"simulate", f.simulate_seconds}, {"render", f.render_seconds},
                      {"write", f.write_seconds}});
    j["per_frame"] = std::move(rows);
  }
  return j;
}

std::string run_summary_text(const RunSummary& s, bool per_frame) {
  std::ostringstream o;
  char buf[256];
  const nlohmann::json& r = s.record;
  o << "run: " << s.dir << " (" << r.value("scene_name", std::string("?")) << ", " << r.value("status", std::string("?"))
    << ", backend " << r.value("backend", std::string("?")) << ")\n";
  if (r.contains("grid") && r["grid"].contains("res")) {
    const auto& res = r["grid"]["res"];
    std::snprintf(buf, sizeof buf, "grid: %d x %d x %d cells of %g m\n", res[0].get<int>(), res[1].get<int>(),
                  res[2].get<int>(), r["grid"].value("dx", 0.0));
    o << buf;
  }
  std::snprintf(buf, sizeof buf, "frames: %zu (t = %.3f s of animation), %lld grid steps\n", s.frames.size(),
                s.animation_seconds, static_cast<long long>(s.steps));
  o << buf;
  std::snprintf(buf, sizeof buf, "bubbles: at most %lld (frame %d), %lld popped\n",
                static_cast<long long>(s.bubbles_max), s.bubbles_max_frame, static_cast<long long>(s.popped));
  o << buf;
  auto spread_line = [&](const char* name, const SpreadStats& v) {
    std::snprintf(buf, sizeof buf, "%s s per frame: min %.3g, median %.3g, max %.3g; total %s (%.1f s)\n", name, v.min,
                  v.median, v.max, format_duration(v.total).c_str(), v.total);
    o << buf;
  };
  spread_line("simulate", s.simulate);
  if (s.frames_rendered > 0) spread_line("render", s.render);
  else o << "render: no frame rendered\n";
  o << "phases (s, summed):";
  for (const auto& [name, v] : s.phase_totals) {
    std::snprintf(buf, sizeof buf, " %s %.1f", name.c_str(), v);
    o << buf;
  }
  o << "\n";
  if (per_frame) {
    o << "frame  t (s)   steps  bubbles  popped  simulate s  render s\n";
    for (const RunFrameTimes& f : s.frames) {
      std::snprintf(buf, sizeof buf, "%5d  %6.3f  %5d  %7lld  %6lld  %10.3f  %8.3f\n", f.frame, f.time, f.steps,
                    static_cast<long long>(f.bubbles), static_cast<long long>(f.popped), f.simulate_seconds,
                    f.render_seconds);
      o << buf;
    }
  }
  return o.str();
}

}  // namespace bubbles
