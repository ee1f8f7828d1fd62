// render-csg: the fields exist, the CSG depth/mask targets hold with the default tricubic
// level set at res 128 (and the trilinear one at res 256), and the depth error below that
// is the level set's own interpolation error (second order in dx for trilinear, third for
// tricubic), not the tracer's.
#include "render/validation/render_cases.h"

#include <gtest/gtest.h>

#include <string>

namespace bubbles::render {
namespace {

nlohmann::json run(int res, int w, int h, const std::string& interp = "") {
  ValidateOptions o;
  o.values = {{"res", std::to_string(res)}, {"width", std::to_string(w)}, {"height", std::to_string(h)}};
  if (!interp.empty()) o.values["interp"] = interp;
  return run_render_csg(o);
}

void expect_targets(const nlohmann::json& j) {
  for (const char* key : {"depth_rel_error_p999", "depth_rel_error_max", "mask_mismatch_fraction",
                          "mask_mismatch_off_silhouette", "pixels", "primary_rays_per_second", "seconds"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["pixels"].get<int64_t>(), 320 * 180);
  // Targets of issue 5: depth within 1e-4 relative on 99.9 % of pixels; mask mismatches
  // only at silhouettes, at most 0.1 % of pixels.
  EXPECT_LE(j["depth_rel_error_p999"].get<double>(), 1e-4);
  EXPECT_LE(j["mask_mismatch_fraction"].get<double>(), 1e-3);
  EXPECT_EQ(j["mask_mismatch_off_silhouette"].get<double>(), 0.0);
  EXPECT_TRUE(j["pass"].get<bool>());
  // The image sees both kinds of CSG surface.
  EXPECT_GT(j["pixels_water_surface"].get<int64_t>(), 5000);
  EXPECT_GT(j["pixels_bubble_wall"].get<int64_t>(), 500);
}

TEST(RenderCsgCase, DepthAndMaskMatchAnalyticCsgAtRes128WithTheDefaultTricubic) {
  const nlohmann::json j = run(128, 320, 180);
  EXPECT_EQ(j["interp"].get<std::string>(), "tricubic");
  expect_targets(j);
}

TEST(RenderCsgCase, DepthAndMaskMatchAnalyticCsgAtRes256WithTrilinear) {
  const nlohmann::json j = run(256, 320, 180, "trilinear");
  EXPECT_EQ(j["interp"].get<std::string>(), "trilinear");
  expect_targets(j);
}

TEST(RenderCsgCase, TrilinearDepthErrorIsSecondOrderInGridSpacing) {
  // The root search is exact for the trilinear field, so the remaining error is the
  // field's interpolation error of the sampled sdf, O(dx^2): halving dx divides the
  // median error by ~4 (asserted > 3, allowing the pixel sampling's noise).
  const double e64 = run(64, 320, 180, "trilinear")["depth_rel_error_p50_hit"].get<double>();
  const double e128 = run(128, 320, 180, "trilinear")["depth_rel_error_p50_hit"].get<double>();
  EXPECT_GT(e64 / e128, 3.0) << e64 << " " << e128;
  EXPECT_LT(e64 / e128, 5.5) << e64 << " " << e128;
}

TEST(RenderCsgCase, TricubicDepthErrorIsThirdOrderInGridSpacing) {
  // Catmull-Rom reproduces quadratics, so its error on the sdf is O(dx^3): halving dx
  // divides the median error by ~8. Res 32 -> 64 (measured 8.4); at res 128 the median
  // (~7e-8) reaches the float depth's rounding (6e-8) and the ratio flattens.
  const double e32 = run(32, 320, 180, "tricubic")["depth_rel_error_p50_hit"].get<double>();
  const double e64 = run(64, 320, 180, "tricubic")["depth_rel_error_p50_hit"].get<double>();
  EXPECT_GT(e32 / e64, 6.0) << e32 << " " << e64;
  EXPECT_LT(e32 / e64, 11.0) << e32 << " " << e64;
}

TEST(RenderCsgCase, IsRegistered) {
  ASSERT_EQ(render_validation_cases().size(), 1u);
  EXPECT_EQ(render_validation_cases()[0].name, "render-csg");
}

}  // namespace
}  // namespace bubbles::render
