#include "app/run_record.h"

#include <fstream>
#include "sim/core/error.h"

namespace bubbles {

std::string run_record_path(const std::string& dir) { return dir + "/run.json"; }

nlohmann::json read_run_record(const std::string& dir, const std::string& what_missing_means) {
  const std::string path = run_record_path(dir);
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "", what_missing_means + ": run.json is missing", "a folder written by `bubbles run`");
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object())
    throw InputError(path, 0, "", "run.json is not readable (not a JSON object)", "a folder written by `bubbles run`");
  return j;
}

}  // namespace bubbles
