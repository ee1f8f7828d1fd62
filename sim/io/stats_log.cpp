#include "sim/io/stats_log.h"

#include <fstream>

#include "sim/io/atomic_file.h"

namespace bubbles {

nlohmann::json frame_stats_json(const FrameStats& s) {
  nlohmann::json seconds = nlohmann::json::object();
  for (const auto& [phase, sec] : s.seconds) seconds[phase] = sec;
  nlohmann::json j{
      {"frame", s.frame},
      {"time", s.time},
      {"dt_min", s.dt_min},
      {"dt_max", s.dt_max},
      {"steps", s.steps},
      {"water_volume", s.water_volume},
      {"max_velocity", s.max_speed},
      {"pressure_iterations_max", s.pressure_iterations_max},
      {"pressure_iterations_total", s.pressure_iterations_total},
      {"viscosity_iterations_max", s.viscosity_iterations_max},
      {"pressure_residual_max", s.pressure_residual_max},
      {"escaped_particles", s.escaped_particles},
      {"bubbles", s.bubbles},
      {"bubble_substeps_max", s.bubble_substeps_max},
      {"bubbles_emitted", s.bubbles_emitted},
      {"bubbles_from_air", s.bubbles_from_air},
      {"bubbles_popped", s.bubbles_popped},
      {"bubbles_refused", s.bubbles_refused},
      {"bubbles_neighbor_capped", s.bubbles_neighbor_capped},
      {"bubbles_slip_capped", s.bubbles_slip_capped},
      {"bubbles_reactions_capped", s.bubbles_reactions_capped},
      {"backend", s.backend},
      {"seconds", seconds},
  };
  if (s.backend != "cpu") {
    j["device_phases"] = s.device_phases;
    j["transfer_bytes"] = s.transfer_bytes;
  }
  return j;
}

StatsLog::StatsLog(const std::string& dir) : path_(dir + "/stats.jsonl") {
  write_file_atomic(path_, text_);
}

StatsLog::StatsLog(const std::string& dir, int last_frame) : path_(dir + "/stats.jsonl") {
  std::ifstream in(path_);
  for (std::string line; std::getline(in, line);) {
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.contains("frame") || !j["frame"].is_number_integer()) continue;
    if (j["frame"].get<int>() > last_frame) continue;
    text_ += line + "\n";
    ++count_;
  }
  write_file_atomic(path_, text_);
}

void StatsLog::append(const nlohmann::json& record) {
  // dump() without indent emits no raw newlines (they are escaped inside strings).
  std::string next = text_ + record.dump() + "\n";
  write_file_atomic(path_, next);
  text_ = std::move(next);
  ++count_;
}

}  // namespace bubbles
