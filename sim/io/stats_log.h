#pragma once
/// Per-frame statistics as JSON: one object per line of DIR/stats.jsonl.
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include "sim/solver/simulation.h"

namespace bubbles {

/// One stats.jsonl record: frame, time (s), dt_min / dt_max (s), steps, water_volume
/// (m^3), max_velocity (m/s, max |u| next to water), pressure_iterations_max / _total,
/// pressure_residual_max (relative), escaped_particles, backend, and seconds
/// {phase: wall s}. Field names are part of the output format: do not rename.
nlohmann::json frame_stats_json(const FrameStats& s);

/// Appends one JSON line per frame to DIR/stats.jsonl.
///
/// Each append rewrites the whole file through write_file_atomic (temp + fsync +
/// rename), so a run killed at any instant (even SIGKILL or power loss) leaves the file
/// with complete lines only: the old k lines or the new k+1. A single O_APPEND write()
/// would be cheaper but is not atomic on Linux: a fatal signal is checked between page
/// copies, so a line that straddles a page boundary can be cut. The rewrite costs
/// O(lines) bytes per frame, about 1 KB times the frame count, which is negligible
/// next to a simulated frame. Readers following the file need `tail -F`.
class StatsLog {
 public:
  /// Starts an empty DIR/stats.jsonl (replacing a previous run's, atomically). The
  /// folder must exist. Throws WriteError.
  explicit StatsLog(const std::string& dir);
  /// Continues DIR/stats.jsonl of a resumed run: keeps the lines of frames
  /// 1..last_frame (in order; lines of later frames, written by the run that was
  /// killed, are dropped) and rewrites the file atomically. A missing file starts empty.
  StatsLog(const std::string& dir, int last_frame);
  /// Appends `record` as one line (compact JSON, no newlines inside). Throws WriteError.
  void append(const nlohmann::json& record);
  /// Path of the stats file.
  const std::string& path() const { return path_; }
  /// Lines written so far.
  size_t lines() const { return count_; }

 private:
  std::string path_;
  std::string text_;
  size_t count_ = 0;
};

}  // namespace bubbles
