#include "app/bench_command.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include "sim/bench/projection_bench.h"
#include "sim/bench/sph_bench.h"
#include "sim/core/error.h"

namespace bubbles {

nlohmann::json run_projection_benchmark(const std::vector<Vec3i>& sizes, int repeats) {
  return run_projection_bench(sizes, repeats);
}

std::vector<size_t> parse_bubble_counts(const std::string& text) {
  std::vector<size_t> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const long long v = std::strtoll(item.c_str(), &end, 10);
    if (item.empty() || end == item.c_str() || *end != '\0' || v <= 0)
      throw InputError("", 0, "--counts", "'" + item + "' is not a positive bubble count", "e.g. 10000,100000");
    out.push_back(size_t(v));
  }
  if (out.empty()) throw InputError("", 0, "--counts", "no bubble count given", "e.g. 10000,100000");
  return out;
}

nlohmann::json run_sph_benchmark(const std::vector<size_t>& counts, int repeats, int substeps, float per_cell) {
  SphBenchOptions o;
  o.counts = counts;
  o.repeats = repeats;
  o.substeps = substeps;
  o.per_cell = per_cell;
  return run_sph_bench(o);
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

std::string sph_bench_text(const nlohmann::json& r) {
  std::string s;
  char buf[512];
  for (auto it = r.begin(); it != r.end(); ++it)
    if (it.key() != "counts") s += it.key() + ": " + text_of(*it) + "\n";
  if (!r.contains("counts") || !r["counts"].is_array()) return s;
  // Phase columns: the per-substep phases (sub_*) of the first row, in its order.
  std::vector<std::string> sub, step;
  if (!r["counts"].empty() && r["counts"][0].contains("phases_ms"))
    for (auto it = r["counts"][0]["phases_ms"].begin(); it != r["counts"][0]["phases_ms"].end(); ++it)
      (it.key().find(".sub_") != std::string::npos ? sub : step).push_back(it.key());
  const auto short_name = [](const std::string& k) {
    const size_t p = k.find('_');
    return p == std::string::npos ? k : k.substr(p + 1);
  };
  std::snprintf(buf, sizeof buf, "%-9s %10s %8s %6s", "bubbles", "substep ms", "ns/bub", "nbrs");
  s += buf;
  for (const std::string& k : sub) {
    std::snprintf(buf, sizeof buf, " %12s", short_name(k).c_str());
    s += buf;
  }
  s += "   | per grid step ms:";
  for (const std::string& k : step) {
    s += ' ';
    s += short_name(k);
  }
  s += "\n";
  for (const nlohmann::json& row : r["counts"]) {
    std::snprintf(buf, sizeof buf, "%-9.0f %10.2f %8.0f %6.1f", number_or(row, "bubbles", 0), number_or(row, "substep_ms", 0),
                  number_or(row, "ns_per_bubble", 0), number_or(row, "neighbors_mean", 0));
    s += buf;
    const nlohmann::json ph = row.contains("phases_ms") ? row["phases_ms"] : nlohmann::json::object();
    for (const std::string& k : sub) {
      std::snprintf(buf, sizeof buf, " %12.2f", number_or(ph, k.c_str(), 0));
      s += buf;
    }
    s += "   |";
    for (const std::string& k : step) {
      std::snprintf(buf, sizeof buf, " %.2f", number_or(ph, k.c_str(), 0));
      s += buf;
    }
    s += "\n";
  }
  return s;
}

}  // namespace bubbles
