#pragma once
/// `bubbles bench render` (issue 5): BVH build time and rays per second of the CSG scene
/// at several bubble counts, one full frame (1280x720, 64 spp, water with 100 k bubbles),
/// and the voxel baseline: bubbles rasterised into a level set with OpenVDB
/// (ParticlesToLevelSet), subtracted from the water with csgDifference and traced with
/// LevelSetRayIntersector, timed and its depth error against the analytic CSG measured at
/// two voxel sizes.
#include <cstdint>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

namespace bubbles::render {

struct RenderBenchOptions {
  std::vector<int64_t> bubble_counts{1000, 100000, 1000000};
  int width = 1280, height = 720;   ///< full frame
  int spp = 64;                     ///< full frame
  int64_t frame_bubbles = 100000;   ///< bubbles in the full frame
  bool full_frame = true;           ///< false: skip the full frame (quick runs, tests)
  bool voxel_baseline = true;
  int repeats = 1;
  // Added by the render-bench helper (sizes of the measurements; defaults are the runs).
  int cells = 128;                  ///< level-set cells across the pool (dx = 1 m / cells), bench_scene.h
  int probe_width = 640, probe_height = 360;  ///< primary-ray images: intersect rays/s and depth error
  int pt_width = 160, pt_height = 90;         ///< path-tracing throughput per bubble count
  int pt_spp = 4;
  int64_t voxel_bubbles = 100000;   ///< bubbles in the voxel-baseline scene
  std::vector<double> voxel_sizes_dx{0.5, 0.25};  ///< voxel-baseline voxel sizes, in units of dx
  double voxel_rmin_voxels = 1.5;   ///< ParticlesToLevelSet minimum radius (voxels); 1.5 = OpenVDB's default
};

/// Runs the benchmark; prints a human table to stdout unless `quiet`, returns the numbers
/// as JSON (one object; field names stable). The scene is bench_scene.h's (a pool of
/// `cells` cells across, bubbles of 0.3-0.8 dx); seconds are wall time, all threads:
///   machine {cpu_model, threads}, settings {cells, dx_m, radius_dx, repeats, probe, path, scene},
///   counts [{bubbles, bricks, build_seconds (median of EmbreeCsgScene::stats().build_seconds),
///            construct_seconds (median constructor wall time), update_bubbles_seconds (median),
///            primary_under / primary_above {rays, seconds, rays_per_second} (intersect() on
///            probe_width x probe_height pixel-centre rays from the in-water / above camera),
///            path {rays, seconds, rays_per_second, size, rays_per_sample} (render_image)}],
///   full_frame (null unless full_frame) {width, height, spp, bubbles, seconds, rays,
///            rays_per_second, camera_samples, rays_per_sample, build_seconds, target_seconds,
///            cpu_seconds (process CPU time of the render, all threads)},
///   voxel_baseline (null unless voxel_baseline) {bubbles, rays, reference,
///            embree {build_seconds, trace_seconds, total_seconds, depth_rel_error},
///            voxel [{voxel_size_dx, voxel_size_m, rmin_voxels, dropped_below_rmin, dropped_fraction,
///                    openvdb_min_count, water_seconds, rasterize_seconds, csg_seconds,
///                    trace_seconds, total_seconds (rasterise + csg + trace), active_voxels,
///                    memory_mib, depth_rel_error}]};
///   depth_rel_error = {compared, hit_mismatch, hit_mismatch_fraction, p50, p99, p999, max}
///   against AnalyticCsg::first_hit on the in-water camera's rays (voxel_baseline.h).
nlohmann::json run_render_bench(const RenderBenchOptions& options, bool quiet);

}  // namespace bubbles::render
