// `bubbles bench render` on a tiny configuration: every reported field is present and
// consistent with what was asked, the dropped-bubble count matches a brute-force count
// over the generated scene, and Embree's depths agree with the exact CSG.
#include <gtest/gtest.h>

#include "render/bench/bench_scene.h"
#include "render/bench/render_bench.h"

namespace bubbles::render {
namespace {

RenderBenchOptions tiny_options() {
  RenderBenchOptions o;
  o.bubble_counts = {50, 400};
  o.cells = 32;
  o.probe_width = 32;
  o.probe_height = 18;
  o.pt_width = 16;
  o.pt_height = 9;
  o.pt_spp = 1;
  o.full_frame = false;
  o.voxel_bubbles = 300;
  o.voxel_sizes_dx = {0.5, 0.25};
  return o;
}

TEST(RenderBench, TinyRunReportsEveryField) {
  const RenderBenchOptions o = tiny_options();
  const nlohmann::json j = run_render_bench(o, /*quiet=*/true);
  ASSERT_TRUE(j["machine"]["cpu_model"].is_string());
  EXPECT_GE(j["machine"]["threads"].get<int>(), 1);
  ASSERT_EQ(j["counts"].size(), o.bubble_counts.size());
  for (size_t n = 0; n < o.bubble_counts.size(); ++n) {
    const nlohmann::json& r = j["counts"][n];
    EXPECT_EQ(r["bubbles"].get<int64_t>(), o.bubble_counts[n]);
    EXPECT_GT(r["bricks"].get<int64_t>(), 0);
    EXPECT_GE(r["build_seconds"].get<double>(), 0.0);
    EXPECT_GE(r["construct_seconds"].get<double>(), r["build_seconds"].get<double>());
    EXPECT_GE(r["update_bubbles_seconds"].get<double>(), 0.0);
    for (const char* k : {"primary_under", "primary_above"}) {
      EXPECT_EQ(r[k]["rays"].get<int64_t>(), int64_t(o.probe_width) * o.probe_height) << k;
      EXPECT_GT(r[k]["rays_per_second"].get<double>(), 0.0) << k;
    }
    // At least one camera ray per sample.
    EXPECT_GE(r["path"]["rays"].get<int64_t>(), int64_t(o.pt_width) * o.pt_height * o.pt_spp);
    EXPECT_GT(r["path"]["rays_per_second"].get<double>(), 0.0);
  }
  EXPECT_TRUE(j["full_frame"].is_null());

  const nlohmann::json& v = j["voxel_baseline"];
  ASSERT_TRUE(v.is_object());
  EXPECT_EQ(v["rays"].get<int64_t>(), int64_t(o.probe_width) * o.probe_height);
  ASSERT_EQ(v["voxel"].size(), o.voxel_sizes_dx.size());
  // Brute-force oracle of the dropped count: the same scene, radius < 1.5 voxels.
  BenchSceneOptions so;
  so.cells = o.cells;
  so.bubbles = o.voxel_bubbles;
  const BenchScene s = make_bench_scene(so);
  for (size_t n = 0; n < o.voxel_sizes_dx.size(); ++n) {
    const nlohmann::json& r = v["voxel"][n];
    const double vs = o.voxel_sizes_dx[n] * s.dx;
    int64_t small = 0;
    for (size_t b = 0; b < s.frame.bubble_count(); ++b) small += double(s.frame.bubbles[4 * b + 3]) / vs < 1.5 ? 1 : 0;
    EXPECT_EQ(r["dropped_below_rmin"].get<int64_t>(), small) << "voxel " << o.voxel_sizes_dx[n] << " dx";
    for (const char* k : {"rasterize_seconds", "csg_seconds", "trace_seconds", "total_seconds", "memory_mib"})
      EXPECT_GE(r[k].get<double>(), 0.0) << k;
    for (const char* k : {"p50", "p99", "p999", "hit_mismatch_fraction"}) EXPECT_TRUE(r["depth_rel_error"][k].is_number()) << k;
  }
  // Radii 0.3-0.8 dx: at dx/2 (0.6-1.6 voxels) most fall under 1.5 voxels, at dx/4 few.
  EXPECT_GT(v["voxel"][0]["dropped_below_rmin"].get<int64_t>(), v["voxel"][1]["dropped_below_rmin"].get<int64_t>());
  // The on-the-fly CSG on the same rays: the water is a plane (exact under trilinear
  // interpolation) and the spheres are exact, so its median relative depth error is at
  // float rounding (1e-6), far below the voxel baseline's.
  EXPECT_LT(v["embree"]["depth_rel_error"]["p50"].get<double>(), 1e-4);
}

}  // namespace
}  // namespace bubbles::render
