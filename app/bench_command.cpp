#include "app/bench_command.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <memory>
#include <sstream>
#include <thread>
#include "sim/backend/backend.h"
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

// ---- bench kernels --------------------------------------------------------------------

#ifdef BUBBLES_HAVE_VULKAN
#include "sim/vulkan/kernel_bench.h"
#include "sim/vulkan/vulkan_context.h"
#ifdef BUBBLES_VK_GRID
#include "sim/vulkan/grid/grid_bench.h"
#endif
#ifdef BUBBLES_VK_PRESSURE
#include "sim/vulkan/pressure/pressure_bench.h"
#endif
#ifdef BUBBLES_VK_LEVELSET
#include "sim/vulkan/levelset/levelset_bench.h"
#endif
#ifdef BUBBLES_VK_SPH
#include "sim/vulkan/sph/sph_bubble_bench.h"
#include "sim/vulkan/sph/sph_pair_bench.h"
#endif
#endif

namespace bubbles {

nlohmann::json run_kernel_benchmark(const std::string& device, const std::vector<std::string>& families, int repeats,
                                    bool large) {
#ifndef BUBBLES_HAVE_VULKAN
  (void)device, (void)families, (void)repeats, (void)large;
  throw InputError("", 0, "bench kernels", "this build has no Vulkan backend (BUBBLES_ENABLE_VULKAN=OFF)");
#else
  if (device != "cpu" && device != "vulkan")
    throw InputError("", 0, "--device", "unknown device '" + device + "'", "cpu|vulkan");
  std::unique_ptr<gpu::Context> ctx;
  std::string device_name = "host CPU (" + std::to_string(std::thread::hardware_concurrency()) + " threads)";
  if (device == "vulkan") {
    resolve_backend("vulkan");  // exit 2 with the reason when there is no device
    ctx = gpu::Context::create(/*allow_cpu=*/true);
    device_name = ctx->info().name + " [" + gpu::device_kind_name(ctx->info().kind) + "]";
  }
  using Bench = std::vector<gpu::KernelTiming> (*)(gpu::Context*, const gpu::KernelBenchOptions&);
  const std::vector<std::pair<std::string, Bench>> built = {
#ifdef BUBBLES_VK_GRID
      {"grid", &gpu::bench_grid_kernels},
#endif
#ifdef BUBBLES_VK_PRESSURE
      {"pressure", &gpu::bench_pressure_kernels},
#endif
#ifdef BUBBLES_VK_LEVELSET
      {"levelset", &gpu::bench_levelset_kernels},
#endif
#ifdef BUBBLES_VK_SPH
      {"sph", &gpu::bench_sph_pair_kernels},
      {"sph", &gpu::bench_sph_bubble_kernels},
#endif
  };
  std::string names;
  for (const auto& [name, fn] : built) names += (names.empty() ? "" : "|") + name;
  for (const std::string& f : families) {
    bool found = false;
    for (const auto& [name, fn] : built) found = found || name == f;
    if (!found) throw InputError("", 0, "--families", "no kernel family '" + f + "' in this build", names);
  }
  gpu::KernelBenchOptions opts;
  opts.repeats = repeats;
  opts.large = large;
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& [name, fn] : built) {
    if (!families.empty() && std::find(families.begin(), families.end(), name) == families.end()) continue;
    for (const gpu::KernelTiming& t : fn(ctx.get(), opts)) {
      rows.push_back({{"family", t.family},
                      {"kernel", t.kernel},
                      {"size", t.size},
                      {"seconds", t.seconds},
                      {"bytes", t.bytes},
                      {"gb_per_s", t.seconds > 0 ? t.bytes / t.seconds * 1e-9 : 0.0},
                      {"repeats", t.repeats}});
    }
  }
  return {{"benchmark", "kernels"}, {"device", device}, {"device_name", device_name}, {"large", large},
          {"repeats", repeats}, {"kernels", rows}};
#endif
}

std::string kernel_bench_text(const nlohmann::json& r) {
  std::ostringstream s;
  s << "device: " << r.at("device").get<std::string>() << " (" << r.at("device_name").get<std::string>() << ")\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-9s %-34s %-16s %12s %9s\n", "family", "kernel", "size", "ms/call", "GB/s");
  s << line;
  for (const nlohmann::json& k : r.at("kernels")) {
    std::snprintf(line, sizeof line, "%-9s %-34s %-16s %12.3f %9.2f\n", k.at("family").get<std::string>().c_str(),
                  k.at("kernel").get<std::string>().c_str(), k.at("size").get<std::string>().c_str(),
                  k.at("seconds").get<double>() * 1e3, k.at("gb_per_s").get<double>());
    s << line;
  }
  return s.str();
}

}  // namespace bubbles

// ---- bench step -----------------------------------------------------------------------

#include <array>
#include <map>
#include "sim/scene/scene_loader.h"
#include "sim/scene/scene_sections.h"
#include "sim/solver/simulation.h"
#include "sim/sph/bubble_system.h"

namespace bubbles {

nlohmann::json run_step_benchmark(const std::string& scene_path, const std::string& device, int64_t bubbles,
                                  int steps, int cells) {
  if (device != "cpu" && device != "vulkan")
    throw InputError("", 0, "--device", "unknown device '" + device + "'", "cpu|vulkan");
  const Backend backend = resolve_backend(device);
  Scene scene = load_scene_file(scene_path);
  if (cells > 0) {
    // The same box at another resolution: the y and z extents must stay whole cells.
    DomainDesc& d = scene.domain;
    const std::array<double, 3> extent{double(d.max.x - d.min.x), double(d.max.y - d.min.y),
                                       double(d.max.z - d.min.z)};
    const Vec3i res = derive_resolution(extent, cells, d.slab());
    const double new_dx = extent[0] / double(cells);
    for (int a = 1; a < (d.slab() ? 2 : 3); ++a)
      if (!whole_cells(extent[size_t(a)], new_dx))
        throw InputError("", 0, "--cells", "the domain's y and z extents are not whole cells of dx = extent.x / " +
                                               std::to_string(cells),
                         "a cell count that divides the domain into cubes (e.g. a divisor of the scene's own)");
    d.res = res;
    d.dx = float(new_dx);
  }
  const float dx = scene.domain.dx;
  if (bubbles > 0) {
    // All of them in the first step: an emitter whose window is the first microsecond
    // (count = rate x time inside the window), uniform over the lower half of the domain.
    BubbleSystemSettings& bs = scene.bubbles.system;
    scene.bubbles.enabled = true;
    bs.max_bubbles = std::max<size_t>(bs.max_bubbles, size_t(bubbles));
    BubbleEmitter e;
    const Vec3f lo = scene.domain.min, hi = scene.domain.max;
    e.lo = lo + Vec3f(2.0f * dx);
    e.hi = Vec3f(hi.x - 2.0f * dx, lo.y + 0.5f * (hi.y - lo.y), hi.z - 2.0f * dx);
    if (scene.domain.slab()) e.lo.z = lo.z, e.hi.z = hi.z;
    e.r_min = scene.bubbles.radius_min > 0 ? scene.bubbles.radius_min : 0.3f * dx;
    e.r_max = scene.bubbles.radius_max > 0 ? scene.bubbles.radius_max : 0.8f * dx;
    constexpr float kWindow = 1e-6f;  // s
    e.end = kWindow;
    e.rate = float(double(bubbles) / double(kWindow));
    bs.emitters = {e};
  }
  Stopwatch setup;
  Simulation sim(scene, backend);
  const double setup_s = setup.seconds();
  Stopwatch first;
  sim.step(sim.stable_dt());  // emits the bubbles
  const double first_s = first.seconds();
  std::vector<double> t;
  std::map<std::string, std::vector<double>> phase_steps;  // phase -> seconds per timed step
  for (int k = 0; k < steps; ++k) {
    const double dt = sim.stable_dt();
    const PhaseTimes before = sim.phase_seconds();
    Stopwatch w;
    sim.step(dt);
    t.push_back(w.seconds());
    for (const auto& [name, sec] : sim.phase_seconds()) {
      const auto it = before.find(name);
      phase_steps[name].push_back(sec - (it == before.end() ? 0.0 : it->second));
    }
  }
  const Simulation::DeviceUsage usage = sim.take_device_usage();  // the timed steps' traffic
  sim.sync_to_host();
  std::vector<double> sorted = t;
  std::sort(sorted.begin(), sorted.end());
  nlohmann::json j;
  j["benchmark"] = "step";
  j["scene"] = scene_path;
  j["device"] = backend_name(backend);
  j["device_name"] = backend_device_name(backend);
  j["res"] = {scene.domain.res.x, scene.domain.res.y, scene.domain.res.z};
  j["cells"] = scene.domain.res.volume();
  j["bubbles_requested"] = bubbles;
  j["bubbles_live"] = sim.bubbles() ? sim.bubbles()->particles().size() : 0;
  j["setup_seconds"] = setup_s;
  j["first_step_seconds"] = first_s;
  j["step_seconds"] = t;
  j["median_step_seconds"] = sorted.empty() ? 0.0 : sorted[sorted.size() / 2];
  j["dx"] = scene.domain.dx;
  nlohmann::json phase_median = nlohmann::json::object();
  for (auto& [name, v] : phase_steps) {
    std::sort(v.begin(), v.end());
    phase_median[name] = v[v.size() / 2];
  }
  j["median_phase_seconds"] = phase_median;
  j["device_phases"] = usage.phases;
  j["transfer_bytes_per_step"] = usage.transfer_bytes / double(std::max(1, steps));
  return j;
}

std::string step_bench_text(const nlohmann::json& r) {
  std::ostringstream s;
  for (const auto& [k, v] : r.items()) s << k << ": " << v.dump() << "\n";
  return s.str();
}

}  // namespace bubbles
