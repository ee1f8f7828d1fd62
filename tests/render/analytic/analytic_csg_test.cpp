// AnalyticCsg against a brute-force oracle: every primitive's ray roots, classified by
// testing the points between consecutive roots against every primitive (no grid, no sweep).
#include "render/analytic/analytic_csg.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>
#include <cstdio>

#include "sim/core/rng.h"

namespace bubbles::render {
namespace {

/// Brute-force membership: in water (any water sphere or below the plane) and in no bubble.
bool brute_inside(const AnalyticWater& w, const std::vector<float>& bub, double x, double y, double z) {
  bool in_water = w.has_plane && y < double(w.below_y);
  for (size_t s = 0; s < w.sphere_centers.size() && !in_water; ++s) {
    const Vec3f c = w.sphere_centers[s];
    in_water = sqr(x - c.x) + sqr(y - c.y) + sqr(z - c.z) < sqr(double(w.sphere_radii[s]));
  }
  if (!in_water) return false;
  for (size_t b = 0; b < bub.size() / 4; ++b)
    if (sqr(x - bub[4 * b]) + sqr(y - bub[4 * b + 1]) + sqr(z - bub[4 * b + 2]) < sqr(double(bub[4 * b + 3])))
      return false;
  return true;
}

/// Brute-force crossings: t values in (tnear, tfar) where membership changes.
std::vector<double> brute_crossings(const AnalyticWater& w, const std::vector<float>& bub, const Ray& r) {
  std::vector<double> roots;
  auto sphere = [&](double cx, double cy, double cz, double rad) {
    const double ox = r.o.x - cx, oy = r.o.y - cy, oz = r.o.z - cz;
    const double a = sqr(double(r.d.x)) + sqr(double(r.d.y)) + sqr(double(r.d.z));
    const double b = 2 * (ox * r.d.x + oy * r.d.y + oz * r.d.z);
    const double c = ox * ox + oy * oy + oz * oz - rad * rad;
    const double disc = b * b - 4 * a * c;
    if (disc <= 0) return;
    roots.push_back((-b - std::sqrt(disc)) / (2 * a));
    roots.push_back((-b + std::sqrt(disc)) / (2 * a));
  };
  for (size_t s = 0; s < w.sphere_centers.size(); ++s)
    sphere(w.sphere_centers[s].x, w.sphere_centers[s].y, w.sphere_centers[s].z, w.sphere_radii[s]);
  for (size_t b = 0; b < bub.size() / 4; ++b) sphere(bub[4 * b], bub[4 * b + 1], bub[4 * b + 2], bub[4 * b + 3]);
  if (w.has_plane && r.d.y != 0) roots.push_back((double(w.below_y) - r.o.y) / r.d.y);
  roots.erase(std::remove_if(roots.begin(), roots.end(), [&](double t) { return !(t > r.tnear); }),
              roots.end());
  std::sort(roots.begin(), roots.end());
  std::vector<double> out;
  auto at = [&](double t) { return brute_inside(w, bub, r.o.x + t * r.d.x, r.o.y + t * r.d.y, r.o.z + t * r.d.z); };
  for (size_t i = 0; i < roots.size(); ++i) {
    const double before = i == 0 ? std::max(double(r.tnear), roots[0] - 1.0) : 0.5 * (roots[i - 1] + roots[i]);
    const double after = i + 1 == roots.size() ? roots[i] + 1.0 : 0.5 * (roots[i] + roots[i + 1]);
    if (roots[i] < r.tfar && at(before) != at(after)) out.push_back(roots[i]);
  }
  return out;
}

Vec3f random_unit(Pcg32& rng) {
  const float z = rng.uniform(-1.0f, 1.0f), phi = rng.uniform(0.0f, 6.2831853f);
  const float s = std::sqrt(std::max(0.0f, 1.0f - z * z));
  return {s * std::cos(phi), s * std::sin(phi), z};
}

/// Water: two overlapping spheres and a pool below y = 0.2; bubbles inside, overlapping
/// each other, crossing the surfaces and outside the water.
struct Fixture {
  AnalyticWater water;
  std::vector<float> bubbles;
};
Fixture make_scene(int n_bubbles, float rmin, float rmax, uint64_t seed) {
  Fixture f;
  f.water.sphere_centers = {{0.5f, 0.5f, 0.5f}, {0.75f, 0.55f, 0.5f}};
  f.water.sphere_radii = {0.3f, 0.2f};
  f.water.has_plane = true;
  f.water.below_y = 0.2f;
  Pcg32 rng(seed);
  for (int i = 0; i < n_bubbles; ++i) {
    f.bubbles.insert(f.bubbles.end(), {rng.uniform(0.1f, 1.0f), rng.uniform(0.0f, 0.9f), rng.uniform(0.1f, 0.9f),
                                       rng.uniform(rmin, rmax)});
  }
  return f;
}

Ray random_ray(Pcg32& rng) {
  Ray r;
  r.o = Vec3f(rng.uniform(-0.5f, 1.5f), rng.uniform(-0.5f, 1.5f), rng.uniform(-0.5f, 1.5f));
  r.d = random_unit(rng);
  r.tnear = rng.uniform() < 0.2f ? rng.uniform(0.0f, 0.8f) : 0.0f;
  r.tfar = rng.uniform() < 0.2f ? r.tnear + rng.uniform(0.1f, 1.0f) : std::numeric_limits<float>::infinity();
  return r;
}

/// Compares all_hits with the brute force on `rays` random rays. Crossings closer than
/// 1e-9 m to another root are tangent grazes or exact coincidences and may legitimately
/// differ; with random float inputs they do not occur at this sample size, so the count
/// and every t must agree to 1e-9 (double roots of |o + t d - c| = r for t <= ~4 m).
void expect_matches_brute(const Fixture& f, int rays, uint64_t seed) {
  const AnalyticCsg csg(f.water, f.bubbles);
  Pcg32 rng(seed);
  int total = 0;
  for (int i = 0; i < rays; ++i) {
    const Ray r = random_ray(rng);
    const std::vector<double> ref = brute_crossings(f.water, f.bubbles, r);
    const std::vector<AnalyticHit> hits = csg.all_hits(r);
    if (hits.size() != ref.size()) {
      for (auto& h : hits) std::printf("csg t=%.9f kind=%d b=%lld\n", h.t, int(h.kind), (long long)h.bubble);
      for (double t : ref) std::printf("ref t=%.9f\n", t);
      std::printf("o %f %f %f d %f %f %f tfar %f\n", r.o.x, r.o.y, r.o.z, r.d.x, r.d.y, r.d.z, r.tfar);
    }
    ASSERT_EQ(hits.size(), ref.size()) << "ray " << i;
    for (size_t k = 0; k < ref.size(); ++k) ASSERT_NEAR(hits[k].t, ref[k], 1e-9) << "ray " << i << " hit " << k;
    total += int(ref.size());
  }
  EXPECT_GT(total, rays / 2);  // the rays do cross the solid
}

TEST(AnalyticCsg, AllHitsMatchBruteForceOnRandomRays) {
  const Fixture f = make_scene(200, 0.01f, 0.08f, 7);
  expect_matches_brute(f, 20000, 11);
}

TEST(AnalyticCsg, ManySmallBubblesMatchBruteForceThroughTheGrid) {
  // 20 000 bubbles: the uniform grid has many cells, so the DDA is exercised in depth.
  const Fixture f = make_scene(20000, 0.002f, 0.01f, 3);
  expect_matches_brute(f, 300, 5);
}

TEST(AnalyticCsg, HundredThousandBubblesMatchBruteForce) {
  // The size the renderer's benchmarks use; few rays, as the brute force is O(bubbles).
  const Fixture f = make_scene(100000, 0.001f, 0.006f, 31);
  expect_matches_brute(f, 60, 37);
}

TEST(AnalyticCsg, FirstHitIsTheFirstOfAllHits) {
  const Fixture f = make_scene(2000, 0.005f, 0.04f, 9);
  const AnalyticCsg csg(f.water, f.bubbles);
  Pcg32 rng(13);
  for (int i = 0; i < 20000; ++i) {
    const Ray r = random_ray(rng);
    const std::vector<AnalyticHit> all = csg.all_hits(r);
    const AnalyticHit h = csg.first_hit(r);
    if (all.empty()) {
      ASSERT_EQ(h.kind, HitKind::None) << "ray " << i;
      continue;
    }
    ASSERT_EQ(h.kind, all[0].kind) << "ray " << i;
    ASSERT_EQ(h.t, all[0].t) << "ray " << i;
    ASSERT_EQ(h.bubble, all[0].bubble) << "ray " << i;
  }
}

TEST(AnalyticCsg, InsideMatchesBruteForce) {
  const Fixture f = make_scene(2000, 0.005f, 0.04f, 21);
  const AnalyticCsg csg(f.water, f.bubbles);
  Pcg32 rng(4);
  int in = 0;
  for (int i = 0; i < 50000; ++i) {
    const Vec3f p(rng.uniform(-0.2f, 1.2f), rng.uniform(-0.2f, 1.2f), rng.uniform(-0.2f, 1.2f));
    const bool ref = brute_inside(f.water, f.bubbles, p.x, p.y, p.z);
    ASSERT_EQ(csg.inside(p), ref) << p.x << " " << p.y << " " << p.z;
    in += ref;
  }
  EXPECT_GT(in, 1000);
}

TEST(AnalyticCsg, NormalsAreUnitAndPointOutOfTheWater) {
  // n points out of the water: the solid is on the -n side. The hit point is formed in
  // double and probed eps = 1e-7 m to each side: far above double rounding (~1e-15 m) and
  // the float normal's error, so the probe is wrong only within ~1e-7 m of a seam where
  // two spheres meet (probability ~1e-5 per hit here). Hits with another crossing within
  // 1e-6 m are skipped.
  const Fixture f = make_scene(500, 0.005f, 0.05f, 17);
  const AnalyticCsg csg(f.water, f.bubbles);
  Pcg32 rng(8);
  int checked = 0, bubble_walls = 0, water = 0;
  const double eps = 1e-7;
  for (int i = 0; i < 5000; ++i) {
    const Ray r = random_ray(rng);
    const std::vector<AnalyticHit> all = csg.all_hits(r);
    for (size_t k = 0; k < all.size(); ++k) {
      const AnalyticHit& h = all[k];
      if ((k > 0 && h.t - all[k - 1].t < 1e-6) || (k + 1 < all.size() && all[k + 1].t - h.t < 1e-6)) continue;
      ASSERT_NEAR(length(h.n), 1.0f, 1e-5f);
      const double px = r.o.x + h.t * r.d.x, py = r.o.y + h.t * r.d.y, pz = r.o.z + h.t * r.d.z;
      EXPECT_TRUE(brute_inside(f.water, f.bubbles, px - eps * h.n.x, py - eps * h.n.y, pz - eps * h.n.z)) << i;
      EXPECT_FALSE(brute_inside(f.water, f.bubbles, px + eps * h.n.x, py + eps * h.n.y, pz + eps * h.n.z)) << i;
      // Entering water (inside after the hit) <=> dot(d, n) < 0.
      const bool enters = brute_inside(f.water, f.bubbles, px + eps * r.d.x, py + eps * r.d.y, pz + eps * r.d.z);
      EXPECT_EQ(enters, dot(r.d, h.n) < 0) << i;
      ++checked;
      bubble_walls += h.kind == HitKind::BubbleWall;
      water += h.kind == HitKind::WaterSurface;
    }
  }
  EXPECT_GT(bubble_walls, 100);
  EXPECT_GT(water, 100);
  EXPECT_GT(checked, 1000);
}

TEST(AnalyticCsg, BubbleCrossingThePoolSurfaceOpensIt) {
  // Pool below y = 0; bubble centre (0, 0.01, 0), radius 0.02: a ray straight down through
  // its centre passes the plane inside the bubble (no water hit) and first meets the
  // bubble's lower wall at y = 0.01 - 0.02 = -0.01, whose normal (into the bubble) is +y.
  AnalyticWater w;
  w.has_plane = true;
  w.below_y = 0.0f;
  const AnalyticCsg csg(w, {0.0f, 0.01f, 0.0f, 0.02f});
  Ray r;
  r.o = {0, 1, 0};
  r.d = {0, -1, 0};
  const AnalyticHit h = csg.first_hit(r);
  EXPECT_EQ(h.kind, HitKind::BubbleWall);
  EXPECT_EQ(h.bubble, 0);
  EXPECT_NEAR(h.t, 1.01, 1e-7);  // float inputs 0.01, 0.02 carry ~1e-9 rounding
  EXPECT_NEAR(h.n.y, 1.0f, 1e-6f);
  // Beside the bubble (x = 0.05) the ray meets the plane itself at t = 1.
  r.o = {0.05f, 1, 0};
  const AnalyticHit h2 = csg.first_hit(r);
  EXPECT_EQ(h2.kind, HitKind::WaterSurface);
  EXPECT_NEAR(h2.t, 1.0, 1e-7);
  EXPECT_NEAR(h2.n.y, 1.0f, 1e-6f);
}

TEST(AnalyticCsg, OverlappingBubblesMergeIntoOneCavity) {
  // Two bubbles of radius 0.1 centred 0.1 apart on the x axis inside a big water sphere:
  // along the axis the cavity is [-0.1, 0.2]; the inner walls (x = 0 and x = 0.1) are
  // inside the other bubble and are not crossings.
  AnalyticWater w;
  w.sphere_centers = {{0, 0, 0}};
  w.sphere_radii = {1.0f};
  const AnalyticCsg csg(w, {0.0f, 0, 0, 0.1f, 0.1f, 0, 0, 0.1f});
  Ray r;
  r.o = {-2, 0, 0};
  r.d = {1, 0, 0};
  const std::vector<AnalyticHit> all = csg.all_hits(r);
  ASSERT_EQ(all.size(), 4u);
  const double expect[4] = {1.0, 1.9, 2.2, 3.0};
  const HitKind kinds[4] = {HitKind::WaterSurface, HitKind::BubbleWall, HitKind::BubbleWall, HitKind::WaterSurface};
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(all[size_t(k)].t, expect[k], 1e-7);
    EXPECT_EQ(all[size_t(k)].kind, kinds[k]);
  }
  EXPECT_EQ(all[1].bubble, 0);
  EXPECT_EQ(all[2].bubble, 1);
}

}  // namespace
}  // namespace bubbles::render
