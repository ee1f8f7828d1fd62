// The tests' AnalyticGeometry (tests/render/support): CSG hits and mesh hits combined by
// distance, against hand-computed values.
#include "tests/render/support/analytic_geometry.h"

#include <gtest/gtest.h>

namespace bubbles::render::testing {
namespace {

/// A water sphere (centre (0, 1, 0), radius 0.5) with one bubble (centre (0, 1, 0), r 0.1)
/// above a floor quad at y = 0 spanning [-2, 2]^2 (wound so its normal is +y).
AnalyticGeometry make_geometry() {
  AnalyticWater w;
  w.sphere_centers = {{0, 1, 0}};
  w.sphere_radii = {0.5f};
  Mesh floor;
  floor.name = "floor";
  floor.vertices = {{-2, 0, -2}, {2, 0, -2}, {2, 0, 2}, {-2, 0, 2}};
  floor.triangles = {{0, 2, 1}, {0, 3, 2}};
  return AnalyticGeometry(w, {0.0f, 1.0f, 0.0f, 0.1f}, {floor});
}

TEST(AnalyticGeometry, ClosestHitIsWaterThenBubbleThenFloor) {
  const AnalyticGeometry g = make_geometry();
  Ray r;
  r.o = {0, 3, 0};
  r.d = {0, -1, 0};
  Hit h = g.intersect(r);
  EXPECT_EQ(h.kind, HitKind::WaterSurface);
  EXPECT_NEAR(h.t, 1.5f, 1e-6f);
  EXPECT_NEAR(h.n.y, 1.0f, 1e-6f);
  r.tnear = 1.6f;  // inside the water: next is the bubble's top wall, normal into it (-y)
  h = g.intersect(r);
  EXPECT_EQ(h.kind, HitKind::BubbleWall);
  EXPECT_NEAR(h.t, 1.9f, 1e-6f);
  EXPECT_NEAR(h.n.y, -1.0f, 1e-6f);
  r.tnear = 2.6f;  // below the sphere: the floor at t = 3
  h = g.intersect(r);
  EXPECT_EQ(h.kind, HitKind::Mesh);
  EXPECT_NEAR(h.t, 3.0f, 1e-6f);
  EXPECT_NEAR(h.n.y, 1.0f, 1e-6f);
  EXPECT_TRUE(g.occluded(r));
  r.tfar = 2.9f;
  EXPECT_FALSE(g.occluded(r));
}

TEST(AnalyticGeometry, InsideWaterExcludesTheBubble) {
  const AnalyticGeometry g = make_geometry();
  EXPECT_TRUE(g.inside_water({0, 1.3f, 0}));
  EXPECT_FALSE(g.inside_water({0, 1.05f, 0}));
  EXPECT_FALSE(g.inside_water({0, 1.6f, 0}));
}

}  // namespace
}  // namespace bubbles::render::testing
