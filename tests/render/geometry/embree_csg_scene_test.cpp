// EmbreeCsgScene (water minus bubbles in Embree's filters) against the exact interval
// oracle AnalyticCsg: every accepted crossing along 100 000 random rays, plus the CSG
// properties one by one.
#include "render/geometry/embree_csg_scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "render/analytic/analytic_csg.h"
#include "sim/core/error.h"
#include "sim/core/parallel.h"
#include "sim/core/rng.h"
#include "tests/render/geometry/csg_test_scenes.h"

namespace bubbles::render {
namespace {

using testing::distance_to_other_surface;
using testing::random_direction;
using testing::sample_water;

struct CsgCase {
  AnalyticWater water;
  RenderFrame frame;
  double surface_error = 0.0;  ///< bound (m) on |level-set surface - analytic surface|
  CsgSceneOptions options;     ///< interpolation of the level set
};

CsgSceneOptions with(SurfaceInterpolation interp) {
  CsgSceneOptions o;
  o.interpolation = interp;
  return o;
}

/// Bubbles that overlap each other, cross the water surface, sit isolated in the water,
/// and lie entirely in air; plus a random sprinkle (seeded).
void add_bubbles(RenderFrame& f, float surface_y, uint64_t seed) {
  f.add_bubble({0.40f, 0.30f, 0.50f}, 0.07f);  // overlapping pair
  f.add_bubble({0.48f, 0.31f, 0.52f}, 0.06f);
  f.add_bubble({0.30f, 0.35f, 0.30f}, 0.04f);  // overlapping triple
  f.add_bubble({0.34f, 0.37f, 0.31f}, 0.035f);
  f.add_bubble({0.32f, 0.40f, 0.34f}, 0.03f);
  f.add_bubble({0.60f, surface_y + 0.01f, 0.40f}, 0.08f);  // crossing the surface
  f.add_bubble({0.25f, surface_y - 0.02f, 0.65f}, 0.05f);
  f.add_bubble({0.70f, 0.25f, 0.70f}, 0.03f);  // isolated
  f.add_bubble({0.50f, surface_y + 0.15f, 0.50f}, 0.05f);  // in air: invisible
  Pcg32 rng(seed);
  for (int i = 0; i < 60; ++i)
    f.add_bubble({rng.uniform(0.1f, 0.9f), rng.uniform(0.1f, 0.9f), rng.uniform(0.1f, 0.9f)}, rng.uniform(0.005f, 0.05f));
}

CsgCase plane_case(int res, SurfaceInterpolation interp = SurfaceInterpolation::Tricubic) {
  CsgCase c;
  c.options = with(interp);
  c.water.has_plane = true;
  c.water.below_y = 0.5137f;  // off the lattice planes
  c.frame.water = sample_water(c.water, res);
  add_bubbles(c.frame, c.water.below_y, 17);
  c.surface_error = 1e-6;  // phi linear: both interpolations exact; float samples (~6e-8 m)
  return c;
}

CsgCase sphere_case(int res, SurfaceInterpolation interp = SurfaceInterpolation::Tricubic) {
  CsgCase c;
  c.options = with(interp);
  c.water.sphere_centers = {Vec3f(0.5f, 0.5f, 0.5f)};
  c.water.sphere_radii = {0.33f};
  c.frame.water = sample_water(c.water, res);
  add_bubbles(c.frame, 0.5f + 0.33f, 23);
  // Trilinear interpolation of |p-c| - R: error <= (dx^2/8) * sum of the second
  // derivatives across the cell (<= 2/R), so <= dx^2 / (4R).
  const double dx = 1.0 / res;
  c.surface_error = dx * dx / (4.0 * 0.33);
  // Tricubic: O(dx^3). Catmull-Rom's error on a cubic term is <= ~0.016 dx^3 times the
  // third derivative per axis, which is <= 3/R^2 for |p-c| - R: 3 axes give ~0.15 dx^3/R^2.
  if (interp == SurfaceInterpolation::Tricubic) c.surface_error = 0.15 * dx * dx * dx / (0.33 * 0.33);
  return c;
}

/// A random ray inside the lattice box [dx/2, 1 - dx/2]^3 that stops at the box (no water
/// outside the lattice); half aimed at a bubble so bubble walls are well sampled.
Ray random_ray(Pcg32& rng, const RenderFrame& f) {
  const float lo = 0.5f * f.water.grid.dx + 1e-4f, hi = 1.0f - lo;
  Ray r;
  r.o = Vec3f(rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(lo, hi));
  if (rng.uniform() < 0.5f) {
    const std::size_t b = rng.next_u32() % f.bubble_count();
    const float* s = &f.bubbles[4 * b];
    const Vec3f target = Vec3f(s[0], s[1], s[2]) + random_direction(rng) * (s[3] * rng.uniform());
    r.d = normalize(target - r.o);
    if (dot(r.d, r.d) == 0.0f) r.d = random_direction(rng);
  } else {
    r.d = random_direction(rng);
  }
  float tmax = std::numeric_limits<float>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (r.d[a] > 0) tmax = std::min(tmax, (hi - r.o[a]) / r.d[a]);
    if (r.d[a] < 0) tmax = std::min(tmax, (lo - r.o[a]) / r.d[a]);
  }
  r.tfar = tmax;
  return r;
}

/// Every accepted crossing of the ray, in order, by repeated closest-hit queries.
std::vector<Hit> all_hits(const EmbreeCsgScene& s, Ray r) {
  std::vector<Hit> out;
  for (int n = 0; n < 64; ++n) {
    const Hit h = s.intersect(r);
    if (h.kind == HitKind::None) break;
    out.push_back(h);
    r.tnear = h.t + 1e-6f * std::max(1.0f, h.t);
  }
  return out;
}

struct Agreement {
  int64_t rays = 0, hits = 0, grazes = 0, disagreements = 0;
  int64_t tangent = 0, edge = 0;
};

/// Compares the Embree crossings of r with the oracle's. A first mismatch is a tangent
/// graze if the ray meets the surface at |cos| < 0.02, an edge graze if the hit lies
/// within the surface error of another CSG surface (a bubble/bubble or bubble/water
/// intersection curve, where rounding decides which side wins); otherwise a disagreement.
void compare_ray(const CsgCase& c, const AnalyticCsg& oracle, const EmbreeCsgScene& s, const Ray& r, Agreement& a) {
  const std::vector<AnalyticHit> ref = oracle.all_hits(r);
  const std::vector<Hit> got = all_hits(s, r);
  ++a.rays;
  const double edge_tol = 2.0 * c.surface_error + 2e-5;
  const auto graze_at = [&](const Vec3f& p, const Vec3f& n, HitKind kind, int64_t bubble) -> int {
    if (std::fabs(dot(normalize(n), r.d)) < 0.02f) return 1;
    if (distance_to_other_surface(c.water, c.frame.bubbles, p, kind == HitKind::BubbleWall ? bubble : -1,
                                  kind == HitKind::WaterSurface) < edge_tol)
      return 2;
    return 0;
  };
  const std::size_t n = std::max(ref.size(), got.size());
  for (std::size_t k = 0; k < n; ++k) {
    bool same = k < ref.size() && k < got.size() && ref[k].kind == got[k].kind;
    if (same) {
      const double cosv = std::max(0.02, std::fabs(double(dot(ref[k].n, r.d))));
      // Bubble walls: Embree's float sphere test (~1e-7 relative of |o - c|) -> 2e-6 m;
      // water: the level set's surface error over the incidence cosine.
      const double tol = ref[k].kind == HitKind::BubbleWall ? 2e-6 : 2e-6 + 1.5 * c.surface_error / cosv;
      same = std::fabs(ref[k].t - double(got[k].t)) <= tol && dot(ref[k].n, got[k].n) > 0.99f;
      if (same && ref[k].kind == HitKind::BubbleWall) same = ref[k].bubble == int64_t(got[k].bubble);
    }
    if (same) {
      ++a.hits;
      continue;
    }
    int g = 0;
    if (k < ref.size())
      g = std::max(g, graze_at(r.o + r.d * float(ref[k].t), ref[k].n, ref[k].kind, ref[k].bubble));
    if (k < got.size()) g = std::max(g, graze_at(r.o + r.d * got[k].t, got[k].n, got[k].kind, int64_t(got[k].bubble)));
    // A ray starting within the surface error of the water surface: the start point's side
    // differs between the level set and the exact body.
    if (g == 0 && std::fabs(c.water.sdf(r.o)) < 2.0 * c.surface_error) g = 2;
    if (g == 0 && c.surface_error > 1e-5) {
      // Level set vs exact sphere: a ray passing within the surface error of the water
      // sphere's tangent hits one and not the other.
      const Vec3f oc = c.water.sphere_centers[0] - r.o;
      const float b = length(oc - r.d * dot(oc, r.d));
      if (std::fabs(double(b) - c.water.sphere_radii[0]) < 4.0 * c.surface_error) g = 1;
    }
    if (g == 0) {
      ++a.disagreements;
      if (a.disagreements <= 5) {
        ADD_FAILURE() << "ray o=(" << r.o.x << "," << r.o.y << "," << r.o.z << ") d=(" << r.d.x << "," << r.d.y << ","
                      << r.d.z << ") crossing " << k << ": oracle "
                      << (k < ref.size() ? int(ref[k].kind) : -1) << " t=" << (k < ref.size() ? ref[k].t : -1.0)
                      << " embree " << (k < got.size() ? int(got[k].kind) : -1)
                      << " t=" << (k < got.size() ? got[k].t : -1.0f);
      }
    } else {
      ++a.grazes;
      (g == 1 ? a.tangent : a.edge) += 1;
    }
    break;
  }
}

Agreement compare_random_rays(const CsgCase& c, int count, uint64_t seed) {
  const AnalyticCsg oracle(c.water, c.frame.bubbles);
  const EmbreeCsgScene scene(c.frame, c.options);
  Pcg32 rng(seed);
  Agreement a;
  for (int i = 0; i < count; ++i) compare_ray(c, oracle, scene, random_ray(rng, c.frame), a);
  return a;
}

void check_against_oracle(const CsgCase& c, uint64_t seed, const char* name, int64_t max_grazes) {
  const Agreement a = compare_random_rays(c, 100000, seed);
  std::printf("%s: rays %lld crossings agreed %lld grazes %lld (tangent %lld, edge %lld) disagreements %lld\n", name,
              (long long)a.rays, (long long)a.hits, (long long)a.grazes, (long long)a.tangent, (long long)a.edge,
              (long long)a.disagreements);
  EXPECT_EQ(a.disagreements, 0);
  EXPECT_GT(a.hits, 100000);  // ~1.2-1.5 crossings per ray on average
  EXPECT_LT(a.grazes, max_grazes);
}

TEST(EmbreeCsgScene, PlaneWaterCrossingsMatchIntervalOracleExactly) {
  // phi linear: the interpolated surface is the plane (both interpolations reproduce
  // linear fields); every crossing must match to float tolerance; only tangent/edge
  // grazes may differ, on < 0.1 % of rays.
  check_against_oracle(plane_case(32, SurfaceInterpolation::Tricubic), 1, "plane tricubic", 100);
  check_against_oracle(plane_case(32, SurfaceInterpolation::Trilinear), 1, "plane trilinear", 100);
}

TEST(EmbreeCsgScene, SphereWaterCrossingsMatchIntervalOracleWithinInterpolationError) {
  // Within the interpolation's own surface error bound (CsgCase::surface_error); grazes
  // < 1 % of rays.
  check_against_oracle(sphere_case(64, SurfaceInterpolation::Tricubic), 2, "sphere tricubic", 1000);
  check_against_oracle(sphere_case(64, SurfaceInterpolation::Trilinear), 2, "sphere trilinear", 1000);
}

TEST(EmbreeCsgScene, InsideWaterAgreesWithEveryCrossingAlongARay) {
  // Filter consistency: the surface search, the bubble-wall filter's inside-water test
  // and inside_water() use one reconstruction, so along any ray inside_water() is
  // constant between consecutive accepted crossings (probed at each gap's midpoint) and
  // each crossing goes the way its normal says (dot(n, d) < 0: into the water). Hits at
  // |cos| < 0.02 (tangent grazes) and gaps under 1e-5 m (rounding) are not probed.
  for (SurfaceInterpolation interp : {SurfaceInterpolation::Tricubic, SurfaceInterpolation::Trilinear}) {
    const CsgCase c = sphere_case(48, interp);
    const EmbreeCsgScene s(c.frame, c.options);
    Pcg32 rng(77);
    int64_t checked = 0, bad = 0;
    for (int n = 0; n < 20000; ++n) {
      const Ray r = random_ray(rng, c.frame);
      const std::vector<Hit> h = all_hits(s, r);
      for (std::size_t k = 0; k < h.size(); ++k) {
        const float c0 = dot(h[k].n, r.d);
        if (std::fabs(c0) < 0.02f) continue;
        const float tb = k == 0 ? 0.0f : h[k - 1].t, ta = k + 1 < h.size() ? h[k + 1].t : r.tfar;
        if (h[k].t - tb < 1e-5f || ta - h[k].t < 1e-5f) continue;
        const bool before = s.inside_water(r.o + r.d * (0.5f * (tb + h[k].t)));
        const bool after = s.inside_water(r.o + r.d * (0.5f * (h[k].t + ta)));
        ++checked;
        if (before != (c0 > 0.0f) || after != (c0 < 0.0f)) {
          if (++bad <= 5)
            ADD_FAILURE() << "interp " << int(interp) << " ray " << n << " hit " << k << " kind " << int(h[k].kind)
                          << " t " << h[k].t << " cos " << c0 << " before " << before << " after " << after;
        }
      }
    }
    std::printf("interp %d: crossings probed %lld inconsistent %lld\n", int(interp), (long long)checked, (long long)bad);
    EXPECT_EQ(bad, 0);
    EXPECT_GT(checked, 20000);
  }
}

RenderFrame pool(float surface_y, int res = 32) {
  AnalyticWater w;
  w.has_plane = true;
  w.below_y = surface_y;
  RenderFrame f;
  f.water = sample_water(w, res);
  return f;
}

TEST(EmbreeCsgScene, OverlappingBubblesFormOneCavity) {
  RenderFrame f = pool(0.81f);
  f.add_bubble({0.40f, 0.4f, 0.5f}, 0.08f);
  f.add_bubble({0.50f, 0.4f, 0.5f}, 0.08f);
  const EmbreeCsgScene s(f);
  Ray r;
  r.o = Vec3f(0.1f, 0.4f, 0.5f);
  r.d = Vec3f(1, 0, 0);
  r.tfar = 0.85f;  // stay inside the lattice
  const std::vector<Hit> h = all_hits(s, r);
  // Enter the cavity at bubble 0's front (x = 0.32), leave at bubble 1's back (x = 0.58);
  // the interior walls at x = 0.42 and 0.48 are inside the other bubble.
  ASSERT_EQ(h.size(), 2u);
  EXPECT_EQ(h[0].kind, HitKind::BubbleWall);
  EXPECT_EQ(h[0].bubble, 0u);
  EXPECT_NEAR(h[0].t, 0.22f, 1e-6f);
  EXPECT_NEAR(h[0].n.x, 1.0f, 1e-6f);  // into the bubble = out of the water
  EXPECT_EQ(h[1].kind, HitKind::BubbleWall);
  EXPECT_EQ(h[1].bubble, 1u);
  EXPECT_NEAR(h[1].t, 0.48f, 1e-6f);
  EXPECT_NEAR(h[1].n.x, -1.0f, 1e-6f);
}

TEST(EmbreeCsgScene, SurfaceCrossingBubbleOpensTheSurface) {
  RenderFrame f = pool(0.5137f);
  f.add_bubble({0.5f, 0.5137f, 0.5f}, 0.1f);
  const EmbreeCsgScene s(f);
  // Through the opening: no flat surface, the first hit is the cavity's floor (the lower
  // half of the sphere, reached from the air above), its normal pointing up into the air.
  for (float x : {0.5f, 0.55f, 0.59f}) {
    Ray r;
    r.o = Vec3f(x, 0.95f, 0.5f);
    r.d = Vec3f(0, -1, 0);
    const Hit h = s.intersect(r);
    const float dy = std::sqrt(0.01f - (x - 0.5f) * (x - 0.5f));
    EXPECT_EQ(h.kind, HitKind::BubbleWall) << x;
    EXPECT_NEAR(h.t, 0.95f - (0.5137f - dy), 2e-6f) << x;
    EXPECT_GT(h.n.y, 0.0f);
  }
  // Beside the opening: the flat surface.
  Ray r;
  r.o = Vec3f(0.65f, 0.95f, 0.5f);
  r.d = Vec3f(0, -1, 0);
  const Hit h = s.intersect(r);
  EXPECT_EQ(h.kind, HitKind::WaterSurface);
  EXPECT_NEAR(h.t, 0.95f - 0.5137f, 1e-6f);
  EXPECT_NEAR(h.n.y, 1.0f, 1e-5f);
}

TEST(EmbreeCsgScene, PoolIsClosedAtTheLatticeBoundary) {
  // A horizontal ray entering the pool through its side below the surface enters the
  // water at the first cell centre's plane (no water outside the lattice), normal -x.
  RenderFrame f = pool(0.5137f);  // 32 cells over [0, 1]
  f.add_bubble({0.5f / 32.0f, 0.3f, 0.5f}, 0.05f);  // a bubble opening the side wall
  const EmbreeCsgScene s(f);
  Ray r;
  r.o = Vec3f(-0.5f, 0.2f, 0.5f);
  r.d = Vec3f(1, 0, 0);
  Hit h = s.intersect(r);
  EXPECT_EQ(h.kind, HitKind::WaterSurface);
  EXPECT_NEAR(h.t, 0.5f + 0.5f / 32.0f, 1e-6f);
  EXPECT_NEAR(h.n.x, -1.0f, 1e-6f);
  r.tnear = h.t + 1e-5f;
  h = s.intersect(r);
  EXPECT_EQ(h.kind, HitKind::WaterSurface);
  EXPECT_NEAR(h.t, 1.5f - 0.5f / 32.0f, 1e-6f);
  EXPECT_NEAR(h.n.x, 1.0f, 1e-6f);
  // Through the bubble on the wall: the cap is open; the cavity's inner half is the wall.
  r.o = Vec3f(-0.5f, 0.3f, 0.5f);
  r.tnear = 0.0f;
  h = s.intersect(r);
  EXPECT_EQ(h.kind, HitKind::BubbleWall);
  EXPECT_NEAR(h.t, 0.5f + 0.5f / 32.0f + 0.05f, 1e-6f);
}

TEST(EmbreeCsgScene, BubbleInAirIsInvisible) {
  RenderFrame f = pool(0.5137f);
  f.add_bubble({0.5f, 0.75f, 0.5f}, 0.1f);
  const EmbreeCsgScene s(f);
  Ray r;
  r.o = Vec3f(0.5f, 0.95f, 0.5f);
  r.d = Vec3f(0, -1, 0);
  const Hit h = s.intersect(r);
  EXPECT_EQ(h.kind, HitKind::WaterSurface);
  EXPECT_NEAR(h.t, 0.95f - 0.5137f, 1e-6f);
  EXPECT_FALSE(s.occluded(Ray{r.o, r.d, 0.0f, 0.4f}));  // the bubble alone blocks nothing
  EXPECT_FALSE(s.inside_water(Vec3f(0.5f, 0.75f, 0.5f)));
}

TEST(EmbreeCsgScene, OcclusionFollowsTheSameRule) {
  const CsgCase c = plane_case(32);
  const EmbreeCsgScene s(c.frame);
  Pcg32 rng(9);
  int blocked = 0;
  for (int i = 0; i < 20000; ++i) {
    Ray r = random_ray(rng, c.frame);
    r.tfar *= rng.uniform(0.05f, 1.0f);  // shadow rays of any length
    const bool occ = s.occluded(r);
    ASSERT_EQ(occ, s.intersect(r).kind != HitKind::None) << i;
    blocked += occ;
  }
  EXPECT_GT(blocked, 2000);
  EXPECT_LT(blocked, 18000);
}

TEST(EmbreeCsgScene, InsideWaterMatchesOracleAwayFromSurfaces) {
  const CsgCase c = plane_case(32);
  const EmbreeCsgScene s(c.frame);
  const AnalyticCsg oracle(c.water, c.frame.bubbles);
  Pcg32 rng(4);
  int inside = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3f p(rng.uniform(0.05f, 0.95f), rng.uniform(0.05f, 0.95f), rng.uniform(0.05f, 0.95f));
    if (distance_to_other_surface(c.water, c.frame.bubbles, p, -1, false) < 1e-5) continue;
    ASSERT_EQ(s.inside_water(p), oracle.inside(p)) << i;
    inside += s.inside_water(p);
  }
  EXPECT_GT(inside, 5000);
  EXPECT_FALSE(s.inside_water(Vec3f(0.5f, 0.01f, 0.5f)));  // below the lowest cell centre: no water
}

TEST(EmbreeCsgScene, UpdateBubblesEqualsAFreshBuild) {
  CsgCase c = plane_case(32);
  EmbreeCsgScene updated(c.frame);
  // New bubble set of another size (the vector reallocates).
  RenderFrame next = c.frame;
  next.bubbles.clear();
  add_bubbles(next, c.water.below_y, 99);
  for (int i = 0; i < 500; ++i) next.add_bubble({0.5f + 0.0005f * i, 0.3f, 0.5f}, 0.004f);
  c.frame.bubbles = next.bubbles;
  updated.update_bubbles();
  EXPECT_EQ(updated.stats().bubbles, int64_t(next.bubble_count()));
  const EmbreeCsgScene fresh(next);
  Pcg32 rng(12);
  for (int i = 0; i < 20000; ++i) {
    const Ray r = random_ray(rng, next);
    const Hit a = updated.intersect(r), b = fresh.intersect(r);
    ASSERT_EQ(a.kind, b.kind) << i;
    ASSERT_EQ(a.t, b.t) << i;
    ASSERT_EQ(a.bubble, b.bubble) << i;
  }
  // And to no bubbles at all.
  c.frame.bubbles.clear();
  updated.update_bubbles();
  Ray r;
  r.o = Vec3f(0.5f, 0.95f, 0.5f);
  r.d = Vec3f(0, -1, 0);
  EXPECT_EQ(updated.intersect(r).kind, HitKind::WaterSurface);
}

TEST(EmbreeCsgScene, HitsAreDeterministicAcrossBuildsAndThreads) {
  const CsgCase c = sphere_case(48);  // tricubic, the default
  const EmbreeCsgScene s1(c.frame), s2(c.frame);
  Pcg32 rng(31);
  std::vector<Ray> rays(20000);
  for (auto& r : rays) r = random_ray(rng, c.frame);
  std::vector<Hit> serial(rays.size()), threaded(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i) serial[i] = s1.intersect(rays[i]);
  parallel_for(int64_t(rays.size()), [&](int64_t i) { threaded[std::size_t(i)] = s2.intersect(rays[std::size_t(i)]); });
  for (std::size_t i = 0; i < rays.size(); ++i) {
    ASSERT_EQ(serial[i].kind, threaded[i].kind) << i;
    ASSERT_EQ(serial[i].t, threaded[i].t) << i;
    ASSERT_EQ(serial[i].n, threaded[i].n) << i;
  }
  EXPECT_EQ(s1.stats().bricks, s2.stats().bricks);
}

TEST(EmbreeCsgScene, MeshHitsCarryIdsBarycentricsAndWoundNormal) {
  RenderFrame f;  // no water, no bubbles
  Mesh floor;
  floor.name = "floor";
  floor.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}};
  floor.triangles = {{0, 2, 1}, {0, 3, 2}};  // normal +y: (v1-v0)x(v2-v0) for (0,2,1) = (1,0,1)x(1,0,0)
  f.meshes.push_back(Mesh{});                // an empty mesh is skipped, indices keep
  f.meshes.push_back(floor);
  const EmbreeCsgScene s(f);
  EXPECT_EQ(s.stats().triangles, 2);
  Ray r;
  r.o = Vec3f(0.7f, 1.0f, 0.2f);
  r.d = Vec3f(0, -1, 0);
  const Hit h = s.intersect(r);
  ASSERT_EQ(h.kind, HitKind::Mesh);
  EXPECT_EQ(h.mesh, 1u);
  EXPECT_EQ(h.primitive, 0u);
  EXPECT_NEAR(h.t, 1.0f, 1e-6f);
  EXPECT_NEAR(h.n.y, 1.0f, 1e-6f);
  // Barycentrics: p = v0 + u (v1 - v0) + v (v2 - v0) with v0 = (0,0,0), v1 = (1,0,1), v2 = (1,0,0).
  const Vec3f p = floor.vertices[0] * (1 - h.u - h.v) + floor.vertices[2] * h.u + floor.vertices[1] * h.v;
  EXPECT_NEAR(p.x, 0.7f, 1e-5f);
  EXPECT_NEAR(p.z, 0.2f, 1e-5f);
  EXPECT_TRUE(s.occluded(r));
  EXPECT_FALSE(s.inside_water(Vec3f(0.5f)));
}

TEST(EmbreeCsgScene, RejectsTrianglesIndexingMissingVertices) {
  RenderFrame f;
  Mesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}};
  m.triangles = {{0, 1, 2}};
  f.meshes.push_back(m);
  EXPECT_THROW(EmbreeCsgScene{f}, InvariantError);
}

}  // namespace
}  // namespace bubbles::render
