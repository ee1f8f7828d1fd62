// Grid <-> bubble transfers (Hong et al. 2008, §3.3): interpolation of u and curl u at the
// bubbles, and the transpose spreading of their reaction impulses onto the MAC faces.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <cfloat>
#include <cmath>
#include <limits>
#include <vector>
#include "sim/core/rng.h"
#include "sim/sph/grid_transfer.h"

namespace bubbles {
namespace {

GridDesc make_grid(Vec3i res, float dx, Vec3f origin) {
  GridDesc g;
  g.res = res;
  g.dx = dx;
  g.origin = origin;
  return g;
}

// Face values u_a = (A x + b)_a at each face centre (m/s); returns max |u|.
float fill_linear(const GridDesc& g, MacVelocity& u, const float (&A)[3][3], Vec3f b) {
  u.resize(g);
  float umax = 0.0f;
  for (int a = 0; a < 3; ++a) {
    const Vec3i n = g.face_res(a);
    for (int k = 0; k < n.z; ++k)
      for (int j = 0; j < n.y; ++j)
        for (int i = 0; i < n.x; ++i) {
          const Vec3f x = g.face_center(a, i, j, k);
          const float v = A[a][0] * x.x + A[a][1] * x.y + A[a][2] * x.z + b[a];
          u[a](i, j, k) = v;
          umax = std::max(umax, std::fabs(v));
        }
  }
  return umax;
}

void fill_random(const GridDesc& g, MacVelocity& u, uint64_t seed) {
  u.resize(g);
  Pcg32 rng(seed);
  for (int a = 0; a < 3; ++a)
    for (size_t n = 0; n < u[a].count(); ++n) u[a][n] = rng.uniform(-1.0f, 1.0f);
}

// n bubbles uniform in the box [lo, hi] (world m).
BubbleParticles random_bubbles(int n, Vec3f lo, Vec3f hi, uint64_t seed) {
  BubbleParticles p;
  Pcg32 rng(seed);
  for (int i = 0; i < n; ++i)
    p.add({rng.uniform(lo.x, hi.x), rng.uniform(lo.y, hi.y), rng.uniform(lo.z, hi.z)}, {}, 1e-3f, 1e-6f);
  return p;
}

std::vector<Vec3f> random_forces(size_t n, uint64_t seed, Vec3f bias = {}) {
  std::vector<Vec3f> f(n);
  Pcg32 rng(seed);
  for (auto& v : f) v = Vec3f(rng.uniform(-1.0f, 1.0f), rng.uniform(-1.0f, 1.0f), rng.uniform(-1.0f, 1.0f)) + bias;
  return f;
}

// Sum over faces of axis a of the accumulated impulse (N s), in double.
double face_sum(const ReactionAccumulator& acc, int a) {
  double s = 0.0;
  for (double v : acc.face_impulse(a)) s += v;
  return s;
}

// Interpolation points: inside the domain and well outside it (clamped).
const GridDesc kGrid3 = make_grid({12, 10, 8}, 0.1f, {-0.3f, 0.2f, 0.1f});
const GridDesc kSlab = make_grid({16, 12, 1}, 0.05f, {0.0f, 0.0f, 0.0f});

TEST(FaceStencil, ReproducesSampleFaceInsideAndOutside) {
  // The spreading uses face_stencil; it must pick the same faces and weights as the
  // interpolation. Oracle: sample_face. Tolerance: both are trilinear blends of values in
  // [-1, 1] computed in float, so they agree to a few float epsilons.
  for (const GridDesc& g : {kGrid3, kSlab}) {
    MacVelocity u;
    fill_random(g, u, 7);
    const Vec3f lo = g.origin - Vec3f(0.5f), hi = g.origin + g.extent() + Vec3f(0.5f);
    const BubbleParticles p = random_bubbles(2000, lo, hi, 11);
    for (size_t n = 0; n < p.size(); ++n)
      for (int a = 0; a < 3; ++a) {
        const FaceStencil s = face_stencil(g, a, p.position(n));
        double v = 0.0, wsum = 0.0;
        for (int c = 0; c < 8; ++c) {
          v += s.weight(c) * double(u[a](s.corner(c)));
          wsum += s.weight(c);
        }
        EXPECT_NEAR(v, sample_face(g, u[a], a, p.position(n)), 8 * FLT_EPSILON);
        EXPECT_NEAR(wsum, 1.0, 1e-12);  // weights are a partition of unity (double)
      }
  }
}

TEST(FaceStencil, EveryComponentLiesWithinOneCellOfTheBase) {
  // The deterministic scatter runs tiles (of >= 2 cells) of one colour in parallel; that is
  // race free only if every face any component's stencil touches lies within
  // base + {-1,0,1}^3, where
  // base_b = the lower index of component b's stencil along b. Adversarial positions:
  // cell faces and centres +- a few ulps, the domain border, far outside, NaN.
  for (const GridDesc& g : {kGrid3, kSlab}) {
    std::vector<float> coords[3];
    for (int b = 0; b < 3; ++b) {
      for (int m = -2; m <= 2 * g.res[b] + 2; ++m) {
        const float x = g.origin[b] + 0.5f * float(m) * g.dx;
        float lo = x, hi = x;
        for (int u = 0; u < 3; ++u) {
          lo = std::nextafter(lo, -1e30f), hi = std::nextafter(hi, 1e30f);
          coords[b].push_back(lo), coords[b].push_back(hi);
        }
        coords[b].push_back(x);
      }
      coords[b].push_back(-1e30f), coords[b].push_back(1e30f);
      coords[b].push_back(std::numeric_limits<float>::quiet_NaN());
    }
    Pcg32 rng(13);
    for (int trial = 0; trial < 20000; ++trial) {
      const Vec3f p{coords[0][rng.next_u32() % coords[0].size()], coords[1][rng.next_u32() % coords[1].size()],
                    coords[2][rng.next_u32() % coords[2].size()]};
      const FaceStencil st[3] = {face_stencil(g, 0, p), face_stencil(g, 1, p), face_stencil(g, 2, p)};
      const Vec3i base{st[0].i[0], st[1].j[0], st[2].k[0]};
      for (int a = 0; a < 3; ++a)
        for (int c = 0; c < 8; ++c) {
          const Vec3i q = st[a].corner(c);
          for (int b = 0; b < 3; ++b) {
            ASSERT_GE(q[b], base[b] - 1) << "component " << a << " axis " << b;
            ASSERT_LE(q[b], base[b] + 1) << "component " << a << " axis " << b;
          }
        }
    }
  }
}

TEST(InterpolateVelocity, ReproducesLinearFieldAndMatchesSampleVelocity) {
  // Trilinear interpolation is exact for linear fields wherever no clamping occurs: the
  // box between the outermost cell centres. Tolerance: float rounding of |u| <= umax.
  const float A[3][3] = {{0.3f, -1.1f, 0.7f}, {2.0f, 0.4f, -0.5f}, {-0.9f, 1.3f, 0.2f}};
  const Vec3f b{0.1f, -0.2f, 0.3f};
  MacVelocity u;
  const float umax = fill_linear(kGrid3, u, A, b);
  const Vec3f lo = kGrid3.origin + Vec3f(0.5f * kGrid3.dx), hi = kGrid3.origin + kGrid3.extent() - Vec3f(0.5f * kGrid3.dx);
  const BubbleParticles p = random_bubbles(3000, lo, hi, 3);
  std::vector<Vec3f> u_at;
  interpolate_velocity(kGrid3, u, p, u_at);
  ASSERT_EQ(u_at.size(), p.size());
  for (size_t n = 0; n < p.size(); ++n) {
    const Vec3f x = p.position(n);
    EXPECT_TRUE(u_at[n] == sample_velocity(kGrid3, u, x));
    for (int a = 0; a < 3; ++a)
      EXPECT_NEAR(u_at[n][a], A[a][0] * x.x + A[a][1] * x.y + A[a][2] * x.z + b[a], 16 * FLT_EPSILON * umax);
  }
}

TEST(InterpolateVelocity, OutsideDomainClampsToNearestBoxPoint) {
  // A point outside samples as its projection onto the domain box (constant extension);
  // a NaN position clamps to the lowest faces instead of reading out of bounds.
  MacVelocity u;
  fill_random(kGrid3, u, 5);
  BubbleParticles p;
  const Vec3f lo = kGrid3.origin, hi = kGrid3.origin + kGrid3.extent();
  const std::vector<Vec3f> far = {{-10.0f, 0.5f, 0.4f}, {5.0f, 50.0f, -3.0f}, {0.0f, 0.3f, 9.0f}, {-1e30f, 1e30f, -1e30f}};
  for (const Vec3f& x : far) p.add(x, {}, 1e-3f, 1e-6f);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  p.add({nan, nan, nan}, {}, 1e-3f, 1e-6f);
  std::vector<Vec3f> u_at;
  interpolate_velocity(kGrid3, u, p, u_at);
  for (size_t n = 0; n < far.size(); ++n) {
    const Vec3f clamped = vmin(vmax(far[n], lo), hi);
    const Vec3f ref = sample_velocity(kGrid3, u, clamped);
    // The projected point's cell coordinate res - 0.5 carries a few ulps of rounding (of
    // ~12), i.e. ~1e-6 cells, times a face difference <= 2: 1e-5 is a safe bound.
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(u_at[n][a], ref[a], 1e-5) << n;
  }
  for (int a = 0; a < 3; ++a) EXPECT_EQ(u_at.back()[a], u[a](0, 0, 0));
}

// curl of u = A x + b is (A21 - A12, A02 - A20, A10 - A01) (rows = components).
Vec3f curl_of(const float (&A)[3][3]) { return {A[2][1] - A[1][2], A[0][2] - A[2][0], A[1][0] - A[0][1]}; }

TEST(Vorticity, RigidRotationGivesTwiceOmega3D) {
  // u = Omega x (x - x0) + U0: curl u = 2 Omega. Central (and one-sided border)
  // differences of the face-averaged field are exact for linear fields, so every cell,
  // border cells included, must match. Tolerance: face values carry float rounding
  // eps*umax; a difference divided by dx amplifies that to ~4 eps umax / dx.
  const Vec3f Om{0.7f, -1.3f, 2.1f}, x0{0.2f, 0.6f, 0.5f}, U0{0.05f, -0.1f, 0.2f};
  // Omega x (x - x0) as a matrix acting on x, plus a constant.
  const float A[3][3] = {{0.0f, -Om.z, Om.y}, {Om.z, 0.0f, -Om.x}, {-Om.y, Om.x, 0.0f}};
  const Vec3f b = U0 - cross(Om, x0);
  MacVelocity u;
  const float umax = fill_linear(kGrid3, u, A, b);
  const float tol = 16 * FLT_EPSILON * umax / kGrid3.dx;
  std::array<Array3f, 3> omega;
  compute_vorticity(kGrid3, u, omega);
  for (int a = 0; a < 3; ++a) ASSERT_EQ(omega[a].size(), kGrid3.res);
  for (int k = 0; k < kGrid3.res.z; ++k)
    for (int j = 0; j < kGrid3.res.y; ++j)
      for (int i = 0; i < kGrid3.res.x; ++i)
        for (int a = 0; a < 3; ++a) ASSERT_NEAR(omega[a](i, j, k), 2.0f * Om[a], tol) << i << " " << j << " " << k;
  // And at bubbles anywhere, outside the domain included (constant field).
  const BubbleParticles p = random_bubbles(500, kGrid3.origin - Vec3f(0.3f), kGrid3.origin + kGrid3.extent() + Vec3f(0.3f), 9);
  std::vector<Vec3f> w_at;
  interpolate_vorticity(kGrid3, omega, p, w_at);
  ASSERT_EQ(w_at.size(), p.size());
  for (size_t n = 0; n < p.size(); ++n)
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(w_at[n][a], 2.0f * Om[a], tol);
}

TEST(Vorticity, GeneralLinearFieldGivesItsCurl) {
  // A non-rotational linear field (strain + rotation) checks each derivative's sign.
  const float A[3][3] = {{0.3f, -1.1f, 0.7f}, {2.0f, 0.4f, -0.5f}, {-0.9f, 1.3f, 0.2f}};
  MacVelocity u;
  const float umax = fill_linear(kGrid3, u, A, {0.1f, 0.2f, -0.3f});
  std::array<Array3f, 3> omega;
  compute_vorticity(kGrid3, u, omega);
  const Vec3f ref = curl_of(A);
  for (int a = 0; a < 3; ++a)
    for (size_t n = 0; n < omega[a].count(); ++n) ASSERT_NEAR(omega[a][n], ref[a], 16 * FLT_EPSILON * umax / kGrid3.dx);
}

TEST(Vorticity, SlabHasOnlyOmegaZ) {
  // Slab (res.z == 1): 2-D flow, omega = (0, 0, dv/dx - du/dy). Rigid rotation about z
  // plus a w that varies in x and y, which a 3-D curl would turn into omega_x, omega_y.
  const float W = 1.7f;
  const float A[3][3] = {{0.0f, -W, 0.0f}, {W, 0.0f, 0.0f}, {0.8f, -0.6f, 0.0f}};
  MacVelocity u;
  const float umax = fill_linear(kSlab, u, A, {0.02f, -0.03f, 0.0f});
  std::array<Array3f, 3> omega;
  compute_vorticity(kSlab, u, omega);
  for (size_t n = 0; n < omega[2].count(); ++n) {
    EXPECT_EQ(omega[0][n], 0.0f);
    EXPECT_EQ(omega[1][n], 0.0f);
    ASSERT_NEAR(omega[2][n], 2.0f * W, 16 * FLT_EPSILON * umax / kSlab.dx);
  }
}

// <interp(u), J> over particles vs <u, spread(J)> over faces (both in double).
void expect_adjoint(const GridDesc& g, uint64_t seed) {
  MacVelocity u;
  fill_random(g, u, seed);
  const BubbleParticles p =
      random_bubbles(4000, g.origin - Vec3f(0.1f * g.dx), g.origin + g.extent() + Vec3f(0.1f * g.dx), seed + 1);
  const std::vector<Vec3f> F = random_forces(p.size(), seed + 2);
  const float dt = 0.01f;
  std::vector<Vec3f> u_at;
  interpolate_velocity(g, u, p, u_at);
  double lhs = 0.0, scale = 0.0;
  for (size_t n = 0; n < p.size(); ++n)
    for (int a = 0; a < 3; ++a) {
      const double j = double(F[n][a]) * dt;
      lhs += double(u_at[n][a]) * j;
      scale += std::fabs(j);
    }
  ReactionAccumulator acc(g, nullptr);
  acc.add_impulses(p, F, dt);
  double rhs = 0.0;
  for (int a = 0; a < 3; ++a)
    for (size_t n = 0; n < u[a].count(); ++n) rhs += double(u[a][n]) * acc.face_impulse(a)[n];
  // |u| <= 1; each interpolated value carries ~6 float epsilons of rounding, so the two
  // sides differ by at most ~6 eps * sum |J|; 1e-6 * sum |J| leaves margin.
  EXPECT_NEAR(lhs, rhs, 1e-6 * scale);
  EXPECT_GT(std::fabs(lhs), 1e-3 * scale);  // the test is not trivially 0 == 0
}

TEST(ReactionAccumulator, SpreadingIsTransposeOfInterpolation) {
  expect_adjoint(kGrid3, 21);
  expect_adjoint(kSlab, 31);
}

// A closed box with a 4^3-cell obstacle inside.
SolidBoundary box_with_obstacle(const GridDesc& g) {
  SolidBoundary s;
  s.solid.resize(g.res, 0);
  for (int k = 2; k < 6; ++k)
    for (int j = 3; j < 7; ++j)
      for (int i = 4; i < 8; ++i) s.solid(i, j, k) = 1;
  return s;
}

TEST(ReactionAccumulator, ConservesImpulseNextToWallsAndObstacles) {
  // Sum over faces of a_f rho dx^3 dt_grid equals the particles' total impulse, with
  // blocked faces receiving nothing. Particles everywhere outside the obstacle, on the
  // walls, and outside the domain (clamped onto the walls). Tolerance 1e-6 relative:
  // each a_f is rounded to float (6e-8) and the forces are biased, so no cancellation.
  const GridDesc& g = kGrid3;
  const SolidBoundary solid = box_with_obstacle(g);
  BubbleParticles p = random_bubbles(6000, g.origin - Vec3f(0.05f), g.origin + g.extent() + Vec3f(0.05f), 41);
  {
    std::vector<uint8_t> inside(p.size(), 0);
    for (size_t n = 0; n < p.size(); ++n) {
      const Vec3f c = (p.position(n) - g.origin) / g.dx;
      const Vec3i q{int(std::floor(c.x)), int(std::floor(c.y)), int(std::floor(c.z))};
      inside[n] = solid.solid.inside(q.x, q.y, q.z) && solid.cell_solid(q.x, q.y, q.z);
    }
    p.remove_if(inside);
  }
  p.add(g.origin, {}, 1e-3f, 1e-6f);                 // on a corner
  p.add(g.origin + g.extent(), {}, 1e-3f, 1e-6f);    // on the opposite corner
  const std::vector<Vec3f> F = random_forces(p.size(), 43, {0.3f, -0.4f, 0.5f});
  ReactionAccumulator acc(g, &solid);
  acc.add_impulses(p, F, 0.002f);
  for (int a = 0; a < 3; ++a) EXPECT_EQ(acc.dropped_impulse()[size_t(a)], 0.0);

  const float rho = 998.0f, dt_grid = 0.004f;
  MacVelocity accel(g);
  accel.fill(0.0f);
  acc.apply_to(accel, dt_grid, rho);
  for (int a = 0; a < 3; ++a) {
    const Vec3i n = g.face_res(a);
    double sum = 0.0;
    for (int k = 0; k < n.z; ++k)
      for (int j = 0; j < n.y; ++j)
        for (int i = 0; i < n.x; ++i) {
          if (solid.face_blocked(g, a, i, j, k)) {
            ASSERT_EQ(accel[a](i, j, k), 0.0f) << a << " " << i << " " << j << " " << k;
          }
          sum += double(accel[a](i, j, k)) * rho * double(g.cell_volume()) * dt_grid;
        }
    const double ref = acc.particle_impulse()[size_t(a)];
    EXPECT_NEAR(face_sum(acc, a), ref, 1e-12 * std::fabs(ref));
    EXPECT_NEAR(sum, ref, 1e-6 * std::fabs(ref));
  }
}

TEST(ReactionAccumulator, ReportsImpulseDroppedInsideObstacle) {
  // Every stencil face of a bubble deep inside the obstacle is blocked: its impulse is
  // dropped and reported; the others still arrive. Sums of float*float in double: exact
  // up to double rounding.
  const GridDesc& g = kGrid3;
  const SolidBoundary solid = box_with_obstacle(g);
  BubbleParticles p;
  p.add(g.cell_center(5, 4, 3) + Vec3f(0.3f * g.dx), {}, 1e-3f, 1e-6f);  // inside
  p.add(g.cell_center(1, 1, 1), {}, 1e-3f, 1e-6f);                       // in water
  const std::vector<Vec3f> F = {{1.0f, -2.0f, 3.0f}, {0.5f, 0.25f, -0.75f}};
  ReactionAccumulator acc(g, &solid);
  acc.add_impulses(p, F, 0.5f);
  for (int a = 0; a < 3; ++a) {
    EXPECT_DOUBLE_EQ(acc.dropped_impulse()[size_t(a)], 0.5 * F[0][a]);
    EXPECT_DOUBLE_EQ(acc.particle_impulse()[size_t(a)], 0.5 * (F[0][a] + F[1][a]));
    EXPECT_NEAR(face_sum(acc, a), 0.5 * F[1][a], 1e-15);
  }
}

TEST(ReactionAccumulator, SubstepsEqualOneAddOfSummedImpulse) {
  // Four substeps with different forces and dt vs one add of the summed impulse (dt = 1).
  // Forces are multiples of 1/8 and dt powers of two, so the summed impulse is exact in
  // float; the two accumulations then differ only by double rounding (1e-12 relative).
  const GridDesc& g = kGrid3;
  const SolidBoundary solid = box_with_obstacle(g);
  BubbleParticles p = random_bubbles(3000, g.origin, g.origin + g.extent(), 51);
  const float dts[4] = {0.25f, 0.125f, 0.0625f, 0.5f};
  std::vector<Vec3f> total(p.size());
  ReactionAccumulator sub(g, &solid), once(g, &solid);
  Pcg32 rng(53);
  for (float dt : dts) {
    std::vector<Vec3f> F(p.size());
    for (size_t n = 0; n < p.size(); ++n) {
      for (int a = 0; a < 3; ++a) F[n][a] = float(int(rng.uniform(-64.0f, 64.0f))) / 8.0f;
      total[n] += F[n] * dt;
    }
    sub.add_impulses(p, F, dt);
  }
  once.add_impulses(p, total, 1.0f);
  for (int a = 0; a < 3; ++a) {
    double jmax = 0.0;
    for (double v : once.face_impulse(a)) jmax = std::max(jmax, std::fabs(v));
    for (size_t n = 0; n < once.face_impulse(a).size(); ++n)
      ASSERT_NEAR(sub.face_impulse(a)[n], once.face_impulse(a)[n], 1e-12 * jmax);
    EXPECT_DOUBLE_EQ(sub.particle_impulse()[size_t(a)], once.particle_impulse()[size_t(a)]);
  }
  // reset() starts a new grid step.
  sub.reset();
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(face_sum(sub, a), 0.0);
    EXPECT_EQ(sub.particle_impulse()[size_t(a)], 0.0);
  }
}

TEST(ReactionAccumulator, BitwiseIndependentOfThreadCountAndMatchesSerialOracle) {
  // Many bubbles, a third of them piled into one cell (contention), spread with 1 and
  // 2 threads: bitwise equal. Oracle: a serial loop over particles with the same
  // stencils (renormalised over unblocked faces); differs only by double rounding order.
  // The grid spans 5x5x3 scatter tiles, so every colour pass has several tiles.
  const GridDesc g = make_grid({40, 36, 20}, 0.025f, {-0.3f, 0.2f, 0.1f});
  const SolidBoundary solid = box_with_obstacle(g);
  BubbleParticles p = random_bubbles(20000, g.origin, g.origin + g.extent(), 61);
  {
    const BubbleParticles pile = random_bubbles(10000, g.cell_center(1, 1, 1) - Vec3f(0.4f * g.dx),
                                                g.cell_center(1, 1, 1) + Vec3f(0.4f * g.dx), 62);
    for (size_t n = 0; n < pile.size(); ++n) p.add(pile.position(n), {}, 1e-3f, 1e-6f);
  }
  const std::vector<Vec3f> F = random_forces(p.size(), 63);
  auto run = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
    ReactionAccumulator acc(g, &solid);
    acc.add_impulses(p, F, 0.01f);
    acc.add_impulses(p, F, 0.02f);
    return acc;
  };
  const ReactionAccumulator one = run(1), two = run(2);
  for (int a = 0; a < 3; ++a) EXPECT_TRUE(one.face_impulse(a) == two.face_impulse(a)) << "axis " << a;

  for (int a = 0; a < 3; ++a) {
    std::vector<double> ref(size_t(g.face_res(a).volume()), 0.0);
    const Vec3i fr = g.face_res(a);
    double jsum = 0.0;
    for (float dt : {0.01f, 0.02f})
      for (size_t n = 0; n < p.size(); ++n) {
        const FaceStencil s = face_stencil(g, a, p.position(n));
        // Weights over the unblocked faces; if those all weigh 0, equal shares; if all 8
        // faces are blocked (inside the obstacle), dropped.
        double w[8], open = 0.0;
        bool is_open[8];
        int n_open = 0;
        for (int c = 0; c < 8; ++c) {
          const Vec3i q = s.corner(c);
          is_open[c] = !solid.face_blocked(g, a, q.x, q.y, q.z);
          w[c] = s.weight(c);
          open += is_open[c] ? w[c] : 0.0;
          n_open += is_open[c] ? 1 : 0;
        }
        if (n_open == 0) continue;
        if (!(open > 0.0)) {
          for (int c = 0; c < 8; ++c) w[c] = 1.0;
          open = n_open;
        }
        const double j = double(F[n][a]) * dt;
        jsum += std::fabs(j);
        for (int c = 0; c < 8; ++c) {
          const Vec3i q = s.corner(c);
          if (is_open[c])
            ref[size_t(q.x) + size_t(fr.x) * (size_t(q.y) + size_t(fr.y) * size_t(q.z))] += j * w[c] / open;
        }
      }
    for (size_t n = 0; n < ref.size(); ++n) ASSERT_NEAR(one.face_impulse(a)[n], ref[n], 1e-12 * jsum);
  }
}

TEST(ReactionAccumulator, OutsideBubblesSpreadAsTheirClampedPosition) {
  // Open walls (no blocked face): a bubble outside the domain deposits exactly where the
  // same bubble projected onto the domain box would (up to the float rounding of the
  // projected point's stencil weights, < 1e-6 of the impulse).
  const GridDesc& g = kGrid3;
  SolidBoundary open;
  for (auto& w : open.walls) w = WallType::Open;
  const Vec3f lo = g.origin, hi = g.origin + g.extent();
  BubbleParticles out, proj;
  Pcg32 rng(71);
  for (int n = 0; n < 200; ++n) {
    const Vec3f x{rng.uniform(-2.0f, 2.0f), rng.uniform(-2.0f, 2.0f), rng.uniform(-2.0f, 2.0f)};
    out.add(x, {}, 1e-3f, 1e-6f);
    proj.add(vmin(vmax(x, lo), hi), {}, 1e-3f, 1e-6f);
  }
  const std::vector<Vec3f> F = random_forces(out.size(), 73);
  ReactionAccumulator a_out(g, &open), a_proj(g, &open);
  a_out.add_impulses(out, F, 1.0f);
  a_proj.add_impulses(proj, F, 1.0f);
  for (int a = 0; a < 3; ++a) {
    for (size_t n = 0; n < a_out.face_impulse(a).size(); ++n)
      ASSERT_NEAR(a_out.face_impulse(a)[n], a_proj.face_impulse(a)[n], 1e-6 * 200);
    EXPECT_NEAR(face_sum(a_out, a), a_out.particle_impulse()[size_t(a)], 1e-12 * 200);
  }
}

TEST(ReactionAccumulator, TwoPhaseFaceDensityConservesAndReportsEmptyFaces) {
  // a_f = J_f / (rho_f dx^3 dt) with a density per face; a_f is ADDED to what is there.
  // A face of density 0 receives nothing and its impulse is returned as unapplied.
  const GridDesc& g = kSlab;
  const BubbleParticles p = random_bubbles(1000, g.origin, g.origin + g.extent(), 81);
  const std::vector<Vec3f> F = random_forces(p.size(), 83, {0.5f, 0.5f, 0.0f});
  ReactionAccumulator acc(g, nullptr);
  acc.add_impulses(p, F, 0.01f);
  MacVelocity rho(g), accel(g);
  Pcg32 rng(85);
  for (int a = 0; a < 3; ++a)
    for (size_t n = 0; n < rho[a].count(); ++n) rho[a][n] = rng.uniform(1.0f, 1000.0f);
  // One zero-density face that does carry impulse.
  size_t zero_face = 0;
  while (acc.face_impulse(0)[zero_face] == 0.0) ++zero_face;
  rho[0][zero_face] = 0.0f;
  accel.fill(1.0f);
  const float dt_grid = 0.02f;
  const std::array<double, 3> unapplied = acc.apply_to(accel, dt_grid, rho);
  EXPECT_DOUBLE_EQ(unapplied[0], acc.face_impulse(0)[zero_face]);
  EXPECT_EQ(unapplied[1], 0.0);
  EXPECT_EQ(accel[0][zero_face], 1.0f);
  for (int a = 0; a < 2; ++a) {
    double sum = 0.0;
    for (size_t n = 0; n < accel[a].count(); ++n)
      sum += (double(accel[a][n]) - 1.0) * double(rho[a][n]) * double(g.cell_volume()) * dt_grid;
    // Tolerance: the "+= onto 1.0" costs float rounding relative to max(1, |a_f|) per face.
    double bound = 0.0;
    for (size_t n = 0; n < accel[a].count(); ++n)
      bound += 1.2e-7 * std::max(1.0, std::fabs(double(accel[a][n]))) * double(rho[a][n]) * g.cell_volume() * dt_grid;
    EXPECT_NEAR(sum, acc.particle_impulse()[size_t(a)] - unapplied[size_t(a)], bound);
  }
}

}  // namespace
}  // namespace bubbles
