#include "app/bench_command.h"

#include <cmath>
#include <cstdio>
#include "sim/bench/projection_bench.h"

namespace bubbles {

nlohmann::json run_projection_benchmark(const std::vector<Vec3i>& sizes, int repeats) {
  return run_projection_bench(sizes, repeats);
}

namespace {

std::string text_of(const nlohmann::json& j) { return j.is_string() ? j.get<std::string>() : j.dump(); }

double number_or(const nlohmann::json& row, const char* key, double fallback) {
  const auto it = row.find(key);
  return it != row.end() && it->is_number() ? it->get<double>() : fallback;
}

}  // namespace

std::string projection_bench_text(const nlohmann::json& r) {
  std::string s;
  char buf[256];
  for (auto it = r.begin(); it != r.end(); ++it)
    if (it.key() != "sizes") s += it.key() + ": " + text_of(*it) + "\n";
  if (!r.contains("sizes") || !r["sizes"].is_array()) return s;
  std::snprintf(buf, sizeof buf, "%-14s %-18s %12s %6s %12s %12s %10s %8s\n", "res", "model", "unknowns", "iters",
                "best s", "median s", "GB/s", "triad");
  s += buf;
  for (const nlohmann::json& row : r["sizes"]) {
    std::string res = row.contains("res") ? text_of(row["res"]) : "?";
    if (row.contains("res") && row["res"].is_array() && row["res"].size() == 3)
      res = row["res"][0].dump() + "x" + row["res"][1].dump() + "x" + row["res"][2].dump();
    std::string model = row.contains("model") ? text_of(row["model"]) : "?";
    if (row.contains("density_ratio") && row["density_ratio"].is_number())
      model += " 1:" + std::to_string(int(std::lround(row["density_ratio"].get<double>())));
    const nlohmann::json secs = row.contains("seconds") && row["seconds"].is_object() ? row["seconds"] : nlohmann::json::object();
    std::snprintf(buf, sizeof buf, "%-14s %-18s %12.0f %6.0f %12.4f %12.4f %10.2f %7.1f%%\n", res.c_str(), model.c_str(),
                  number_or(row, "unknowns", 0), number_or(row, "iterations", 0), number_or(secs, "best", 0),
                  number_or(secs, "median", 0), number_or(row, "achieved_gbs", 0),
                  100.0 * number_or(row, "fraction_of_triad", 0));
    s += buf;
  }
  return s;
}

}  // namespace bubbles
