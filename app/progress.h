#pragma once
/// Progress of a run on stdout: frame k/N, simulated time, steps, ETA.
#include <cstdint>
#include <cstdio>
#include <string>
#include "sim/core/timer.h"

namespace bubbles {

/// One progress line: "frame k/N  t=1.23 s  steps 345  ETA 0:42".
/// `sim_time` in s, `steps` = grid steps so far, `eta_seconds` < 0 when unknown.
std::string progress_line(int k, int n, double sim_time, int64_t steps, double eta_seconds);

/// Prints progress as frames finish. On a terminal one line is rewritten in place
/// ("\r" + clear to end of line); otherwise (a pipe, a log file) one plain line per frame.
class Progress {
 public:
  enum class Style { Off, Terminal, Lines };
  /// Style::Terminal when `out` is a TTY, Style::Lines otherwise; Off when `quiet`.
  static Style style_for(std::FILE* out, bool quiet);

  /// `total` = frames of the run; `already_done` = frames finished before this process
  /// started (a resumed run), left out of the ETA's mean.
  Progress(std::FILE* out, Style style, int total, int already_done = 0);
  /// Frame k (1-based) enters `phase` ("simulate", "render"): on a terminal the line
  /// shows it in place; plain output prints only finished frames.
  void phase(int k, const std::string& phase);
  /// Frame k (1-based count of frames done) finished at simulated time `sim_time` (s)
  /// after `steps` grid steps in all. ETA = mean wall time per frame of this process x
  /// frames left.
  void frame_done(int k, double sim_time, int64_t steps);
  /// Ends an in-place line with a newline so later output starts on its own line.
  void finish();

 private:
  std::FILE* out_;
  Style style_;
  int total_;
  int already_done_;
  bool open_line_ = false;
  Stopwatch watch_;
};

}  // namespace bubbles
