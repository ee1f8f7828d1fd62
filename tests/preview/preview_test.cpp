// The preview rasteriser against the path tracer's camera (render/camera.h): silhouettes
// of a water sphere and of bubbles match what primary rays hit, and drawing is deterministic.
#include <cmath>
#include <gtest/gtest.h>
#include "render/camera.h"
#include "render/preview/headless_gl.h"
#include "render/preview/preview_camera.h"
#include "render/preview/preview_renderer.h"
#include "render/preview/water_mesher.h"

namespace bubbles::render {
namespace {

// An off-centre view with a non-square image, so a swapped axis, a wrong aspect or an
// unflipped row order would all move the silhouette.
CameraSettings test_camera() {
  CameraSettings c;
  c.eye = {0.05f, 0.12f, 0.45f};
  c.target = {0.01f, -0.01f, 0.0f};
  c.up = {0.0f, 1.0f, 0.0f};
  c.fov_y_deg = 40.0f;
  c.width = 200;
  c.height = 130;
  return c;
}

// A 40^3 grid (dx = 5 mm) holding the exact signed distance to a sphere.
RenderFrame water_sphere_frame(const Vec3f& center, float radius) {
  RenderFrame f;
  f.water.grid.res = {40, 40, 40};
  f.water.grid.dx = 0.005f;
  f.water.grid.origin = {-0.1f, -0.1f, -0.1f};
  f.water.phi.resize(f.water.grid.res);
  for (int k = 0; k < 40; ++k)
    for (int j = 0; j < 40; ++j)
      for (int i = 0; i < 40; ++i) f.water.phi(i, j, k) = length(f.water.grid.cell_center(i, j, k) - center) - radius;
  return f;
}

// Ray-sphere test for a unit-direction ray (t > 0).
bool ray_hits_sphere(const Ray& r, const Vec3f& c, float radius) {
  const Vec3f oc = r.o - c;
  const float b = dot(oc, r.d), cc = dot(oc, oc) - radius * radius;
  const float disc = b * b - cc;
  return disc >= 0.0f && -b + std::sqrt(disc) > 0.0f;
}

// Pixels that differ from the empty frame's (the background), row 0 at the top.
std::vector<bool> covered(const PreviewImage& img, const PreviewImage& empty) {
  std::vector<bool> m(std::size_t(img.width) * std::size_t(img.height));
  for (std::size_t i = 0; i < m.size(); ++i)
    m[i] = img.rgb[3 * i] != empty.rgb[3 * i] || img.rgb[3 * i + 1] != empty.rgb[3 * i + 1] ||
           img.rgb[3 * i + 2] != empty.rgb[3 * i + 2];
  return m;
}

// Intersection over union of `mask` and the pixels whose primary ray (through the pixel
// centre) hits any of the spheres.
double iou_with_rays(const std::vector<bool>& mask, const CameraSettings& c, const std::vector<Vec3f>& centers,
                     const std::vector<float>& radii) {
  std::size_t both = 0, either = 0;
  for (int py = 0; py < c.height; ++py)
    for (int px = 0; px < c.width; ++px) {
      const Ray r = camera_ray(c, float(px) + 0.5f, float(py) + 0.5f);
      bool hit = false;
      for (std::size_t s = 0; s < centers.size(); ++s) hit = hit || ray_hits_sphere(r, centers[s], radii[s]);
      const bool drawn = mask[std::size_t(py) * std::size_t(c.width) + std::size_t(px)];
      both += (hit && drawn) ? 1 : 0;
      either += (hit || drawn) ? 1 : 0;
    }
  return either ? double(both) / double(either) : 1.0;
}

TEST(PreviewCamera, ProjectsPointsOntoTheFilmPointWhoseRayPassesThroughThem) {
  const CameraSettings c = test_camera();
  for (float fx : {0.0f, 13.5f, 100.0f, 199.0f})
    for (float fy : {0.0f, 64.25f, 129.0f}) {
      const Ray r = camera_ray(c, fx, fy);
      const Vec3f p = r.o + r.d * 0.37f;
      const Vec3f q = project_to_film(c, p);
      // float rounding of a handful of products at |p| ~ 0.5 m: far below 1e-3 pixel.
      EXPECT_NEAR(q.x, fx, 1e-3f) << fy;
      EXPECT_NEAR(q.y, fy, 1e-3f) << fx;
      EXPECT_GT(q.z, 0.0f);
    }
}

TEST(PreviewCamera, ClipSpaceMatchesTheFilmPointOfProjectToFilm) {
  const CameraSettings c = test_camera();
  const Mat4 m = projection_matrix(c, 0.1f, 2.0f) * view_matrix(c);
  for (const Vec3f& p : {Vec3f(0.0f, 0.0f, 0.0f), Vec3f(0.07f, -0.05f, 0.02f), Vec3f(-0.08f, 0.04f, -0.1f)}) {
    float clip[4];
    for (int r = 0; r < 4; ++r) clip[r] = m(r, 0) * p.x + m(r, 1) * p.y + m(r, 2) * p.z + m(r, 3);
    // GL's viewport transform, y counted from the top (rows are flipped on readback).
    const float wx = 0.5f * float(c.width) * (clip[0] / clip[3] + 1.0f);
    const float wy = float(c.height) - 0.5f * float(c.height) * (clip[1] / clip[3] + 1.0f);
    const Vec3f q = project_to_film(c, p);
    EXPECT_NEAR(wx, q.x, 1e-3f);
    EXPECT_NEAR(wy, q.y, 1e-3f);
    EXPECT_GT(clip[2] / clip[3], -1.0f);  // inside the depth range
    EXPECT_LT(clip[2] / clip[3], 1.0f);
  }
}

TEST(PreviewRenderer, WaterSphereSilhouetteMatchesThePathTracerPrimaryRays) {
  const CameraSettings c = test_camera();
  const Vec3f center{0.01f, -0.005f, 0.005f};
  const float radius = 0.06f;
  const RenderFrame frame = water_sphere_frame(center, radius);
  const WaterMesh water = mesh_water(frame.water);
  ASSERT_GT(water.triangle_count(), 1000u);
  std::unique_ptr<HeadlessGl> gl = make_headless_gl();
  PreviewRenderer renderer(*gl);
  const PreviewLook look;
  const PreviewImage empty = renderer.draw(RenderFrame{}, WaterMesh{}, c, look);
  const PreviewImage img = renderer.draw(frame, water, c, look);
  ASSERT_EQ(img.width, c.width);
  ASSERT_EQ(img.height, c.height);
  // The sphere is ~24 px in radius (~1800 px, ~150 edge pixels). Rasterisation samples
  // pixel centres like the rays, so only pixels the faceted mesh (chord error well under
  // dx/10 = 0.5 mm = 0.2 px) puts on the other side of the edge disagree: a few percent
  // of the edge pixels at most; 0.97 leaves room for every edge pixel to be half wrong.
  const double iou = iou_with_rays(covered(img, empty), c, {center}, {radius});
  RecordProperty("iou", std::to_string(iou));
  EXPECT_GE(iou, 0.97);
}

TEST(PreviewRenderer, BubblesCoverTheirProjectedCentresAndSilhouettes) {
  const CameraSettings c = test_camera();
  RenderFrame frame;
  // 21 - 26 px in radius at ~0.45 m: drawn as 1280-triangle spheres.
  const std::vector<Vec3f> centers = {{-0.1f, 0.03f, 0.0f}, {0.02f, -0.07f, 0.05f}, {0.11f, 0.06f, -0.05f}};
  const std::vector<float> radii = {0.055f, 0.05f, 0.06f};
  for (std::size_t b = 0; b < centers.size(); ++b) frame.add_bubble(centers[b], radii[b]);
  std::unique_ptr<HeadlessGl> gl = make_headless_gl();
  PreviewRenderer renderer(*gl);
  const PreviewLook look;
  const PreviewImage empty = renderer.draw(RenderFrame{}, WaterMesh{}, c, look);
  BubbleLodCounts lod;
  const PreviewImage img = renderer.draw(frame, WaterMesh{}, c, look, &lod);
  EXPECT_EQ(lod.large, 3u);
  const std::vector<bool> mask = covered(img, empty);
  for (std::size_t b = 0; b < centers.size(); ++b) {
    // The pixel whose primary ray passes closest to the centre (brute force over the film).
    int best_x = 0, best_y = 0;
    float best = 1e30f;
    for (int py = 0; py < c.height; ++py)
      for (int px = 0; px < c.width; ++px) {
        const Ray r = camera_ray(c, float(px) + 0.5f, float(py) + 0.5f);
        const Vec3f oc = centers[b] - r.o;
        const float miss = length(oc - r.d * dot(oc, r.d));
        if (miss < best) best = miss, best_x = px, best_y = py;
      }
    EXPECT_TRUE(mask[std::size_t(best_y) * std::size_t(c.width) + std::size_t(best_x)])
        << "bubble " << b << " at pixel " << best_x << "," << best_y;
  }
  // Silhouettes: a 1280-triangle icosphere lies inside the sphere by at most ~0.3 % of its
  // radius (< 0.1 px here), so only edge pixels can disagree, and few of them (~1 %).
  const double iou = iou_with_rays(mask, c, centers, radii);
  RecordProperty("iou", std::to_string(iou));
  EXPECT_GE(iou, 0.97);
}

TEST(PreviewRenderer, SameFrameGivesIdenticalPixels) {
  const CameraSettings c = test_camera();
  RenderFrame frame = water_sphere_frame({0.0f, 0.0f, 0.0f}, 0.05f);
  for (int b = 0; b < 2000; ++b)  // many small bubbles (octahedra and 80-triangle spheres)
    frame.add_bubble({-0.09f + 0.18f * float(b % 41) / 40.0f, -0.08f + 0.16f * float((b / 41) % 49) / 48.0f,
                      0.03f * std::sin(float(b))},
                     0.001f + 0.003f * float(b % 7) / 6.0f);
  Mesh floor;
  floor.name = "floor";
  floor.vertices = {{-0.2f, -0.1f, -0.2f}, {0.2f, -0.1f, -0.2f}, {0.2f, -0.1f, 0.2f}, {-0.2f, -0.1f, 0.2f}};
  floor.triangles = {{0, 2, 1}, {0, 3, 2}};
  floor.checker = true;
  frame.meshes.push_back(floor);
  const WaterMesh a = mesh_water(frame.water), b = mesh_water(frame.water);
  ASSERT_EQ(a.indices, b.indices);
  std::unique_ptr<HeadlessGl> gl1 = make_headless_gl(), gl2 = make_headless_gl();
  PreviewRenderer r1(*gl1), r2(*gl2);
  const PreviewImage i1 = r1.draw(frame, a, c, PreviewLook{});
  const PreviewImage i2 = r2.draw(frame, b, c, PreviewLook{});
  EXPECT_TRUE(i1.rgb == i2.rgb);
}

}  // namespace
}  // namespace bubbles::render
