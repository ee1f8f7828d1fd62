#pragma once
/// The voxel baseline of `bubbles bench render` (issue 5, "Performance"): what the
/// on-the-fly CSG of EmbreeCsgScene replaces. The bubbles are rasterised into a narrow-band
/// level set with openvdb::tools::ParticlesToLevelSet, the water is sampled into a level
/// set at the same voxel size, the bubbles are subtracted with openvdb::tools::csgDifference
/// and primary rays are traced with openvdb::tools::LevelSetRayIntersector (linear search).
/// OpenVDB's headers stay in voxel_baseline.cpp (STYLE 19).
///
/// ParticlesToLevelSet ignores particles whose radius is below its minimum radius
/// (rmin_voxels, 1.5 voxels by default: "the Nyquist grid sampling frequency"); those
/// bubbles are absent from the voxel scene and counted in dropped_below_rmin.
#include <cstdint>
#include <vector>
#include "render/analytic/analytic_csg.h"
#include "render/geometry/scene_geometry.h"

namespace bubbles::render {

/// Knobs of one voxel-baseline run.
struct VoxelBaselineOptions {
  float voxel_size = 0.0f;          ///< m (world voxel edge; voxel centres at integer multiples)
  double rmin_voxels = 1.5;         ///< ParticlesToLevelSet::setRmin (voxels); 1.5 is OpenVDB's default
  float half_width_voxels = 3.0f;   ///< narrow-band half width of both level sets (voxels)
};

/// Timings, sizes and per-ray depths of one voxel-baseline run.
struct VoxelBaselineResult {
  double voxel_size = 0.0;          ///< m
  double rmin_voxels = 0.0;
  int64_t bubbles = 0;              ///< bubbles offered to the rasteriser
  int64_t dropped_below_rmin = 0;   ///< bubbles with radius / voxel_size < rmin_voxels (not rasterised)
  int64_t openvdb_min_count = 0;    ///< ParticlesToLevelSet::getMinCount() as OpenVDB reports it
  double water_seconds = 0.0;       ///< sampling the water's SDF into a VDB level set (not in total)
  double rasterize_seconds = 0.0;   ///< ParticlesToLevelSet::rasterizeSpheres + finalize
  double csg_seconds = 0.0;         ///< csgDifference(water, bubbles)
  double trace_seconds = 0.0;       ///< all rays, all threads
  double total_seconds() const { return rasterize_seconds + csg_seconds + trace_seconds; }
  int64_t active_voxels = 0;        ///< of the water-minus-bubbles grid
  double memory_mib = 0.0;          ///< its tree's memory (MiB)
  std::vector<float> depth;         ///< per ray: distance (m, unit direction) to the first hit; +inf if none
};

/// Runs the baseline: samples `water.sdf` at every voxel of the box [box_min, box_max]
/// (m) within the narrow band and sign-floods it, rasterises `bubbles` (packed x, y, z,
/// r, m) with ParticlesToLevelSet, subtracts them with csgDifference and traces `rays`
/// (unit directions) with LevelSetRayIntersector. Bubbles must lie inside the box.
VoxelBaselineResult run_voxel_baseline(const AnalyticWater& water, const Vec3f& box_min, const Vec3f& box_max,
                                       const std::vector<float>& bubbles, const std::vector<Ray>& rays,
                                       const VoxelBaselineOptions& options);

/// Relative depth error of `depth` against `reference` (same rays; +inf = no hit), over
/// the rays where at least one of the two hits: |t - t_ref| / t_ref when both hit, 1 when
/// only one does (a hit/miss mismatch). Percentiles by nearest rank.
struct DepthError {
  int64_t compared = 0;             ///< rays where at least one hits
  int64_t hit_mismatch = 0;         ///< rays where exactly one hits
  double hit_mismatch_fraction = 0.0;  ///< hit_mismatch / compared
  double p50 = 0.0, p99 = 0.0, p999 = 0.0, max = 0.0;
};
DepthError depth_error(const std::vector<float>& depth, const std::vector<double>& reference);

}  // namespace bubbles::render
