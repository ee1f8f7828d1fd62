#include "sim/bench/projection_bench.h"
#include "sim/grid/tank_scene.h"

#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <unistd.h>
#include "sim/core/error.h"
#include "sim/core/rng.h"
#include "sim/core/timer.h"
#include "sim/grid/mac_grid.h"
#include "sim/grid/pressure_projection.h"

namespace bubbles {

size_t triad_elements() {
  // Four times the last-level cache the OS reports (this VM reports a 508 MiB L3), at
  // least 2^24 and at most 2^27 doubles per array.
  const long l3 = sysconf(_SC_LEVEL3_CACHE_SIZE);
  const size_t want = l3 > 0 ? size_t(4) * size_t(l3) / 24 : 0;
  return std::clamp(want, size_t(1) << 24, size_t(1) << 27);
}

double measure_triad_bandwidth_gbs() { return measure_triad_bandwidth_gbs(triad_elements(), 10); }

double measure_triad_bandwidth_gbs(size_t n, int passes) {
  BUBBLES_CHECK_GT(n, size_t(0));
  BUBBLES_CHECK_GT(passes, 0);
  std::unique_ptr<double[]> a(new double[n]), b(new double[n]), c(new double[n]);
  const tbb::blocked_range<size_t> all(0, n, 1 << 16);
  // First touch with the same static partition the timed loop uses.
  tbb::static_partitioner part;
  tbb::parallel_for(all, [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i != r.end(); ++i) { a[i] = 0.0; b[i] = 1.0; c[i] = 2.0; }
  }, part);
  const double s = 3.0;
  double best = 1e30;
  for (int p = 0; p < passes; ++p) {
    Stopwatch w;
    tbb::parallel_for(all, [&](const tbb::blocked_range<size_t>& r) {
      double* __restrict pa = a.get();
      const double* __restrict pb = b.get();
      const double* __restrict pc = c.get();
      for (size_t i = r.begin(); i != r.end(); ++i) pa[i] = pb[i] + s * pc[i];
    }, part);
    best = std::min(best, w.seconds());
  }
  BUBBLES_CHECK_EQ(a[n / 2], 7.0);  // keeps the loop from being optimised away
  return 24.0 * double(n) / best / 1e9;
}

std::vector<Vec3i> default_projection_bench_sizes() { return {{64, 64, 64}, {128, 128, 128}, {256, 128, 128}}; }

std::string cpu_model_name() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const size_t colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  }
  return "unknown";
}

namespace {

/// The bench scene: the shared tank (sim/grid/tank_scene.h), water below a wavy surface
/// at about half height, a sphere obstacle in the water, open top.
struct BenchTank : Tank {
  int64_t water_cells = 0;
};

BenchTank make_bench_tank(Vec3i res, float dt) {
  BenchTank t;
  static_cast<Tank&>(t) =
      make_tank(res, [](float x, float z) { return 0.5f + 0.05f * std::sin(6.0f * x) * std::cos(5.0f * z); }, true, true);
  for (size_t n = 0; n < t.phi.count(); ++n) t.water_cells += (!t.solids.solid[n] && t.phi[n] < 0.0f) ? 1 : 0;
  Pcg32 rng(2024);
  for (int a = 0; a < 3; ++a)
    for (size_t n = 0; n < t.u[a].count(); ++n) t.u[a][n] = rng.uniform(-0.1f, 0.1f) + (a == 1 ? -9.81f * dt : 0.0f);
  return t;
}

}  // namespace

nlohmann::json run_projection_bench(const std::vector<Vec3i>& sizes, int repeats) {
  BUBBLES_CHECK_GT(repeats, 0);
  nlohmann::json out;
  out["cpu_model"] = cpu_model_name();
  out["threads"] = tbb::info::default_concurrency();
  out["triad_array_mib"] = double(triad_elements()) * 8.0 / 1048576.0;
  out["l3_cache_mib"] = double(std::max(0L, sysconf(_SC_LEVEL3_CACHE_SIZE))) / 1048576.0;
  out["triad_gbs"] = measure_triad_bandwidth_gbs();
  out["bytes_model"] =
      "compulsory traffic: every array a kernel reads or writes counted once per pass over the interior "
      "cells (float 4 B, double 8 B, flags 1 B), neighbours of a stencil assumed to hit in cache, no "
      "write-allocate; summed over the setup, every CG iteration and every multigrid level";
  const ProjectionSettings settings;
  out["settings"] = {{"tolerance", settings.tolerance},
                     {"max_iterations", settings.max_iterations},
                     {"density", settings.density},
                     {"smoother", "red-black Gauss-Seidel, 2 sweeps before and after"}};
  const float dt = 1.0f / 60.0f;
  // The free-surface model, then the two-phase model (air solved too: every open cell an
  // unknown, variable coefficients) at density ratios 10 and 1000.
  struct Model {
    const char* name;
    float ratio;  // rho_water / rho_air; 0 for the free surface
  };
  const Model models[] = {{"free-surface", 0.0f}, {"two-phase", 10.0f}, {"two-phase", 1000.0f}};
  nlohmann::json rows = nlohmann::json::array();
  for (const Vec3i& res : sizes) {
   const BenchTank t = make_bench_tank(res, dt);
   int64_t open_cells = 0;
   for (size_t n = 0; n < t.solids.solid.count(); ++n) open_cells += t.solids.solid[n] ? 0 : 1;
   for (const Model& model : models) {
    ProjectionSettings ms = settings;
    ms.two_phase = model.ratio > 0;
    if (ms.two_phase) ms.air_density = ms.density / model.ratio;
    PressureProjection proj;
    MacVelocity u = t.u;
    ProjectionResult r = proj.project(t.g, t.solids, t.phi, dt, u, ms);  // warm-up (allocation)
    std::vector<double> seconds;
    for (int k = 0; k < repeats; ++k) {
      u = t.u;
      Stopwatch w;
      r = proj.project(t.g, t.solids, t.phi, dt, u, ms);
      seconds.push_back(w.seconds());
    }
    std::sort(seconds.begin(), seconds.end());
    const double best = seconds.front(), median = seconds[seconds.size() / 2];
    const double bytes = proj.last_bytes_moved();
    const double gbs = bytes / best / 1e9;
    rows.push_back({{"res", {res.x, res.y, res.z}},
                    {"model", model.name},
                    {"density_ratio", ms.two_phase ? nlohmann::json(model.ratio) : nlohmann::json(nullptr)},
                    {"cells", res.volume()},
                    {"water_cells", t.water_cells},
                    {"unknowns", ms.two_phase ? open_cells : t.water_cells},
                    {"seconds", {{"best", best}, {"median", median}, {"repeats", repeats}}},
                    {"iterations", r.iterations},
                    {"residual", r.residual},
                    {"converged", r.converged},
                    {"levels", proj.multigrid_levels()},
                    {"bytes_moved", bytes},
                    {"achieved_gbs", gbs},
                    {"fraction_of_triad", gbs / out["triad_gbs"].get<double>()}});
   }
  }
  out["sizes"] = rows;
  return out;
}

}  // namespace bubbles
