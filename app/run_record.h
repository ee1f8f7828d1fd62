#pragma once
/// The run folder's record, DIR/run.json (written by `bubbles run`/`simulate` after every
/// frame; read back by `--resume`, `render DIR` and `preview DIR`).
#include <string>
#include <nlohmann/json.hpp>

namespace bubbles {

/// DIR/run.json.
std::string run_record_path(const std::string& dir);

/// DIR/run.json parsed. Throws InputError naming the file (exit 2) when it is missing
/// ("<what_missing_means>: run.json is missing") or not a JSON object.
nlohmann::json read_run_record(const std::string& dir, const std::string& what_missing_means);

}  // namespace bubbles
