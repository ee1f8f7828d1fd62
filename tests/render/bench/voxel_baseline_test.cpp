// The voxel baseline of `bubbles bench render`: its depth error against the exact CSG
// shrinks with the voxel size, the rasteriser's dropped bubbles are counted (and really
// absent), and depth_error's statistics match a hand count.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include "render/analytic/analytic_csg.h"
#include "render/bench/bench_scene.h"
#include "render/bench/voxel_baseline.h"

namespace bubbles::render {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

std::vector<double> exact_depth(const BenchScene& s, const std::vector<Ray>& rays) {
  const AnalyticCsg csg(s.water, s.frame.bubbles);
  std::vector<double> t(rays.size());
  for (size_t n = 0; n < rays.size(); ++n) {
    const AnalyticHit h = csg.first_hit(rays[n]);
    t[n] = h.kind == HitKind::None ? double(kInf) : h.t;
  }
  return t;
}

TEST(VoxelBaseline, DepthErrorShrinksAtFinerVoxelSize) {
  // Bubbles of 2-3 dx, so that every one survives the 1.5-voxel cut-off at both voxel
  // sizes (dx and dx/2) and the comparison measures discretisation error only.
  BenchSceneOptions so;
  so.cells = 32;
  so.bubbles = 60;
  so.radius_min_dx = 2.0f;
  so.radius_max_dx = 3.0f;
  BenchScene s = make_bench_scene(so);
  s.under.width = 64;
  s.under.height = 36;
  const std::vector<Ray> rays = bench_camera_rays(s, s.under);
  const std::vector<double> ref = exact_depth(s, rays);
  DepthError err[2];
  for (int v = 0; v < 2; ++v) {
    VoxelBaselineOptions o;
    o.voxel_size = s.dx / float(1 << v);
    const VoxelBaselineResult r = run_voxel_baseline(s.water, s.box_min, s.box_max, s.frame.bubbles, rays, o);
    EXPECT_EQ(r.dropped_below_rmin, 0);
    err[v] = depth_error(r.depth, ref);
    ASSERT_GT(err[v].compared, int64_t(rays.size()) / 2);
  }
  // Linear search on a trilinearly interpolated, voxel-sampled SDF: the depth error is
  // a fraction of a voxel, so it must drop when the voxel halves (the two p99s differ by
  // far more than any rounding: errors are ~1e-3 relative at dx).
  EXPECT_LT(err[1].p99, err[0].p99);
  EXPECT_LE(err[1].hit_mismatch, err[0].hit_mismatch);
  EXPECT_LT(err[0].p50, 0.05);
}

TEST(VoxelBaseline, CountsAndDropsBubblesBelowMinimumRadius) {
  // Water below y = 0.6 in the unit box; bubbles on separate z rows at y = 0.3, x = 0.5:
  // six of radius 1 voxel (< 1.5, dropped), four of radius 3 voxels (kept).
  AnalyticWater water;
  water.has_plane = true;
  water.below_y = 0.6f;
  const float vs = 0.01f;
  std::vector<float> bubbles;
  std::vector<Ray> rays;
  std::vector<float> radius;
  for (int n = 0; n < 10; ++n) {
    const float r = n < 6 ? 1.0f * vs : 3.0f * vs;
    const float z = 0.1f + 0.08f * float(n);
    bubbles.insert(bubbles.end(), {0.5f, 0.3f, z, r});
    Ray ray;
    ray.o = {0.05f, 0.3f, z};
    ray.d = {1, 0, 0};
    rays.push_back(ray);
    radius.push_back(r);
  }
  VoxelBaselineOptions o;
  o.voxel_size = vs;
  const VoxelBaselineResult r = run_voxel_baseline(water, Vec3f(0.0f), Vec3f(1.0f, 0.75f, 1.0f), bubbles, rays, o);
  EXPECT_EQ(r.bubbles, 10);
  EXPECT_EQ(r.dropped_below_rmin, 6);
  for (size_t n = 0; n < rays.size(); ++n) {
    if (n < 6) {
      // Dropped: the ray runs through water to the box's end without a surface.
      EXPECT_FALSE(std::isfinite(r.depth[n])) << "ray " << n << " depth " << r.depth[n];
    } else {
      // Kept: entry at x = 0.5 - r. The rasterised SDF is exact at voxel centres;
      // trilinear interpolation plus the linear root search err by far less than half a
      // voxel on a 3-voxel sphere's pole.
      EXPECT_NEAR(r.depth[n], 0.45f - radius[n], 0.5f * vs) << "ray " << n;
    }
  }
}

TEST(DepthError, MatchesHandCountedPercentiles) {
  // 1000 rays: 998 with relative error k * 1e-6 (k = 1..998), one hit/miss mismatch
  // (error 1), one where both miss (not compared) -> 999 compared.
  std::vector<float> depth;
  std::vector<double> ref;
  for (int k = 1; k <= 998; ++k) {
    ref.push_back(1.0);
    depth.push_back(float(1.0 + k * 1e-6));
  }
  ref.push_back(2.0);
  depth.push_back(kInf);
  ref.push_back(double(kInf));
  depth.push_back(kInf);
  const DepthError e = depth_error(depth, ref);
  EXPECT_EQ(e.compared, 999);
  EXPECT_EQ(e.hit_mismatch, 1);
  EXPECT_DOUBLE_EQ(e.hit_mismatch_fraction, 1.0 / 999.0);
  // Nearest rank: p50 = 500th smallest (500e-6), p99 = 990th (990e-6), p99.9 = 999th (1).
  // float depths carry ~6e-8 absolute rounding at 1.0.
  EXPECT_NEAR(e.p50, 500e-6, 1e-7);
  EXPECT_NEAR(e.p99, 990e-6, 1e-7);
  EXPECT_DOUBLE_EQ(e.p999, 1.0);
  EXPECT_DOUBLE_EQ(e.max, 1.0);
}

}  // namespace
}  // namespace bubbles::render
