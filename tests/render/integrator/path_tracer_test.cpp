// render_image / render_aovs / Environment against analytic oracles: the white furnace,
// Beer-Lambert through a slab, irradiance of an area light on a floor (NEE + MIS), the
// equirect HDR lookup, AOVs, and determinism across thread counts.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "render/integrator/path_tracer.h"
#include "sim/core/error.h"
#include "tests/io/test_dir.h"
#include "tests/render/support/analytic_geometry.h"

#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include "stb_image_write.h"

namespace bubbles::render {
namespace {

using testing::AnalyticGeometry;
constexpr double kPi = 3.14159265358979;

/// Mean and standard error of the mean of one channel over the image's pixels (each pixel
/// an independent estimate: its own random stream).
struct PixelStats {
  double mean = 0, se = 0;
};
PixelStats pixel_stats(const Image& img, int c) {
  double s = 0, s2 = 0;
  const double n = double(img.beauty.size());
  for (const Vec3f& v : img.beauty) {
    s += v[c];
    s2 += double(v[c]) * v[c];
  }
  PixelStats p;
  p.mean = s / n;
  p.se = std::sqrt(std::max(0.0, s2 / n - p.mean * p.mean) / n);
  return p;
}

/// Water sphere (centre (0, 0, 0), r 0.5) with isolated, overlapping and surface-crossing
/// bubbles.
AnalyticWater water_ball() {
  AnalyticWater w;
  w.sphere_centers = {{0, 0, 0}};
  w.sphere_radii = {0.5f};
  return w;
}
std::vector<float> some_bubbles() {
  return {0.0f,  0.0f,  0.0f, 0.12f,  // centre
          0.1f,  0.05f, 0.0f, 0.1f,   // overlapping the first
          -0.2f, 0.25f, 0.1f, 0.05f,  // isolated
          0.05f, 0.1f,  0.46f, 0.08f,  // crossing the surface towards the camera (opens it)
          0.3f,  -0.2f, 0.2f, 0.03f};
}

RenderSettings base_settings(int w, int h) {
  RenderSettings s;
  s.camera.eye = {0, 0, 2};
  s.camera.target = {0, 0, 0};
  s.camera.fov_y_deg = 35;
  s.camera.width = w;
  s.camera.height = h;
  s.spp = 4;
  s.seed = 3;
  return s;
}

TEST(PathTracer, WhiteFurnaceMakesWaterWithBubblesInvisible) {
  // Uniform environment L = 1, no absorption: every escaping path carries weight exactly 1
  // (R/T chosen with probability F, radiance scaling n^2 undone on exit, roulette on
  // beta * eta_scale = 1 never kills), so each sample is 1 up to float rounding (~1e-6)
  // unless cut at max_depth: light scattered by a bubble into a whispering-gallery orbit
  // of the sphere (TIR at every bounce) never escapes (seen: 1 of 18 432 samples here).
  // Tolerance: 1e-4 per pixel on all but 0.5 % of pixels and 1e-3 on the image mean (one
  // path in 10^3 cut would exceed it).
  RenderSettings s = base_settings(48, 48);
  s.environment.kind = EnvironmentSettings::Kind::Uniform;
  s.environment.color = {1, 1, 1};
  s.water.absorption_scale = 0.0f;
  s.max_depth = 256;
  s.spp = 8;
  const AnalyticGeometry g(water_ball(), some_bubbles());
  RenderFrame frame;
  const Environment env(s.environment);
  const Image img = render_image(g, frame, s, env);
  int off = 0, water = 0, bubble = 0;
  for (size_t i = 0; i < img.beauty.size(); ++i) {
    for (int c = 0; c < 3; ++c) off += std::abs(img.beauty[i][c] - 1.0f) > 1e-4f;
    water += img.mask[i] == uint8_t(HitKind::WaterSurface);
    bubble += img.mask[i] == uint8_t(HitKind::BubbleWall);
  }
  EXPECT_GT(water, 500);  // the sphere fills a good part of the frame
  EXPECT_GT(bubble, 0);   // and the surface-crossing bubble opens it
  EXPECT_LE(off, int(img.beauty.size() * 3 / 200));
  std::printf("furnace: %d of %zu channel values off by > 1e-4; mean %.6f %.6f %.6f\n", off,
              img.beauty.size() * 3, pixel_stats(img, 0).mean, pixel_stats(img, 1).mean, pixel_stats(img, 2).mean);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(pixel_stats(img, c).mean, 1.0, 1e-3);
}

/// Water between y = -L and y = 0, infinite in x and z (normals out of the water: +y on
/// top, -y below).
class SlabGeometry : public SceneGeometry {
 public:
  explicit SlabGeometry(float thickness) : l_(thickness) {}
  Hit intersect(const Ray& r) const override {
    Hit h;
    for (float y : {0.0f, -l_}) {
      if (r.d.y == 0.0f) continue;
      const float t = (y - r.o.y) / r.d.y;
      if (t > r.tnear && t < r.tfar && t < h.t) {
        h.kind = HitKind::WaterSurface;
        h.t = t;
        h.n = Vec3f(0, y == 0.0f ? 1.0f : -1.0f, 0);
      }
    }
    return h;
  }
  bool occluded(const Ray& r) const override { return intersect(r).kind != HitKind::None; }
  bool inside_water(const Vec3f& p) const override { return p.y < 0 && p.y > -l_; }

 private:
  float l_;
};

TEST(PathTracer, BeerLambertThroughASlabMatchesExpMinusSigmaL) {
  // Looking straight down through a slab of thickness L at a "ground" environment of 1
  // below the horizon and 0 above: the light arriving is the slab transmittance at normal
  // incidence, (1 - R)^2 a / (1 - R^2 a^2) with a = exp(-sigma L) (incoherent multiple
  // reflections between the faces), R = R0. Pixels are independent estimates; tolerance
  // 4 standard errors of their mean (measured), plus 1e-4 for the ~1e-4 rad field of view.
  const float L = 2.0f;
  RenderSettings s = base_settings(16, 16);
  s.camera.eye = {0, 1, 0};
  s.camera.target = {0, -1, 0};
  s.camera.up = {0, 0, -1};
  s.camera.fov_y_deg = 0.01f;
  s.spp = 64;
  s.environment.kind = EnvironmentSettings::Kind::Sky;
  s.environment.sky_zenith = s.environment.sky_horizon = {0, 0, 0};
  s.environment.ground = {1, 1, 1};
  s.environment.sun_angular_radius_deg = 0.0f;
  s.water.absorption = {0.34f, 0.0325f, 0.0114f};
  s.water.absorption_scale = 1.0f;
  const SlabGeometry g(L);
  RenderFrame frame;
  const Environment env(s.environment);
  const Image img = render_image(g, frame, s, env);
  const double R = fresnel_dielectric(1.0f, s.water.ior);
  for (int c = 0; c < 3; ++c) {
    const double a = std::exp(-double(s.water.absorption[c]) * L);
    const double expect = sqr(1 - R) * a / (1 - R * R * a * a);
    const PixelStats p = pixel_stats(img, c);
    std::printf("slab channel %d: traced %.5f +- %.5f, exact %.5f\n", c, p.mean, p.se, expect);
    EXPECT_NEAR(p.mean, expect, 4 * p.se + 1e-4) << "channel " << c;
  }
  // Red is absorbed visibly (exp(-0.68) = 0.51): the test discriminates absorption.
  EXPECT_LT(pixel_stats(img, 0).mean, 0.6);
  // And without absorption the slab passes (1 - R)^2 / (1 - R^2) = (1 - R) / (1 + R).
  s.water.absorption_scale = 0.0f;
  const Image clear = render_image(g, frame, s, env);
  const PixelStats p = pixel_stats(clear, 1);
  EXPECT_NEAR(p.mean, (1 - R) / (1 + R), 4 * p.se + 1e-4);
}

TEST(PathTracer, CameraInWaterSeesRadianceScaledByNSquared) {
  // Radiance theorem: L / n^2 is invariant along a ray, so an eye inside a clear slab in a
  // uniform environment L = 1 sees n^2 L whichever way it looks; every path leaves the
  // slab into air (up or down) with weight exactly n^2 (ior^2 = 1.776889). The view (within
  // 27 deg of vertical) stays inside the escape cone (48.6 deg), so no ray is trapped by TIR
  // between the faces. Float rounding only; tolerance 1e-5 relative per pixel.
  RenderSettings s = base_settings(8, 8);
  s.camera.eye = {0, -0.5f, 0};
  s.camera.target = {0, 0.5f, 0};
  s.camera.up = {0, 0, -1};
  s.camera.fov_y_deg = 40.0f;
  s.environment.kind = EnvironmentSettings::Kind::Uniform;
  s.environment.color = {1, 1, 1};
  s.water.absorption_scale = 0.0f;
  s.max_depth = 256;
  const SlabGeometry g(1.0f);
  RenderFrame frame;
  const Environment env(s.environment);
  const Image img = render_image(g, frame, s, env);
  const float n2 = s.water.ior * s.water.ior;
  for (const Vec3f& v : img.beauty) ASSERT_NEAR(v.y, n2, 1e-5f * n2);
}

TEST(PathTracer, AreaLightOnFloorMatchesFormFactor) {
  // Diffuse floor (albedo 0.5) at y = 0, a 1 x 1 m light of radiance 10 facing down at
  // y = 1 centred above the origin, black environment; the camera (below the light) sees
  // the floor point under the light's centre. Radiance = albedo * Le * F, F the
  // differential-area-to-rectangle form factor: four corner rectangles X = Y = 0.5
  // (Howell's catalogue C-11: F = 1/(2 pi) sum X/sqrt(1+X^2) atan(Y/sqrt(1+X^2)) + (X<->Y)).
  // Both NEE and the BSDF samples that hit the light contribute (MIS). Tolerance 4 standard
  // errors of the pixel mean plus 2e-3 relative for the ~1 mm patch the pixels see.
  RenderSettings s = base_settings(16, 16);
  s.camera.eye = {0, 0.5f, 0};
  s.camera.target = {0, 0, 0};
  s.camera.up = {0, 0, -1};
  s.camera.fov_y_deg = 0.1f;
  s.spp = 16;
  s.environment.kind = EnvironmentSettings::Kind::Uniform;
  s.environment.color = {0, 0, 0};
  s.area_light.enabled = true;
  s.area_light.corner = {-0.5f, 1.0f, -0.5f};
  s.area_light.edge_u = {1, 0, 0};
  s.area_light.edge_v = {0, 0, 1};  // cross(u, v) = -y: emits downwards
  s.area_light.radiance = {10, 10, 10};
  RenderFrame frame;
  Mesh floor;
  floor.vertices = {{-10, 0, -10}, {10, 0, -10}, {10, 0, 10}, {-10, 0, 10}};
  floor.triangles = {{0, 2, 1}, {0, 3, 2}};
  floor.albedo = {0.5f, 0.5f, 0.5f};
  frame.meshes = {floor};
  const AnalyticGeometry g(AnalyticWater{}, frame);
  const Environment env(s.environment);
  const Image img = render_image(g, frame, s, env);
  const double X = 0.5, q = std::sqrt(1 + X * X);
  const double F = 4 * (2 * X / q * std::atan(X / q)) / (2 * kPi);
  const double expect = 0.5 * 10 * F;  // 1.197
  const PixelStats p = pixel_stats(img, 0);
  std::printf("area light: traced %.5f +- %.5f, form factor %.5f\n", p.mean, p.se, expect);
  EXPECT_NEAR(p.mean, expect, 4 * p.se + 2e-3 * expect);
  EXPECT_EQ(img.mask[0], uint8_t(HitKind::Mesh));
}

/// A quad at y = y0 spanning [-h, h]^2 in x and z, wound with normal +y.
Mesh quad_y(float y0, float h) {
  Mesh m;
  m.vertices = {{-h, y0, -h}, {h, y0, -h}, {h, y0, h}, {-h, y0, h}};
  m.triangles = {{0, 2, 1}, {0, 3, 2}};
  return m;
}

TEST(PathTracer, DiffuseFloorUnderUniformSkyIsAlbedoTimesRadiance) {
  // A Lambertian plane under a uniform environment L sees only the environment above it,
  // so every sample is exactly albedo * L (the cosine-weighted sample carries weight
  // albedo). With the checker a sample takes one of the tones albedo, 0.35 albedo, so a
  // pixel of spp = 4 samples is a L (k + 0.35 (4 - k)) / 4 for an integer k; all three
  // channels with the same k. Float rounding only; tolerance 1e-5 relative.
  RenderSettings s = base_settings(24, 16);
  s.camera.eye = {0, 1, 1};
  s.camera.target = {0, 0, 0};
  s.camera.fov_y_deg = 30;
  s.environment.kind = EnvironmentSettings::Kind::Uniform;
  s.environment.color = {0.5f, 1.0f, 2.0f};
  RenderFrame frame;
  frame.meshes = {quad_y(0.0f, 50.0f)};
  frame.meshes[0].albedo = {0.6f, 0.4f, 0.2f};
  frame.meshes[0].checker = true;
  frame.meshes[0].checker_size = 0.1f;
  const AnalyticGeometry g(AnalyticWater{}, frame);
  const Environment env(s.environment);
  const Image img = render_image(g, frame, s, env);
  const Vec3f a = frame.meshes[0].albedo * s.environment.color;
  int count[5] = {0, 0, 0, 0, 0};
  for (size_t i = 0; i < img.beauty.size(); ++i) {
    ASSERT_EQ(img.mask[i], uint8_t(HitKind::Mesh));
    const double k = (img.beauty[i].x / a.x - 0.35) * 4 / 0.65;
    const int ki = int(std::lround(k));
    ASSERT_NEAR(k, ki, 1e-4) << i;
    ASSERT_TRUE(ki >= 0 && ki <= 4);
    ++count[ki];
    const float f = (float(ki) + 0.35f * float(4 - ki)) / 4.0f;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(img.beauty[i][c], a[c] * f, 1e-5f * a[c]) << i;
  }
  EXPECT_GT(count[4], 20);  // pixels wholly on a light square
  EXPECT_GT(count[0], 20);  // and wholly on a dark one
}

TEST(PathTracer, SunDiskOnAFloorMatchesItsIrradianceWithNextEventEstimation) {
  // A black sky with only the sun disk (radiance Ls, angular radius a) at the zenith over
  // a white Lambertian floor: irradiance E = Ls pi sin^2 a (a cone about the normal),
  // outgoing radiance albedo E / pi = albedo Ls sin^2 a. With a 1-degree sun, BSDF
  // sampling alone would find it in 1 of ~3300 samples; next-event estimation with MIS
  // must give the mean within 3 standard errors and a small spread.
  RenderSettings s = base_settings(32, 24);
  s.camera.eye = {0, 1, 1};
  s.camera.target = {0, 0, 0};
  s.camera.fov_y_deg = 30;
  s.spp = 8;
  s.environment.kind = EnvironmentSettings::Kind::Sky;
  s.environment.sky_zenith = s.environment.sky_horizon = s.environment.ground = {0, 0, 0};
  s.environment.sun_direction = {0, 1, 0};
  s.environment.sun_angular_radius_deg = 1.0f;
  s.environment.sun_radiance = {1000.0f, 1000.0f, 1000.0f};
  RenderFrame frame;
  frame.meshes = {quad_y(0.0f, 50.0f)};
  frame.meshes[0].albedo = {0.5f, 0.5f, 0.5f};
  const AnalyticGeometry g(AnalyticWater{}, frame);
  const Environment env(s.environment);
  const Image img = render_image(g, frame, s, env);
  const double sa = std::sin(1.0 * kPi / 180.0);
  const double expect = 0.5 * 1000.0 * sa * sa;
  const PixelStats p = pixel_stats(img, 0);
  std::printf("sun: traced %.5f +- %.5f, exact %.5f\n", p.mean, p.se, expect);
  EXPECT_NEAR(p.mean, expect, 3 * p.se + 1e-4 * expect);
  EXPECT_LT(p.se, 0.02 * expect);  // without NEE the standard error is ~ the mean
}

TEST(PathTracer, ThinGlassWallIsInvisibleInAFurnace) {
  // A thin glass wall reflects R_slab = 2R / (1 + R) and passes the rest straight through,
  // both with weight 1: in a uniform environment every sample is exactly L.
  RenderSettings s = base_settings(16, 16);
  s.environment.kind = EnvironmentSettings::Kind::Uniform;
  s.environment.color = {1, 1, 1};
  RenderFrame frame;
  Mesh wall = quad_y(0.0f, 1.0f);
  for (Vec3f& v : wall.vertices) v = Vec3f(v.x, v.z, 0.5f);  // the quad turned to face +z
  wall.material = MeshMaterial::Glass;
  frame.meshes = {wall};
  const AnalyticGeometry g(AnalyticWater{}, frame);
  const Environment env(s.environment);
  const Image img = render_image(g, frame, s, env);
  int glass = 0;
  for (size_t i = 0; i < img.beauty.size(); ++i) {
    glass += img.mask[i] == uint8_t(HitKind::Mesh);
    ASSERT_NEAR(img.beauty[i].x, 1.0f, 1e-6f);
  }
  EXPECT_EQ(glass, 256);
}

TEST(PathTracer, SameSeedSameImageForAnyThreadCount) {
  RenderSettings s = base_settings(40, 30);
  s.tile_size = 8;
  s.water.bubble_roughness = 0.1f;
  s.area_light.enabled = true;
  s.area_light.corner = {-0.3f, 1.2f, -0.3f};
  s.area_light.edge_u = {0.6f, 0, 0};
  s.area_light.edge_v = {0, 0, 0.6f};
  RenderFrame frame;
  Mesh floor;
  floor.vertices = {{-3, -0.6f, -3}, {3, -0.6f, -3}, {3, -0.6f, 3}, {-3, -0.6f, 3}};
  floor.triangles = {{0, 2, 1}, {0, 3, 2}};
  floor.checker = true;
  frame.meshes = {floor};
  frame.bubbles = some_bubbles();
  const AnalyticGeometry g(water_ball(), frame);
  const Environment env(s.environment);
  Image one, two, again;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = render_image(g, frame, s, env);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = render_image(g, frame, s, env);
    again = render_image(g, frame, s, env);
  }
  ASSERT_EQ(one.beauty.size(), two.beauty.size());
  for (size_t i = 0; i < one.beauty.size(); ++i) {
    ASSERT_EQ(one.beauty[i], two.beauty[i]) << i;  // bit-identical
    ASSERT_EQ(two.beauty[i], again.beauty[i]) << i;
    ASSERT_EQ(one.depth[i], two.depth[i]);
  }
  s.seed = 4;
  const Image other = render_image(g, frame, s, env);
  int differ = 0;
  for (size_t i = 0; i < one.beauty.size(); ++i) differ += !(other.beauty[i] == one.beauty[i]);
  EXPECT_GT(differ, int(one.beauty.size() / 2));  // another seed is another image
}

TEST(PathTracer, AovsAreThePixelCentreHitsOfTheAnalyticCsg) {
  const RenderSettings s = base_settings(32, 24);
  const AnalyticGeometry g(water_ball(), some_bubbles());
  const Image aov = render_aovs(g, s.camera);
  RenderFrame frame;
  const Environment env(s.environment);
  const Image img = render_image(g, frame, s, env);
  int hits = 0;
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 32; ++x) {
      const size_t i = aov.index(x, y);
      const AnalyticHit h = g.csg().first_hit(camera_ray(s.camera, float(x) + 0.5f, float(y) + 0.5f));
      ASSERT_EQ(aov.mask[i], uint8_t(h.kind));
      ASSERT_EQ(img.mask[i], aov.mask[i]);
      ASSERT_EQ(img.depth[i], aov.depth[i]);
      if (h.kind == HitKind::None) {
        EXPECT_TRUE(std::isinf(aov.depth[i]));
        continue;
      }
      ++hits;
      EXPECT_NEAR(aov.depth[i], h.t, 1e-6 * h.t);
      EXPECT_EQ(aov.normal[i], h.n);
    }
  EXPECT_GT(hits, 100);
}

TEST(PathTracer, RenderStatsCountRays) {
  const RenderSettings s = base_settings(8, 8);
  const AnalyticGeometry g(water_ball(), some_bubbles());
  RenderFrame frame;
  const Environment env(s.environment);
  RenderStats st;
  render_image(g, frame, s, env, &st);
  // At least one ray per sample plus one AOV ray per pixel.
  EXPECT_GE(st.rays, 8 * 8 * (s.spp + 1));
  EXPECT_GT(st.rays_per_second, 0.0);
}

/// A 4 x 2 equirect map whose texel values are exact in RGBE (powers of two and their
/// halves of the largest component), written with stbi_write_hdr.
std::string write_tiny_hdr(const std::string& path, std::vector<float>* texels) {
  *texels = {1, 0.5f, 0.25f, 2, 1, 0, 0.5f, 0.5f, 0.5f, 4, 0, 2,  // row 0 (upper hemisphere)
             0.25f, 0.25f, 0, 8, 4, 2, 1, 1, 1, 0, 0, 0.5f};      // row 1
  EXPECT_NE(stbi_write_hdr(path.c_str(), 4, 2, 3, texels->data()), 0);
  return path;
}

/// World direction of the centre of texel (i, j) of a w x h equirect map (u = 0.5 along -z).
Vec3f texel_dir(int i, int j, int w, int h) {
  const double u = (i + 0.5) / w, v = (j + 0.5) / h;
  const double phi = (u - 0.5) * 2 * kPi, th = v * kPi;
  return {float(std::sin(th) * std::sin(phi)), float(std::cos(th)), float(-std::sin(th) * std::cos(phi))};
}

TEST(Environment, HdrLookupReturnsTexelsAtCentresAndBlendsBetween) {
  bubbles::testing::TestDir dir;
  std::vector<float> tex;
  EnvironmentSettings es;
  es.kind = EnvironmentSettings::Kind::Hdr;
  es.hdr_path = write_tiny_hdr(dir / "tiny.hdr", &tex);
  es.intensity = 2.0f;
  const Environment env(es);
  auto texel = [&](int i, int j) {
    const float* p = &tex[3 * size_t(j * 4 + ((i % 4) + 4) % 4)];
    return Vec3f(p[0], p[1], p[2]);
  };
  // Texel centres: the texel itself (x intensity); float direction round-off moves the
  // lookup by ~1e-7 of a texel.
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 4; ++i) {
      const Vec3f r = env.radiance(texel_dir(i, j, 4, 2));
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(r[c], 2.0f * texel(i, j)[c], 1e-5f) << i << " " << j;
    }
  // Half-way in longitude between texels 1 and 2 of row 0: their mean (bilinear).
  {
    const double phi = (0.5 - 0.5) * 2 * kPi, th = 0.25 * kPi;  // u = 0.5, v = 0.25
    const Vec3f d(float(std::sin(th) * std::sin(phi)), float(std::cos(th)), float(-std::sin(th) * std::cos(phi)));
    const Vec3f r = env.radiance(d), expect = (texel(1, 0) + texel(2, 0)) * 0.5f * 2.0f;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(r[c], expect[c], 1e-5f);
  }
  // Across the seam (u = 0 = 1): texels 3 and 0 blend (wrap in longitude).
  {
    const double th = 0.25 * kPi;
    const Vec3f d(0.0f, float(std::cos(th)), float(std::sin(th)));  // u = 0 (looking along +z)
    const Vec3f r = env.radiance(d), expect = (texel(3, 0) + texel(0, 0)) * 0.5f * 2.0f;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(r[c], expect[c], 1e-5f);
  }
}

TEST(Environment, RotationTurnsTheMapAboutY) {
  bubbles::testing::TestDir dir;
  std::vector<float> tex;
  EnvironmentSettings es;
  es.kind = EnvironmentSettings::Kind::Hdr;
  es.hdr_path = write_tiny_hdr(dir / "tiny.hdr", &tex);
  es.rotation_deg = 90.0f;
  const Environment env(es);
  // Rotating the map by +90 deg about +y carries texel (i, j)'s direction d to R_y(90) d:
  // (x, y, z) -> (z, y, -x).
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 4; ++i) {
      const Vec3f d = texel_dir(i, j, 4, 2);
      const Vec3f r = env.radiance(Vec3f(d.z, d.y, -d.x));
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(r[c], tex[3 * size_t(j * 4 + i) + size_t(c)], 1e-5f);
    }
}

TEST(Environment, MissingHdrIsAnInputError) {
  EnvironmentSettings es;
  es.kind = EnvironmentSettings::Kind::Hdr;
  es.hdr_path = "/nonexistent/sky.hdr";
  EXPECT_THROW(Environment e(es), InputError);
}

TEST(Environment, SkyHasZenithHorizonGroundAndSun) {
  EnvironmentSettings es;  // defaults: Sky
  es.sun_direction = {0, 1, 1};
  const Environment env(es);
  EXPECT_EQ(env.radiance({0, -1, 0}), es.ground);
  const Vec3f z = env.radiance({1, 0, 0});
  EXPECT_EQ(z, es.sky_horizon);
  const Vec3f up = env.radiance({0, 1, 0});  // 45 deg from a sun of 2 deg radius
  EXPECT_EQ(up, es.sky_zenith);
  const Vec3f sun = env.radiance(normalize(Vec3f(0, 1, 1)));
  EXPECT_GT(sun.x, es.sun_radiance.x);
  es.intensity = 3.0f;
  es.kind = EnvironmentSettings::Kind::Uniform;
  es.color = {0.1f, 0.2f, 0.3f};
  const Environment u(es);
  EXPECT_NEAR(u.radiance({0.3f, 0.4f, 0.5f}).z, 0.9f, 1e-6f);
}

}  // namespace
}  // namespace bubbles::render
