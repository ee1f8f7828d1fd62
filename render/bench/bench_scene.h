#pragma once
/// The test scene of `bubbles bench render` (render_bench.h), one generator for every
/// part of the benchmark: a pool of water (the half-space y < surface_y, sampled as a level
/// set on a grid of `cells` cells across x and z, 3/4 of that in y) with N bubbles of
/// radii uniform in [radius_min_dx, radius_max_dx) dx, centres uniform in the water, and
/// the same water given analytically (AnalyticWater, a plane) for AnalyticCsg.
/// World units: m; the pool's grid spans [0, 1] x [0, 0.75] x [0, 1], the surface is at
/// y = 0.6. Two cameras: `above` looks down at the surface and the bubbles below it (path
/// tracing, the full frame); `under` sits in the water near the +z wall and looks across the
/// bubble cloud towards -z, seeing bubbles and the surface from below (primary-ray
/// throughput and depth error: from above nearly every primary ray stops at the surface).
#include <cstdint>
#include <vector>
#include "render/analytic/analytic_csg.h"
#include "render/scene/render_frame.h"
#include "sim/scene/render_settings.h"

namespace bubbles::render {

/// Knobs of make_bench_scene.
struct BenchSceneOptions {
  int cells = 128;              ///< grid cells across the pool in x and z (dx = 1 m / cells)
  int64_t bubbles = 1000;       ///< bubble count
  float radius_min_dx = 0.3f;   ///< bubble radii uniform in [min, max) * dx (the scene default)
  float radius_max_dx = 0.8f;
  uint64_t seed = 2026;         ///< same seed, same bubbles
};

/// One generated scene.
struct BenchScene {
  RenderFrame frame;            ///< sampled water level set (phi = y - surface_y) + bubbles; no meshes
  AnalyticWater water;          ///< the same water, exact: below the plane y = surface_y
  float dx = 0.0f;              ///< m, level-set cell size
  float surface_y = 0.6f;       ///< m
  Vec3f box_min{}, box_max{};   ///< m, the outermost cell centres of the level set (where it is
                                ///< defined under trilinear interpolation); bubbles lie inside
  CameraSettings above;         ///< from the air, looking down at the pool
  CameraSettings under;         ///< in the water, looking across the bubbles (no bubble holds its eye)
};

/// Builds the scene: bubble centres uniform in [2 dx, 1 - 2 dx] x [2 dx, surface_y] x
/// [2 dx, 1 - 2 dx] (those within a radius of the surface open it), radii uniform in
/// [radius_min_dx, radius_max_dx) dx, from `seed` (Pcg32); a bubble whose sphere comes
/// within 2 dx of the under camera's eye is redrawn. Camera sizes are left at 640x360
/// (callers set width/height).
BenchScene make_bench_scene(const BenchSceneOptions& options);

/// One primary ray per pixel centre of camera `c` (row-major from the top row), each
/// ending 0.01 dx before it leaves the scene's box (tfar, m; tfar = 0 for a ray that
/// misses the box): the sampled level set stops at the box (where a geometry may close the
/// water) while AnalyticWater's plane does not, so depths compare only inside it.
std::vector<Ray> bench_camera_rays(const BenchScene& scene, const CameraSettings& c);

}  // namespace bubbles::render
