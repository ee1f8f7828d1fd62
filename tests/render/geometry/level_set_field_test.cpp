// LevelSetField: the exact per-cell cubic root search and the brick decomposition,
// against brute-force oracles.
#include "render/geometry/level_set_field.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "render/geometry/embree_csg_scene.h"
#include "sim/core/rng.h"

namespace bubbles::render {
namespace {

WaterLevelSet random_field(int res, uint64_t seed) {
  WaterLevelSet w;
  w.grid.res = Vec3i(res, res, res);
  w.grid.dx = 0.1f;
  w.grid.origin = Vec3f(-0.3f, 0.2f, 0.1f);
  w.phi.resize(w.grid.res);
  Pcg32 rng(seed);
  for (std::size_t n = 0; n < w.phi.count(); ++n) w.phi[n] = rng.uniform(-1.0f, 1.0f);
  return w;
}

// Smallest accepted root over all bricks (what Embree's closest-hit traversal returns).
LevelSetRoot first_root_all(const LevelSetField& f, const std::vector<LevelSetBrick>& bricks, const Vec3f& o,
                            const Vec3f& d, double tnear, double tfar) {
  LevelSetRoot best;
  for (const auto& b : bricks) {
    const LevelSetRoot r = f.first_root(b, o, d, tnear, std::min(tfar, best.t), [](double) { return true; });
    if (r.t < best.t) best = r;
  }
  return best;
}

void check_first_root_against_dense_sampling(SurfaceInterpolation interp) {
  // Random noise field: many roots per cell, critical points inside cells. Oracle: dense
  // sampling of the interpolated phi along the ray (2e4 steps, far finer than a cell:
  // ~1e3 per cell, against at most 3 (trilinear) or 9 (tricubic) roots per cell segment).
  const WaterLevelSet w = random_field(12, 7);
  const LevelSetField f(w, kBrickCells, interp);
  const auto bricks = f.surface_bricks();
  Pcg32 rng(11);
  int found = 0;
  for (int n = 0; n < 300; ++n) {
    const Vec3f lo = w.grid.cell_center(0, 0, 0), hi = w.grid.cell_center(11, 11, 11);
    const Vec3f o(rng.uniform(lo.x, hi.x), rng.uniform(lo.y, hi.y), rng.uniform(lo.z, hi.z));
    Vec3f d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    d = normalize(d);
    const double tfar = 0.8;
    const LevelSetRoot root = first_root_all(f, bricks, o, d, 0.0, tfar);
    const double t = root.t;
    const double tend = std::isfinite(t) ? t : tfar;
    // No sign change of the sampled field before the reported root (beyond the root's
    // own 1e-6 m neighbourhood).
    const auto at = [&](double s) { return f.phi(Vec3f(o.x + float(s) * d.x, o.y + float(s) * d.y, o.z + float(s) * d.z)); };
    const bool neg0 = at(1e-6) < 0.0;
    const int steps = 20000;
    for (int s = 1; s <= steps; ++s) {
      const double ts = 1e-6 + (tend - 2e-6) * s / steps;
      if (std::isinf(at(ts))) break;  // left the lattice
      ASSERT_EQ(at(ts) < 0.0, neg0) << "ray " << n << " sign change at t=" << ts << " before root " << t;
    }
    if (std::isfinite(t) && root.cap_axis >= 0) {
      // Leaving the lattice from water: the point lies on the box face, in water.
      const Vec3f p = o + d * float(t);
      const float face = root.cap_side > 0 ? w.grid.cell_center(11, 11, 11)[root.cap_axis] : lo[root.cap_axis];
      EXPECT_NEAR(p[root.cap_axis], face, 1e-5f);
      EXPECT_LT(at(t - 1e-5), 0.0);
    } else if (std::isfinite(t)) {
      ++found;
      // |phi| at the root: phi varies by <= 2 per 0.1 m here (x 1.95, the tricubic's
      // weight bound), the root is refined to ~1e-9 relative in t, so |phi| is bounded by
      // float rounding of the point (~1e-6 m x 40 / m).
      EXPECT_LT(std::fabs(at(t)), 4e-5) << "ray " << n;
    }
  }
  EXPECT_GT(found, 200);  // the noise field is crossed by most rays
}

TEST(LevelSetField, FirstRootIsAZeroWithNoEarlierSignChange) {
  check_first_root_against_dense_sampling(SurfaceInterpolation::Trilinear);
}

TEST(LevelSetField, TricubicFirstRootIsAZeroWithNoEarlierSignChange) {
  check_first_root_against_dense_sampling(SurfaceInterpolation::Tricubic);
}

TEST(LevelSetField, BrickListMatchesBruteForceCellSignChanges) {
  // Brute force: a brick has a sign change iff one of its lattice cells has one (cells of
  // a brick share nodes, so a brick whose cells are all single-signed is single-signed).
  WaterLevelSet w;
  w.grid.res = Vec3i(37, 20, 29);  // partial bricks on every axis
  w.grid.dx = 0.05f;
  w.phi.resize(w.grid.res);
  for (int k = 0; k < 29; ++k)
    for (int j = 0; j < 20; ++j)
      for (int i = 0; i < 37; ++i) {
        const Vec3f p = w.grid.cell_center(i, j, k);
        w.phi(i, j, k) = std::min(length(p - Vec3f(0.6f, 0.5f, 0.7f)) - 0.3f, p.y - 0.2f);
      }
  const LevelSetField f(w, kBrickCells);
  const auto bricks = f.surface_bricks();
  int64_t brute = 0;
  const Vec3i nb((36 + 7) / 8, (19 + 7) / 8, (28 + 7) / 8);
  std::vector<char> mark(std::size_t(nb.volume()), 0);
  for (int k = 0; k < 28; ++k)
    for (int j = 0; j < 19; ++j)
      for (int i = 0; i < 36; ++i) {
        bool neg = false, pos = false;
        for (int c = 0; c < 8; ++c) {
          const float v = w.phi(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
          neg |= v < 0.0f, pos |= v >= 0.0f;
        }
        if (neg && pos) mark[std::size_t(i / 8 + nb.x * (j / 8 + nb.y * (k / 8)))] = 1;
      }
  // Caps: a water node on the lattice box marks every brick holding it.
  for (int k = 0; k < 29; ++k)
    for (int j = 0; j < 20; ++j)
      for (int i = 0; i < 37; ++i) {
        const bool boundary = i == 0 || j == 0 || k == 0 || i == 36 || j == 19 || k == 28;
        if (!boundary || !(w.phi(i, j, k) < 0.0f)) continue;
        for (int bk = std::max(0, (k - 1) / 8); bk <= std::min(nb.z - 1, k / 8); ++bk)
          for (int bj = std::max(0, (j - 1) / 8); bj <= std::min(nb.y - 1, j / 8); ++bj)
            for (int bi = std::max(0, (i - 1) / 8); bi <= std::min(nb.x - 1, i / 8); ++bi)
              mark[std::size_t(bi + nb.x * (bj + nb.y * bk))] = 1;
      }
  for (char m : mark) brute += m;
  EXPECT_EQ(int64_t(bricks.size()), brute);
  EXPECT_GT(brute, 0);
  // And the Embree scene has exactly these primitives.
  RenderFrame frame;
  frame.water = w;
  CsgSceneOptions trilinear;
  trilinear.interpolation = SurfaceInterpolation::Trilinear;
  EmbreeCsgScene scene(frame, trilinear);
  EXPECT_EQ(scene.stats().bricks, brute);
}

TEST(LevelSetField, NoWaterOutsideTheLattice) {
  WaterLevelSet w;
  w.grid.res = Vec3i(4, 4, 4);
  w.grid.dx = 1.0f;
  w.phi.resize(w.grid.res, -1.0f);  // all water
  const LevelSetField f(w, kBrickCells);
  EXPECT_LT(f.phi(Vec3f(2.0f)), 0.0);
  EXPECT_LT(f.phi(Vec3f(0.5f)), 0.0);         // first node (cell centre) is inside
  EXPECT_TRUE(std::isinf(f.phi(Vec3f(0.49f, 2.0f, 2.0f))));  // half a cell from the wall
  EXPECT_TRUE(std::isinf(f.phi(Vec3f(2.0f, 3.51f, 2.0f))));
}

TEST(LevelSetField, WaterIsClosedByCapsAtTheLatticeBox) {
  // All water (no sign change anywhere): the only surface is the lattice box itself.
  WaterLevelSet w;
  w.grid.res = Vec3i(20, 12, 12);
  w.grid.dx = 0.1f;
  w.phi.resize(w.grid.res, -0.5f);
  const LevelSetField f(w, kBrickCells);
  const auto bricks = f.surface_bricks();
  EXPECT_EQ(bricks.size(), 3u * 2u * 2u);  // every brick touches the box
  // Enter through x = 0.05 (the first cell centre), leave through x = 1.95.
  const Vec3f o(-1.0f, 0.6f, 0.6f), d(1, 0, 0);
  const LevelSetRoot in = first_root_all(f, bricks, o, d, 0.0, 10.0);
  EXPECT_NEAR(in.t, 1.05, 1e-6);
  EXPECT_EQ(in.cap_axis, 0);
  EXPECT_EQ(in.cap_side, -1);  // outward normal -x
  const LevelSetRoot out = first_root_all(f, bricks, o, d, in.t + 1e-6, 10.0);
  EXPECT_NEAR(out.t, 2.95, 1e-6);
  EXPECT_EQ(out.cap_axis, 0);
  EXPECT_EQ(out.cap_side, 1);
  EXPECT_FALSE(std::isfinite(first_root_all(f, bricks, o, d, out.t + 1e-6, 10.0).t));
}

void check_linear_field_exact(SurfaceInterpolation interp) {
  // phi = n.p - h is reproduced exactly by trilinear interpolation, and by the tricubic
  // everywhere (Catmull-Rom reproduces quadratics; the edge cells' linearly extrapolated
  // ghost nodes keep linear fields exact): root and gradient exact, edge cells included.
  WaterLevelSet w;
  w.grid.res = Vec3i(16, 16, 16);
  w.grid.dx = 1.0f / 16.0f;
  w.phi.resize(w.grid.res);
  const Vec3f nrm = normalize(Vec3f(0.3f, 1.0f, -0.2f));
  for (int k = 0; k < 16; ++k)
    for (int j = 0; j < 16; ++j)
      for (int i = 0; i < 16; ++i) w.phi(i, j, k) = dot(nrm, w.grid.cell_center(i, j, k)) - 0.52f;
  const LevelSetField f(w, kBrickCells, interp);
  const auto bricks = f.surface_bricks();
  Pcg32 rng(3);
  for (int n = 0; n < 200; ++n) {
    const Vec3f o(rng.uniform(0.1f, 0.9f), 0.95f, rng.uniform(0.1f, 0.9f));
    const Vec3f d = normalize(Vec3f(rng.uniform(-0.3f, 0.3f), -1.0f, rng.uniform(-0.3f, 0.3f)));
    const double t = first_root_all(f, bricks, o, d, 0.0, 10.0).t;
    const double exact = (0.52 - double(dot(nrm, o))) / double(dot(nrm, d));
    const Vec3f p = o + d * float(exact);
    if (p.x < 0.04f || p.x > 0.96f || p.z < 0.04f || p.z > 0.96f) continue;  // off the lattice
    // Float phi samples (~6e-8 m rounding) bound the root position.
    EXPECT_NEAR(t, exact, 1e-6) << n;
    const Vec3f g = normalize(f.gradient(o + d * float(t)));
    EXPECT_NEAR(dot(g, nrm), 1.0f, 1e-5f);
  }
}

TEST(LevelSetField, LinearFieldGivesExactRootAndNormal) { check_linear_field_exact(SurfaceInterpolation::Trilinear); }

TEST(LevelSetField, TricubicLinearFieldGivesExactRootAndNormalUpToTheEdge) {
  check_linear_field_exact(SurfaceInterpolation::Tricubic);
}

/// phi = q(p) at the cell centres of an n^3 lattice of spacing h from origin (0.1, 0.2, 0.3).
template <class Q>
WaterLevelSet sampled(int n, float h, Q&& q) {
  WaterLevelSet w;
  w.grid.res = Vec3i(n, n, n);
  w.grid.dx = h;
  w.grid.origin = Vec3f(0.1f, 0.2f, 0.3f);
  w.phi.resize(w.grid.res);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) w.phi(i, j, k) = float(q(w.grid.cell_center(i, j, k)));
  return w;
}

TEST(LevelSetField, TricubicReproducesQuadraticsAwayFromTheEdgeCells) {
  // Catmull-Rom (Keys a = -1/2) reproduces polynomials of degree <= 2 per axis exactly;
  // the tensor product reproduces any quadratic of x, y, z. Oracle: the quadratic itself
  // and its analytic gradient, at random points at least one cell from the lattice edge.
  // Tolerance: float samples (|q| <= 1: ~1e-7) times the weight bound 1.95.
  const auto q = [](const Vec3f& p) {
    const double x = p.x, y = p.y, z = p.z;
    return 0.3 * x * x - 0.5 * y * y + 0.2 * z * z + 0.4 * x * y - 0.3 * y * z + 0.1 * x * z + 0.2 * x - 0.1 * y + 0.05;
  };
  const auto grad_q = [](const Vec3f& p) {
    const double x = p.x, y = p.y, z = p.z;
    return Vec3f(float(0.6 * x + 0.4 * y + 0.1 * z + 0.2), float(-1.0 * y + 0.4 * x - 0.3 * z - 0.1),
                 float(0.4 * z - 0.3 * y + 0.1 * x));
  };
  const float h = 0.1f;
  const WaterLevelSet w = sampled(10, h, q);
  const LevelSetField f(w, kBrickCells, SurfaceInterpolation::Tricubic);
  Pcg32 rng(5);
  const Vec3f lo = w.grid.cell_center(1, 1, 1), hi = w.grid.cell_center(8, 8, 8);
  for (int n = 0; n < 2000; ++n) {
    const Vec3f p(rng.uniform(lo.x, hi.x), rng.uniform(lo.y, hi.y), rng.uniform(lo.z, hi.z));
    ASSERT_NEAR(f.phi(p), q(p), 5e-7) << n;
    const Vec3f g = f.gradient(p) / h;  // per lattice unit -> per m
    const Vec3f ge = grad_q(p);
    for (int a = 0; a < 3; ++a) ASSERT_NEAR(g[a], ge[a], 2e-5f) << n << " axis " << a;  // 1e-7 / h x 20
  }
  // Nodes are interpolated (Catmull-Rom is interpolating); the float node position is off
  // the lattice point by ~1e-7 cells (|grad| <= 1.5: 2e-7). Interior nodes: an edge node's
  // rounded position may fall outside the lattice box (+inf).
  for (int n = 0; n < 200; ++n) {
    const int i = 1 + int(rng.next_u32() % 8), j = 1 + int(rng.next_u32() % 8), k = 1 + int(rng.next_u32() % 8);
    ASSERT_NEAR(f.phi(w.grid.cell_center(i, j, k)), double(w.phi(i, j, k)), 3e-7);
  }
}

TEST(LevelSetField, TricubicErrorOnACubicIsThirdOrderInSpacing) {
  // Catmull-Rom does not reproduce cubics: on x^3 its error is h^3 e(X), e a fixed
  // polynomial of the local coordinate X (the y^2 z term is reproduced: quadratic times
  // linear). So at the same local coordinates, halving h divides the error by 8 exactly;
  // float samples (~2e-7) against errors of 1e-5..1e-4 allow 8 +- 0.5.
  const auto q = [](const Vec3f& p) { return double(p.x) * p.x * p.x + 0.5 * double(p.y) * p.y * p.z; };
  const WaterLevelSet a = sampled(12, 0.1f, q), b = sampled(22, 0.05f, q);
  const LevelSetField fa(a, kBrickCells, SurfaceInterpolation::Tricubic);
  const LevelSetField fb(b, kBrickCells, SurfaceInterpolation::Tricubic);
  Pcg32 rng(6);
  double ea = 0.0, eb = 0.0;
  for (int n = 0; n < 500; ++n) {
    const Vec3f X(rng.uniform(0.0f, 1.0f), rng.uniform(0.0f, 1.0f), rng.uniform(0.0f, 1.0f));
    const Vec3f pa = a.grid.cell_center(5, 5, 5) + X * 0.1f, pb = b.grid.cell_center(10, 10, 10) + X * 0.05f;
    ea = std::max(ea, std::fabs(fa.phi(pa) - q(pa)));
    eb = std::max(eb, std::fabs(fb.phi(pb) - q(pb)));
  }
  EXPECT_GT(ea, 1e-5);  // not reproduced
  EXPECT_NEAR(ea / eb, 8.0, 0.5) << ea << " " << eb;
}

TEST(LevelSetField, TricubicBricksAndCellMasksHoldEverySampledSignChange) {
  // Conservative culling: every lattice cell where dense samples of the tricubic (6^3
  // per cell) change sign must lie in a listed brick with its mask bit set, although the
  // tricubic may overshoot its nodes. Fields: noise (overshoots everywhere) and a
  // sphere's sdf.
  for (int field = 0; field < 2; ++field) {
    WaterLevelSet w = field == 0 ? random_field(12, 9) : sampled(21, 0.05f, [](const Vec3f& p) {
      return double(length(p - Vec3f(0.6f, 0.7f, 0.8f))) - 0.31;
    });
    const LevelSetField f(w, 4, SurfaceInterpolation::Tricubic);  // small bricks: many partial ones
    const auto bricks = f.surface_bricks();
    const Vec3i cells = f.nodes() - Vec3i(1, 1, 1);
    const Vec3f o = w.grid.cell_center(0, 0, 0);
    int64_t straddling = 0;
    for (int k = 0; k < cells.z; ++k)
      for (int j = 0; j < cells.y; ++j)
        for (int i = 0; i < cells.x; ++i) {
          bool neg = false, pos = false;
          for (int s = 0; s < 216; ++s) {
            const Vec3f X((s % 6) / 5.0f, ((s / 6) % 6) / 5.0f, (s / 36) / 5.0f);
            const Vec3f p = o + (Vec3f(float(i), float(j), float(k)) + X * 0.999f + Vec3f(0.0005f)) * w.grid.dx;
            const double v = f.phi(p);
            neg |= v < 0.0, pos |= v >= 0.0;
          }
          if (!(neg && pos)) continue;
          ++straddling;
          bool held = false;
          for (const auto& b : bricks) {
            if (i < b.lo.x || i >= b.hi.x || j < b.lo.y || j >= b.hi.y || k < b.lo.z || k >= b.hi.z) continue;
            const Vec3i n = b.hi - b.lo;
            const std::size_t bit = std::size_t((i - b.lo.x) + n.x * ((j - b.lo.y) + n.y * (k - b.lo.z)));
            held = (b.cell_mask.at(bit >> 6) >> (bit & 63)) & 1u;
          }
          ASSERT_TRUE(held) << "field " << field << " cell " << i << " " << j << " " << k;
        }
    EXPECT_GT(straddling, 100) << field;
  }
}

TEST(LevelSetField, InWaterMatchesThePhiSignAtEveryPoint) {
  // in_water(p) reads the precomputed sign classes where a cell's reconstruction keeps one
  // sign; the oracle is the full evaluation phi(p) < 0 (the answer must be identical, not
  // just close). Fields: noise (few decided cells), a sphere's sdf (most decided, whole
  // bricks), a plane with node values exactly 0 (bounds touching 0 stay undecided), on a
  // non-cubic lattice. Points: uniform over the box and a margin outside it, lattice
  // nodes and cell faces (integer lattice coordinates: which cell a point reads), and
  // points within 1e-9..1e-3 of the sphere's sampled zero set (phi of both signs, tiny).
  for (const SurfaceInterpolation interp : {SurfaceInterpolation::Tricubic, SurfaceInterpolation::Trilinear})
    for (int field = 0; field < 3; ++field)
      for (const int brick : {4, kBrickCells}) {
        WaterLevelSet w;
        if (field == 0) w = random_field(13, 21);
        if (field == 1) w = sampled(40, 0.025f, [](const Vec3f& p) { return double(length(p - Vec3f(0.6f, 0.7f, 0.8f))) - 0.31; });
        if (field == 2) {
          w.grid.res = Vec3i(19, 23, 17);
          w.grid.dx = 0.125f;
          w.phi.resize(w.grid.res);
          for (int k = 0; k < 17; ++k)
            for (int j = 0; j < 23; ++j)
              for (int i = 0; i < 19; ++i) w.phi(i, j, k) = 0.125f * float(j - 11);  // exact zeros at j = 11
        }
        const LevelSetField f(w, brick, interp);
        const Vec3f lo = w.grid.cell_center(0, 0, 0);
        const Vec3i nn = f.nodes();
        const Vec3f hi = w.grid.cell_center(nn.x - 1, nn.y - 1, nn.z - 1);
        const float pad = 0.5f * w.grid.dx;
        Pcg32 rng(uint64_t(100 + 10 * field + brick));
        int64_t water = 0, air = 0;
        const auto check = [&](const Vec3f& p, const char* what) {
          const bool ref = f.phi(p) < 0.0;
          (ref ? water : air) += 1;
          ASSERT_EQ(f.in_water(p), ref) << what << " field " << field << " brick " << brick << " p " << p.x << " " << p.y
                                        << " " << p.z << " phi " << f.phi(p);
        };
        for (int n = 0; n < 40000; ++n)
          check(Vec3f(rng.uniform(lo.x - pad, hi.x + pad), rng.uniform(lo.y - pad, hi.y + pad),
                      rng.uniform(lo.z - pad, hi.z + pad)),
                "uniform");
        for (int n = 0; n < 5000; ++n) {  // lattice nodes, and points on cell faces
          const Vec3i c(int(rng.next_u32() % uint32_t(nn.x)), int(rng.next_u32() % uint32_t(nn.y)),
                        int(rng.next_u32() % uint32_t(nn.z)));
          Vec3f p = w.grid.cell_center(c.x, c.y, c.z);
          const int a = int(rng.next_u32() % 4);
          if (a < 3) p[a] += rng.uniform(-1.0f, 1.0f) * w.grid.dx;
          check(p, "node/face");
        }
        if (field == 1) {
          for (int n = 0; n < 20000; ++n) {  // near the sampled zero set: bisect phi along a radius
            const Vec3f dir = normalize(Vec3f(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)));
            const Vec3f c(0.6f, 0.7f, 0.8f);
            double a = 0.2, b = 0.4;  // phi < 0 at a, > 0 at b
            for (int it = 0; it < 60; ++it) {
              const double m = 0.5 * (a + b);
              (f.phi(c + dir * float(m)) < 0.0 ? a : b) = m;
            }
            const double off = std::pow(10.0, rng.uniform(-9.0f, -3.0f)) * (rng.next_u32() % 2 ? 1.0 : -1.0);
            check(c + dir * float(a + off), "near zero");
            check(c + dir * float(a), "at zero (water side)");
            check(c + dir * float(b), "at zero (air side)");
          }
        }
        EXPECT_GT(water, 1000);
        EXPECT_GT(air, 1000);
      }
}

TEST(LevelSetField, SignClassesDecideWholeBricksAwayFromTheSurface) {
  // A sphere's sdf at res 64 in bricks of 8: only the bricks near the zero set keep per-cell
  // classes (1 byte per cell), so the classes hold far fewer bytes than one per cell.
  const WaterLevelSet w = sampled(64, 1.0f / 64.0f, [](const Vec3f& p) { return double(length(p - Vec3f(0.6f, 0.7f, 0.8f))) - 0.3; });
  const LevelSetField f(w, kBrickCells, SurfaceInterpolation::Tricubic);
  const std::size_t cells = 63u * 63u * 63u;
  EXPECT_GT(f.sign_class_bytes(), 0u);
  EXPECT_LT(f.sign_class_bytes(), cells / 2);
}

}  // namespace
}  // namespace bubbles::render
