// Frame building (render/scene/frame_builder.h): obstacle meshes closed, wound outward
// and within dx/20 of their shapes; the floor; the still frame's level set equal to the
// shapes' signed distance at cell centres; cloud bubbles in their box, radii in range,
// the same for the same seed; radii scaled; frames from a simulation state and a cache.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <utility>
#include "render/scene/frame_builder.h"
#include "sim/io/vdb_cache.h"
#include "sim/scene/scene_loader.h"
#include "sim/sph/bubble_particles.h"

namespace bubbles::render {
namespace {

// Domain 1 x 0.5 x 0.5 m, dx = 0.05 m; water box, water sphere, air sphere; three obstacles.
const std::string kScene =
    "[domain]\nmin = [0, 0, 0]\nmax = [1, 0.5, 0.5]\ncells = 20\n"
    "[[water]]\nshape = \"box\"\nmin = [0.05, 0.02, 0.03]\nmax = [0.7, 0.3, 0.45]\n"
    "[[water]]\nshape = \"sphere\"\ncenter = [0.8, 0.35, 0.25]\nradius = 0.12\n"
    "[[air]]\nshape = \"sphere\"\ncenter = [0.3, 0.28, 0.2]\nradius = 0.07\n"
    "[[obstacle]]\nshape = \"box\"\nmin = [0.1, 0, 0.1]\nmax = [0.2, 0.15, 0.3]\n"
    "[[obstacle]]\nshape = \"sphere\"\ncenter = [0.5, 0.2, 0.25]\nradius = 0.1\n"
    "[[obstacle]]\nshape = \"capsule\"\na = [0.6, 0.1, 0.25]\nb = [0.8, 0.3, 0.3]\nradius = 0.05\n";

const std::string kStill =
    "[scene]\nseed = 11\n" + kScene +
    "[floor]\ny = -0.01\nalbedo = [0.2, 0.4, 0.6]\nchecker_size = 0.07\n"
    "[[bubble]]\ncenter = [0.3, 0.29, 0.25]\nradius = 0.02\n"
    "[[bubble]]\ncenter = [0.31, 0.29, 0.25]\nradius = 0.015\n"
    "[[bubble_cloud]]\nmin = [0.1, 0.05, 0.1]\nmax = [0.6, 0.25, 0.4]\ncount = 4000\n"
    "radius_min = 0.002\nradius_max = 0.006\n"
    "[[bubble_cloud]]\nmin = [0.7, 0.3, 0.2]\nmax = [0.9, 0.4, 0.3]\ncount = 500\n"
    "radius_min = 0.001\nradius_max = 0.001\n";

Vec3f face_normal(const Mesh& m, const Vec3i& t) {
  const Vec3f a = m.vertices[size_t(t.x)], b = m.vertices[size_t(t.y)], c = m.vertices[size_t(t.z)];
  return cross(b - a, c - a);
}

Vec3f face_centroid(const Mesh& m, const Vec3i& t) {
  return (m.vertices[size_t(t.x)] + m.vertices[size_t(t.y)] + m.vertices[size_t(t.z)]) / 3.0f;
}

// Signed volume (m^3) of a closed mesh: sum of v0 . (v1 x v2) / 6, in double.
double signed_volume(const Mesh& m) {
  double v = 0;
  for (const Vec3i& t : m.triangles) {
    const Vec3f a = m.vertices[size_t(t.x)], b = m.vertices[size_t(t.y)], c = m.vertices[size_t(t.z)];
    v += double(dot(a, cross(b, c))) / 6.0;
  }
  return v;
}

TEST(FrameBuilder, ObstacleMeshesAreClosedAndWoundOutward) {
  const Scene s = load_scene_text(kScene, "t.toml");
  const std::vector<Mesh> meshes = scene_meshes(s);
  ASSERT_EQ(meshes.size(), 3u);
  const double pi = 3.14159265358979323846;
  const double tol = s.domain.dx / 20.0;
  for (size_t n = 0; n < meshes.size(); ++n) {
    const Mesh& m = meshes[n];
    const Shape& sh = s.obstacles[n];
    EXPECT_EQ(m.name, "obstacle " + std::to_string(n));
    EXPECT_EQ(m.material, MeshMaterial::Diffuse);
    // Closed and consistently wound: every directed edge once, and its reverse once.
    std::map<std::pair<int, int>, int> edges;
    for (const Vec3i& t : m.triangles)
      for (int e = 0; e < 3; ++e) ++edges[{t[e], t[(e + 1) % 3]}];
    for (const auto& [e, count] : edges) {
      EXPECT_EQ(count, 1) << n;
      EXPECT_EQ(edges.count({e.second, e.first}), 1u) << n << ": open edge";
    }
    // Outward: positive volume, and each face normal points away from the centroid (the
    // shapes are convex).
    Vec3f centroid{};
    for (const Vec3f& v : m.vertices) centroid += v;
    centroid = centroid / float(m.vertices.size());
    for (const Vec3i& t : m.triangles) {
      const Vec3f nrm = face_normal(m, t);
      ASSERT_GT(length(nrm), 0.0f) << n << ": degenerate triangle";
      EXPECT_GT(dot(nrm, face_centroid(m, t) - centroid), 0.0f) << n;
    }
    const double vol = signed_volume(m);
    EXPECT_GT(vol, 0.0) << n;
    // Volume oracle: exact for the box; an inscribed sphere/capsule mesh lies between the
    // shape shrunk by the chord tolerance and the shape itself.
    const double r = sh.radius;
    auto capsule_volume = [&](double rr) { return pi * rr * rr * (4.0 / 3.0 * rr + double(length(sh.b - sh.a))); };
    if (sh.kind == Shape::Kind::Box) {
      const Vec3f e = sh.b - sh.a;
      EXPECT_NEAR(vol, double(e.x) * e.y * e.z, 1e-6 * double(e.x) * e.y * e.z);
    } else if (sh.kind == Shape::Kind::Sphere) {
      EXPECT_LE(vol, 4.0 / 3.0 * pi * r * r * r);
      EXPECT_GE(vol, 4.0 / 3.0 * pi * std::pow(r - tol, 3));
    } else {
      EXPECT_LE(vol, capsule_volume(r));
      EXPECT_GE(vol, capsule_volume(r - tol));
    }
  }
}

TEST(FrameBuilder, TessellatedObstaclesStayWithinATwentiethOfACell) {
  const Scene s = load_scene_text(kScene, "t.toml");
  const std::vector<Mesh> meshes = scene_meshes(s);
  const float tol = s.domain.dx / 20.0f;
  // Barycentric samples of each triangle: vertices, edge midpoints, centroid, and an 8 x 8
  // lattice (the worst point of a flat triangle on a sphere is its circumcentre, inside or
  // on an edge for the near-right triangles of a latitude-longitude grid).
  for (size_t n = 0; n < meshes.size(); ++n) {
    const Mesh& m = meshes[n];
    const Shape& sh = s.obstacles[n];
    float worst = 0, vertex_worst = 0;
    for (const Vec3f& v : m.vertices) vertex_worst = std::max(vertex_worst, std::fabs(sh.sdf(v)));
    for (const Vec3i& t : m.triangles) {
      const Vec3f a = m.vertices[size_t(t.x)], b = m.vertices[size_t(t.y)], c = m.vertices[size_t(t.z)];
      const int k = 8;
      for (int i = 0; i <= k; ++i)
        for (int j = 0; i + j <= k; ++j) {
          const float wa = float(i) / k, wb = float(j) / k;
          const Vec3f p = a * wa + b * wb + c * (1.0f - wa - wb);
          worst = std::max(worst, std::fabs(sh.sdf(p)));
        }
      worst = std::max(worst, std::fabs(sh.sdf(face_centroid(m, t))));
    }
    // Vertices lie on the surface (float rounding of ~0.5 m coordinates: 1e-6 m).
    EXPECT_LE(vertex_worst, 1e-6f) << n;
    if (sh.kind == Shape::Kind::Box) {
      EXPECT_LE(worst, 1e-6f) << "box faces are exact";
    } else {
      EXPECT_LT(worst, tol) << n;
      // And not wastefully fine: the error is within a factor 16 of the tolerance.
      EXPECT_GT(worst, tol / 16) << n;
    }
  }
}

TEST(FrameBuilder, FloorIsAnUpwardQuadUnderTheDomainWithTheScenesChecker) {
  const Scene s = load_scene_text(kStill, "t.toml");
  const std::vector<Mesh> meshes = scene_meshes(s);
  ASSERT_EQ(meshes.size(), 4u);  // three obstacles, then the floor
  const Mesh& f = meshes.back();
  EXPECT_EQ(f.name, "floor");
  ASSERT_EQ(f.triangles.size(), 2u);
  for (const Vec3i& t : f.triangles) {
    const Vec3f nrm = normalize(face_normal(f, t));
    EXPECT_NEAR(nrm.y, 1.0f, 1e-6f);
  }
  for (const Vec3f& v : f.vertices) EXPECT_EQ(v.y, -0.01f);
  // Covers the domain's footprint many times over (50 x the largest extent, 1 m).
  float lo_x = 1e9f, hi_x = -1e9f, lo_z = 1e9f, hi_z = -1e9f;
  for (const Vec3f& v : f.vertices) {
    lo_x = std::min(lo_x, v.x), hi_x = std::max(hi_x, v.x);
    lo_z = std::min(lo_z, v.z), hi_z = std::max(hi_z, v.z);
  }
  EXPECT_NEAR(hi_x - lo_x, 50.0f, 1e-4f);
  EXPECT_NEAR(hi_z - lo_z, 50.0f, 1e-4f);
  EXPECT_NEAR(0.5f * (lo_x + hi_x), 0.5f, 1e-5f);
  EXPECT_NEAR(0.5f * (lo_z + hi_z), 0.25f, 1e-5f);
  EXPECT_EQ(f.material, MeshMaterial::Diffuse);
  EXPECT_TRUE(f.checker);
  EXPECT_EQ(f.checker_size, 0.07f);
  EXPECT_EQ(f.albedo, Vec3f(0.2f, 0.4f, 0.6f));
}

TEST(FrameBuilder, RenderObstaclesFalseLeavesOnlyTheFloor) {
  const Scene s = load_scene_text(kStill + "[render]\nobstacles = false\n", "t.toml");
  const std::vector<Mesh> meshes = scene_meshes(s);
  ASSERT_EQ(meshes.size(), 1u);
  EXPECT_EQ(meshes[0].name, "floor");
  EXPECT_TRUE(scene_meshes(load_scene_text(kScene + "[render]\nobstacles = false\n", "t.toml")).empty());
}

TEST(FrameBuilder, StillFramePhiIsTheShapesSdfAtCellCentres) {
  const Scene s = load_scene_text(kStill, "t.toml");
  const RenderFrame f = still_frame(s);
  EXPECT_EQ(f.frame, 1);
  EXPECT_EQ(f.time, 0.0);
  const GridDesc& g = f.water.grid;
  EXPECT_EQ(g.res, s.domain.res);
  EXPECT_EQ(g.dx, s.domain.dx);
  EXPECT_EQ(g.origin, s.domain.min);
  ASSERT_EQ(f.water.phi.size(), s.domain.res);
  // Oracle, written out here from the scene text: max(min(box, sphere), -air sphere).
  const Vec3f blo(0.05f, 0.02f, 0.03f), bhi(0.7f, 0.3f, 0.45f);
  int inside = 0;
  for (int k = 0; k < g.res.z; ++k)
    for (int j = 0; j < g.res.y; ++j)
      for (int i = 0; i < g.res.x; ++i) {
        const Vec3f p = s.domain.min + Vec3f(float(i) + 0.5f, float(j) + 0.5f, float(k) + 0.5f) * s.domain.dx;
        const float box = Shape::box(blo, bhi).sdf(p);
        const float ball = length(p - Vec3f(0.8f, 0.35f, 0.25f)) - 0.12f;
        const float air = length(p - Vec3f(0.3f, 0.28f, 0.2f)) - 0.07f;
        const float want = std::max(std::min(box, ball), -air);
        ASSERT_NEAR(f.water.phi(i, j, k), want, 1e-6f) << i << " " << j << " " << k;
        inside += f.water.phi(i, j, k) < 0;
      }
  // Deep inside the box and away from the air: minus the distance to the nearest face.
  // Cell (2, 2, 8) centre (0.125, 0.125, 0.425): nearest face z = 0.45 at 0.025 m.
  EXPECT_NEAR(f.water.phi(2, 2, 8), -0.025f, 1e-6f);
  EXPECT_GT(inside, 0);
}

TEST(FrameBuilder, SceneWithoutWaterGivesAnEmptyLevelSet) {
  const std::string text =
      "[domain]\nmin = [0, 0, 0]\nmax = [1, 0.5, 0.5]\ncells = 20\n"
      "[[source]]\nshape = \"sphere\"\ncenter = [0.5, 0.4, 0.25]\nradius = 0.05\nvelocity = [0, -1, 0]\n";
  const RenderFrame f = still_frame(load_scene_text(text, "t.toml"));
  EXPECT_TRUE(f.water.empty());
  EXPECT_EQ(f.bubble_count(), 0u);
}

TEST(FrameBuilder, CloudBubblesLieInTheirBoxWithRadiiInRange) {
  const Scene s = load_scene_text(kStill, "t.toml");
  const RenderFrame f = still_frame(s);
  ASSERT_EQ(f.bubble_count(), 2u + 4000u + 500u);
  ASSERT_EQ(f.bubbles.size(), 4 * f.bubble_count());
  // The explicit bubbles first, in file order.
  EXPECT_EQ(f.bubbles[0], 0.3f);
  EXPECT_EQ(f.bubbles[3], 0.02f);
  EXPECT_EQ(f.bubbles[4], 0.31f);
  EXPECT_EQ(f.bubbles[7], 0.015f);
  size_t at = 2;
  for (const StillBubbleCloud& c : s.still.clouds) {
    double mean[3] = {0, 0, 0}, mean_r = 0;
    for (int64_t n = 0; n < c.count; ++n, ++at) {
      const float* b = &f.bubbles[4 * at];
      for (int a = 0; a < 3; ++a) {
        EXPECT_GE(b[a], c.min[a]);
        EXPECT_LT(b[a], c.max[a]);
        mean[a] += b[a];
      }
      EXPECT_GE(b[3], c.radius_min);
      EXPECT_LE(b[3], c.radius_max);
      mean_r += b[3];
    }
    // Uniform: the sample mean is within 5 standard errors (L / sqrt(12 N)) of the centre.
    for (int a = 0; a < 3; ++a) {
      const double len = c.max[a] - c.min[a];
      EXPECT_NEAR(mean[a] / double(c.count), 0.5 * (c.min[a] + c.max[a]), 5 * len / std::sqrt(12.0 * double(c.count)));
    }
    const double dr = c.radius_max - c.radius_min;
    EXPECT_NEAR(mean_r / double(c.count), 0.5 * (c.radius_min + c.radius_max),
                5 * dr / std::sqrt(12.0 * double(c.count)) + 1e-9);
  }
}

TEST(FrameBuilder, CloudsAreTheSameForTheSameSeedAndIndependentOfEachOther) {
  const Scene s = load_scene_text(kStill, "t.toml");
  const RenderFrame a = still_frame(s), b = still_frame(load_scene_text(kStill, "t.toml"));
  EXPECT_EQ(a.bubbles, b.bubbles);
  // Another seed: another cloud.
  std::string other = kStill;
  other.replace(other.find("seed = 11"), 9, "seed = 12");
  const RenderFrame c = still_frame(load_scene_text(other, "t.toml"));
  ASSERT_EQ(c.bubbles.size(), a.bubbles.size());
  EXPECT_NE(c.bubbles, a.bubbles);
  // Fewer bubbles in cloud 0 leave cloud 1 as it was (its own PCG32 stream).
  std::string fewer = kStill;
  fewer.replace(fewer.find("count = 4000"), 12, "count = 1000");
  const RenderFrame d = still_frame(load_scene_text(fewer, "t.toml"));
  ASSERT_EQ(d.bubble_count(), 2u + 1000u + 500u);
  const std::vector<float> tail_a(a.bubbles.end() - 4 * 500, a.bubbles.end());
  const std::vector<float> tail_d(d.bubbles.end() - 4 * 500, d.bubbles.end());
  EXPECT_EQ(tail_a, tail_d);
  // ... and cloud 0's first 1000 bubbles are the first 1000 of the longer cloud.
  EXPECT_TRUE(std::equal(d.bubbles.begin(), d.bubbles.begin() + 4 * 1002, a.bubbles.begin()));
}

TEST(FrameBuilder, BubbleRadiusScaleMultipliesEveryRadiusAndNoPosition) {
  const RenderFrame a = still_frame(load_scene_text(kStill, "t.toml"));
  const RenderFrame b = still_frame(load_scene_text(kStill + "[render]\nbubble_radius_scale = 2\n", "t.toml"));
  ASSERT_EQ(a.bubbles.size(), b.bubbles.size());
  for (size_t n = 0; n < a.bubbles.size(); ++n) {
    const float want = n % 4 == 3 ? 2.0f * a.bubbles[n] : a.bubbles[n];  // x2 is exact in float
    ASSERT_EQ(b.bubbles[n], want) << n;
  }
}

TEST(FrameBuilder, FrameFromStateCopiesPositionsAndScaledRadii) {
  const Scene s = load_scene_text(kScene + "[render]\nbubble_radius_scale = 1.5\n", "t.toml");
  BubbleParticles p;
  p.add(Vec3f(0.1f, 0.2f, 0.3f), Vec3f(1, 2, 3), 0.004f, 1e-9f);
  p.add(Vec3f(0.4f, 0.5f, 0.6f), Vec3f(0, 0, 0), 0.002f, 1e-9f);
  GridDesc g{Vec3i(3, 2, 1), 0.1f, Vec3f(0, 0, 0)};
  Array3f phi(g.res, 0.0f);
  for (size_t n = 0; n < phi.count(); ++n) phi[n] = float(n) - 2.5f;
  const RenderFrame f = frame_from_state(s, g, phi, &p, 7, 0.25);
  EXPECT_EQ(f.frame, 7);
  EXPECT_EQ(f.time, 0.25);
  EXPECT_EQ(f.water.grid.res, g.res);
  EXPECT_EQ(f.water.phi.vector(), phi.vector());
  const std::vector<float> want = {0.1f, 0.2f, 0.3f, 0.004f * 1.5f, 0.4f, 0.5f, 0.6f, 0.002f * 1.5f};
  EXPECT_EQ(f.bubbles, want);
  EXPECT_EQ(f.meshes.size(), 3u);
  EXPECT_EQ(frame_from_state(s, g, phi, nullptr, 1, 0.0).bubble_count(), 0u);
}

TEST(FrameBuilder, FrameFromCacheTakesTheCachedLevelSetAndTheScenesMeshes) {
  SurfaceFrame c;
  c.grid = GridDesc{Vec3i(2, 2, 2), 0.05f, Vec3f(1, 2, 3)};
  c.phi = Array3f(c.grid.res, -0.01f);
  c.meta.frame = 12;
  c.meta.time = 0.5;
  const RenderFrame f = frame_from_cache(c, nullptr);
  EXPECT_EQ(f.frame, 12);
  EXPECT_EQ(f.time, 0.5);
  EXPECT_EQ(f.water.grid.origin, Vec3f(1, 2, 3));
  EXPECT_EQ(f.water.phi.vector(), c.phi.vector());
  EXPECT_TRUE(f.meshes.empty());
  const Scene s = load_scene_text(kScene, "t.toml");
  EXPECT_EQ(frame_from_cache(c, &s).meshes.size(), 3u);
}

}  // namespace
}  // namespace bubbles::render
