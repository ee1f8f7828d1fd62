// `bubbles bench render` (see render_bench.h): CSG scene build and ray throughput per
// bubble count, one full frame, and the OpenVDB voxel baseline, on the scene of
// bench_scene.h.
#include "render/bench/render_bench.h"

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <memory>
#include <string>
#include "render/analytic/analytic_csg.h"
#include "render/bench/bench_scene.h"
#include "render/bench/voxel_baseline.h"
#include "render/camera.h"
#include "render/geometry/embree_csg_scene.h"
#include "render/integrator/path_tracer.h"
#include "sim/bench/projection_bench.h"
#include "sim/core/timer.h"

namespace bubbles::render {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// First-hit distances of `rays` through geometry.intersect, all threads; +inf for none.
std::vector<float> trace(const SceneGeometry& geometry, const std::vector<Ray>& rays, double* seconds) {
  std::vector<float> t(rays.size(), kInf);
  Stopwatch w;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, rays.size(), 256), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t n = r.begin(); n != r.end(); ++n) {
      const Hit h = geometry.intersect(rays[n]);
      if (h.kind != HitKind::None) t[n] = h.t;
    }
  });
  *seconds = w.seconds();
  return t;
}

nlohmann::json ray_rate(int64_t rays, double seconds) {
  return {{"rays", rays}, {"seconds", seconds}, {"rays_per_second", seconds > 0 ? double(rays) / seconds : 0.0}};
}

nlohmann::json error_json(const DepthError& e) {
  return {{"compared", e.compared},   {"hit_mismatch", e.hit_mismatch}, {"hit_mismatch_fraction", e.hit_mismatch_fraction},
          {"p50", e.p50},             {"p99", e.p99},                   {"p999", e.p999},
          {"max", e.max}};
}

// Path-traced frame of `scene` seen from its above camera at w x h x spp.
RenderStats path_trace(const BenchScene& s, const SceneGeometry& g, int w, int h, int spp) {
  RenderSettings st;
  st.camera = s.above;
  st.camera.width = w;
  st.camera.height = h;
  st.spp = spp;
  const Environment env(st.environment);
  RenderStats stats;
  render_image(g, s.frame, st, env, &stats);
  return stats;
}

void print_table(const nlohmann::json& j) {
  std::printf("machine: %s, %d threads\n", j["machine"]["cpu_model"].get<std::string>().c_str(),
              j["machine"]["threads"].get<int>());
  const nlohmann::json& st = j["settings"];
  std::printf("scene: pool %d cells across (dx %.4g m), bubble radii %.2f-%.2f dx, repeats %d\n", st["cells"].get<int>(),
              st["dx_m"].get<double>(), st["radius_dx"][0].get<double>(), st["radius_dx"][1].get<double>(),
              st["repeats"].get<int>());
  if (!j["counts"].empty())
    std::printf("\n%-9s %7s %9s %10s %10s %12s %12s %12s\n", "bubbles", "bricks", "build s", "scene s", "update s",
                "under Mray/s", "above Mray/s", "path Mray/s");
  for (const nlohmann::json& r : j["counts"])
    std::printf("%-9lld %7lld %9.4f %10.4f %10.4f %12.3f %12.3f %12.3f\n", r["bubbles"].get<long long>(),
                r["bricks"].get<long long>(), r["build_seconds"].get<double>(), r["construct_seconds"].get<double>(),
                r["update_bubbles_seconds"].get<double>(), 1e-6 * r["primary_under"]["rays_per_second"].get<double>(),
                1e-6 * r["primary_above"]["rays_per_second"].get<double>(),
                1e-6 * r["path"]["rays_per_second"].get<double>());
  if (j["full_frame"].is_object()) {
    const nlohmann::json& f = j["full_frame"];
    std::printf("\nfull frame: %dx%d, %d spp, %lld bubbles: %.1f s (target %.0f s; build %.3f s), %.3f Mray/s, "
                "%lld rays, %.2f rays/sample, %.1f CPU s\n",
                f["width"].get<int>(), f["height"].get<int>(), f["spp"].get<int>(), f["bubbles"].get<long long>(),
                f["seconds"].get<double>(), f["target_seconds"].get<double>(), f["build_seconds"].get<double>(),
                1e-6 * f["rays_per_second"].get<double>(), f["rays"].get<long long>(), f["rays_per_sample"].get<double>(),
                f["cpu_seconds"].get<double>());
  }
  if (j["voxel_baseline"].is_object()) {
    const nlohmann::json& v = j["voxel_baseline"];
    std::printf("\nvoxel baseline: %lld bubbles, %lld primary rays (under camera), depth error vs AnalyticCsg\n",
                v["bubbles"].get<long long>(), v["rays"].get<long long>());
    std::printf("%-22s %8s %8s %8s %8s %9s %9s %9s %9s %8s %9s\n", "method", "dropped", "build s", "csg s", "trace s",
                "total s", "p50", "p99", "p99.9", "miss %", "MiB");
    const nlohmann::json& e = v["embree"];
    std::printf("%-22s %8d %8.3f %8s %8.3f %9.3f %9.2e %9.2e %9.2e %8.3f %9s\n", "embree csg", 0,
                e["build_seconds"].get<double>(), "-", e["trace_seconds"].get<double>(), e["total_seconds"].get<double>(),
                e["depth_rel_error"]["p50"].get<double>(), e["depth_rel_error"]["p99"].get<double>(),
                e["depth_rel_error"]["p999"].get<double>(),
                100.0 * e["depth_rel_error"]["hit_mismatch_fraction"].get<double>(), "-");
    for (const nlohmann::json& r : v["voxel"]) {
      char name[64];
      std::snprintf(name, sizeof name, "vdb dx/%g (rmin %.1f)", 1.0 / r["voxel_size_dx"].get<double>(),
                    r["rmin_voxels"].get<double>());
      std::printf("%-22s %8lld %8.3f %8.3f %8.3f %9.3f %9.2e %9.2e %9.2e %8.3f %9.1f\n", name,
                  r["dropped_below_rmin"].get<long long>(), r["rasterize_seconds"].get<double>(),
                  r["csg_seconds"].get<double>(), r["trace_seconds"].get<double>(), r["total_seconds"].get<double>(),
                  r["depth_rel_error"]["p50"].get<double>(), r["depth_rel_error"]["p99"].get<double>(),
                  r["depth_rel_error"]["p999"].get<double>(),
                  100.0 * r["depth_rel_error"]["hit_mismatch_fraction"].get<double>(), r["memory_mib"].get<double>());
    }
    std::printf("(build = BVH build / rasterise; miss %% = rays hit by one of method and reference only; "
                "dropped = bubbles under rmin voxels)\n");
  }
  std::fflush(stdout);
}

}  // namespace

nlohmann::json run_render_bench(const RenderBenchOptions& o, bool quiet) {
  const int repeats = std::max(1, o.repeats);
  BenchSceneOptions so;
  so.cells = o.cells;
  nlohmann::json out;
  out["machine"] = {{"cpu_model", cpu_model_name()}, {"threads", tbb::info::default_concurrency()}};
  out["settings"] = {{"cells", so.cells},
                     {"dx_m", 1.0 / double(std::max(8, so.cells))},
                     {"radius_dx", {so.radius_min_dx, so.radius_max_dx}},
                     {"repeats", repeats},
                     {"probe", {o.probe_width, o.probe_height}},
                     {"path", {o.pt_width, o.pt_height, o.pt_spp}},
                     {"scene", "pool below y = 0.6 m in a 1 x 0.75 x 1 m grid, bubbles uniform in the water; "
                               "primary_under: camera in the water looking across the bubbles; primary_above and "
                               "path: camera above the surface"}};

  // Per bubble count: build, primary rays, path tracing.
  out["counts"] = nlohmann::json::array();
  for (const int64_t count : o.bubble_counts) {
    so.bubbles = count;
    BenchScene s = make_bench_scene(so);
    std::vector<double> build, construct, update;
    std::unique_ptr<EmbreeCsgScene> g;
    for (int r = 0; r < repeats; ++r) {
      g.reset();
      Stopwatch w;
      g = std::make_unique<EmbreeCsgScene>(s.frame);
      construct.push_back(w.seconds());
      build.push_back(g->stats().build_seconds);
    }
    for (int r = 0; r < repeats; ++r) {
      Stopwatch w;
      g->update_bubbles();
      update.push_back(w.seconds());
    }
    nlohmann::json row;
    row["bubbles"] = count;
    row["bricks"] = g->stats().bricks;
    row["build_seconds"] = median(build);
    row["construct_seconds"] = median(construct);
    row["update_bubbles_seconds"] = median(update);
    for (const char* which : {"under", "above"}) {
      CameraSettings c = std::string(which) == "under" ? s.under : s.above;
      c.width = o.probe_width;
      c.height = o.probe_height;
      const std::vector<Ray> rays = bench_camera_rays(s, c);
      double sec = 0.0;
      trace(*g, rays, &sec);
      row[std::string("primary_") + which] = ray_rate(int64_t(rays.size()), sec);
    }
    const RenderStats ps = path_trace(s, *g, o.pt_width, o.pt_height, o.pt_spp);
    row["path"] = ray_rate(ps.rays, ps.seconds);
    row["path"]["size"] = {o.pt_width, o.pt_height, o.pt_spp};
    row["path"]["rays_per_sample"] = double(ps.rays) / double(std::max(1, o.pt_width * o.pt_height * o.pt_spp));
    out["counts"].push_back(row);
  }

  // The full frame.
  out["full_frame"] = nullptr;
  if (o.full_frame) {
    so.bubbles = o.frame_bubbles;
    BenchScene s = make_bench_scene(so);
    Stopwatch w;
    EmbreeCsgScene g(s.frame);
    const double build = w.seconds();
    const std::clock_t cpu0 = std::clock();
    const RenderStats ps = path_trace(s, g, o.width, o.height, o.spp);
    const double cpu = double(std::clock() - cpu0) / double(CLOCKS_PER_SEC);
    nlohmann::json f = ray_rate(ps.rays, ps.seconds);
    // Process CPU time of all threads: the work, whatever else loads the machine.
    f["cpu_seconds"] = cpu;
    f["width"] = o.width;
    f["height"] = o.height;
    f["spp"] = o.spp;
    f["bubbles"] = o.frame_bubbles;
    f["camera_samples"] = int64_t(o.width) * o.height * o.spp;
    f["rays_per_sample"] = double(ps.rays) / double(std::max<int64_t>(1, f["camera_samples"].get<int64_t>()));
    f["build_seconds"] = build;
    f["target_seconds"] = 60.0;
    out["full_frame"] = f;
  }

  // The voxel baseline against the exact CSG, Embree on the same rays beside it.
  out["voxel_baseline"] = nullptr;
  if (o.voxel_baseline) {
    so.bubbles = o.voxel_bubbles;
    BenchScene s = make_bench_scene(so);
    CameraSettings c = s.under;
    c.width = o.probe_width;
    c.height = o.probe_height;
    const std::vector<Ray> rays = bench_camera_rays(s, c);
    const AnalyticCsg exact(s.water, s.frame.bubbles);
    std::vector<double> ref(rays.size());
    tbb::parallel_for(tbb::blocked_range<size_t>(0, rays.size(), 256), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t n = r.begin(); n != r.end(); ++n) {
        const AnalyticHit h = exact.first_hit(rays[n]);
        ref[n] = h.kind == HitKind::None ? double(kInf) : h.t;
      }
    });
    nlohmann::json v;
    v["bubbles"] = o.voxel_bubbles;
    v["rays"] = int64_t(rays.size());
    v["reference"] = "AnalyticCsg::first_hit (exact, double)";
    {
      Stopwatch w;
      EmbreeCsgScene g(s.frame);
      const double build = w.seconds();
      double sec = 0.0;
      const std::vector<float> t = trace(g, rays, &sec);
      v["embree"] = {{"build_seconds", build},
                     {"trace_seconds", sec},
                     {"total_seconds", build + sec},
                     {"depth_rel_error", error_json(depth_error(t, ref))}};
    }
    v["voxel"] = nlohmann::json::array();
    for (const double f : o.voxel_sizes_dx) {
      VoxelBaselineOptions vo;
      vo.voxel_size = float(f * s.dx);
      vo.rmin_voxels = o.voxel_rmin_voxels;
      const VoxelBaselineResult r = run_voxel_baseline(s.water, s.box_min, s.box_max, s.frame.bubbles, rays, vo);
      v["voxel"].push_back({{"voxel_size_dx", f},
                            {"voxel_size_m", r.voxel_size},
                            {"rmin_voxels", r.rmin_voxels},
                            {"dropped_below_rmin", r.dropped_below_rmin},
                            {"dropped_fraction", double(r.dropped_below_rmin) / double(std::max<int64_t>(1, r.bubbles))},
                            {"openvdb_min_count", r.openvdb_min_count},
                            {"water_seconds", r.water_seconds},
                            {"rasterize_seconds", r.rasterize_seconds},
                            {"csg_seconds", r.csg_seconds},
                            {"trace_seconds", r.trace_seconds},
                            {"total_seconds", r.total_seconds()},
                            {"active_voxels", r.active_voxels},
                            {"memory_mib", r.memory_mib},
                            {"depth_rel_error", error_json(depth_error(r.depth, ref))}});
    }
    out["voxel_baseline"] = v;
  }
  if (!quiet) print_table(out);
  return out;
}

}  // namespace bubbles::render
