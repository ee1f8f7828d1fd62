#pragma once
/// `bubbles info DIR`: what a run folder's stats.jsonl and run.json say about the run:
/// frames, animation time, steps, bubble counts, and where the wall time went (simulation
/// and render seconds per frame and in total). The paper-scene timings in
/// docs/performance.md are printed by this.
#include <map>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

namespace bubbles {

/// One stats.jsonl line, reduced to what the summary shows.
struct RunFrameTimes {
  int frame = 0;
  double time = 0;             ///< animation time at the end of the frame (s)
  int steps = 0;               ///< grid steps taken in the frame
  int64_t bubbles = 0;         ///< bubbles alive at the end of the frame
  int64_t popped = 0;          ///< bubbles popped during the frame
  double simulate_seconds = 0; ///< seconds.total: the grid steps and bubbles (wall s)
  double render_seconds = 0;   ///< seconds.render (0 when not rendered)
  double write_seconds = 0;    ///< seconds.write (cache file)
};

/// Min / median / max / sum of a per-frame quantity.
struct SpreadStats {
  double min = 0, median = 0, max = 0, total = 0;
};

/// The whole run's summary.
struct RunSummary {
  std::string dir;
  nlohmann::json record;               ///< run.json as read
  std::vector<RunFrameTimes> frames;   ///< in stats.jsonl order
  std::map<std::string, double> phase_totals;  ///< summed seconds.* over the frames
  SpreadStats simulate;                ///< per-frame simulation seconds
  SpreadStats render;                  ///< per-frame render seconds, over the rendered frames
  int frames_rendered = 0;
  int64_t steps = 0, bubbles_max = 0, popped = 0;
  int bubbles_max_frame = 0;
  double animation_seconds = 0;        ///< time of the last frame
};

/// Reads DIR/run.json and DIR/stats.jsonl. Throws InputError naming the file (exit 2)
/// when either is missing or a stats line is not a JSON object with "frame" and "seconds".
RunSummary summarise_run(const std::string& dir);

/// Spread of `values` (all zeros when empty).
SpreadStats spread_of(std::vector<double> values);

/// Text: totals, then one line per frame when `per_frame`.
std::string run_summary_text(const RunSummary& s, bool per_frame);
/// JSON: the same fields; "frames" holds every frame's times when `per_frame`.
nlohmann::json run_summary_json(const RunSummary& s, bool per_frame);

}  // namespace bubbles
