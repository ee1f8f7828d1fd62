// SPH kernels (Müller, Charypar & Gross 2003): normalisation, gradients, support, symmetry.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include "sim/core/rng.h"
#include "sim/sph/kernels.h"

namespace bubbles {
namespace {

using RadialKernel = std::function<float(float r, float h)>;

struct NamedKernel {
  const char* name;
  RadialKernel w;
};

std::vector<NamedKernel> all_kernels() {
  return {{"poly6_r2", [](float r, float h) { return poly6_w_r2(r * r, h); }},
          {"poly6", poly6_w},
          {"spiky", spiky_w},
          {"viscosity", viscosity_w},
          {"cohesion_r2", [](float r, float h) { return cohesion_w_r2(r * r, h); }},
          {"cohesion", cohesion_w}};
}

// 4 pi int_0^h r^2 W(r) dr by the composite midpoint rule (never samples r = 0, where the
// viscosity kernel is singular, nor r = h, where the box kernel jumps).
double radial_integral(const RadialKernel& w, float h, int intervals) {
  const double dr = double(h) / intervals;
  double sum = 0;
  for (int n = 0; n < intervals; ++n) {
    const double r = (n + 0.5) * dr;
    sum += r * r * double(w(float(r), h));
  }
  return 4.0 * M_PI * sum * dr;
}

// int over the cube [-h, h]^3 of W(|x|) by the midpoint rule on cells^3 cells (even, so no
// sample hits the origin).
double cube_integral(const RadialKernel& w, float h, int cells) {
  const double d = 2.0 * h / cells;
  double sum = 0;
  for (int k = 0; k < cells; ++k)
    for (int j = 0; j < cells; ++j)
      for (int i = 0; i < cells; ++i) {
        const Vec3f p{float(-h + (i + 0.5) * d), float(-h + (j + 0.5) * d), float(-h + (k + 0.5) * d)};
        sum += double(w(length(p), h));
      }
  return sum * d * d * d;
}

class KernelAtScale : public ::testing::TestWithParam<float> {};

// h = 1 (scale-free) and h = 4 mm (a bubble's support at physical scale, where h^9 alone
// would be 2.6e-22: the q-form coefficients must keep float in range).
INSTANTIATE_TEST_SUITE_P(SupportRadius, KernelAtScale, ::testing::Values(1.0f, 0.004f));

TEST_P(KernelAtScale, EachIntegratesToOneRadially) {
  const float h = GetParam();
  for (const NamedKernel& k : all_kernels()) {
    // Midpoint rule, 20 000 intervals: truncation error (h^3/24 N^2) max|(r^2 W)''| is
    // ~1e-9 relative for these polynomials in r (viscosity: r^2 W is a polynomial too);
    // float evaluation of W contributes <= a few ulp (~3e-7) even if all errors align.
    // Measured |error| <= 6.6e-8.
    EXPECT_NEAR(radial_integral(k.w, h, 20000), 1.0, 2e-6) << k.name;
  }
}

TEST_P(KernelAtScale, EachIntegratesToOneOverA3dGrid) {
  const float h = GetParam();
  for (const NamedKernel& k : all_kernels()) {
    // Midpoint rule on 160^3 cells of the cube around the ball (cell d = h/80). poly6 and
    // spiky vanish with their first two derivatives at r = h, so the rule is far better
    // than its nominal O(d^2) (measured |error| <= 8.3e-8). The viscosity kernel's 1/r
    // singularity and the box kernel's jump at r = h leave O(d^2)-sized errors: measured
    // 1.5e-4 and 1.1e-4. Tolerances: 1e-6 and 1e-3 (margin ~10x).
    const std::string name = k.name;
    const bool rough = name == "viscosity" || name.rfind("cohesion", 0) == 0;
    EXPECT_NEAR(cube_integral(k.w, h, 160), 1.0, rough ? 1e-3 : 1e-6) << k.name;
  }
}

TEST(Kernels, PeakValuesMatchTheFormulas) {
  // Centre values straight from Müller et al. 2003, eqs. (20)-(21), and the box constant.
  const float h = 0.5f;
  EXPECT_FLOAT_EQ(poly6_w_r2(0.0f, h), float(315.0 / (64.0 * M_PI * std::pow(0.5, 3))));
  EXPECT_FLOAT_EQ(spiky_w(0.0f, h), float(15.0 / (M_PI * std::pow(0.5, 3))));
  EXPECT_FLOAT_EQ(cohesion_w(0.0f, h), float(3.0 / (4.0 * M_PI * std::pow(0.5, 3))));
  EXPECT_FLOAT_EQ(viscosity_laplacian(0.0f, h), float(45.0 / (M_PI * std::pow(0.5, 5))));
  // A value inside: W = 315/(64 pi h^9)(h^2 - r^2)^3 at r = 0.2, h = 0.5, computed in double.
  EXPECT_FLOAT_EQ(poly6_w(0.2f, h), float(315.0 / (64.0 * M_PI * std::pow(0.5, 9)) * std::pow(0.25 - 0.04, 3)));
  EXPECT_FLOAT_EQ(viscosity_w(0.2f, h),
                  float(15.0 / (2 * M_PI * 0.125) * (-0.008 / 0.25 + 0.04 / 0.25 + 0.5 / 0.4 - 1.0)));
  EXPECT_TRUE(std::isinf(viscosity_w(0.0f, h)));
}

TEST(Kernels, VanishOutsideTheSupport) {
  const float h = 0.01f;
  for (float r : {h, 1.0001f * h, 2.0f * h, 1e3f * h, std::numeric_limits<float>::infinity()}) {
    EXPECT_EQ(poly6_w(r, h), 0.0f) << r;
    EXPECT_EQ(poly6_w_r2(r * r, h), 0.0f) << r;
    EXPECT_EQ(spiky_w(r, h), 0.0f) << r;
    EXPECT_EQ(viscosity_w(r, h), 0.0f) << r;
    EXPECT_EQ(viscosity_laplacian(r, h), 0.0f) << r;
    EXPECT_EQ(cohesion_w(r, h), 0.0f) << r;
    const Vec3f v{r * 0.6f, -r * 0.8f, 0.0f};
    EXPECT_EQ(spiky_grad(v, h), Vec3f{}) << r;
    EXPECT_EQ(poly6_grad(v, h), Vec3f{}) << r;
  }
  // Just inside, every kernel is positive (none is cut off early).
  const float in = 0.999f * h;
  EXPECT_GT(poly6_w(in, h), 0.0f);
  EXPECT_GT(spiky_w(in, h), 0.0f);
  EXPECT_GT(viscosity_w(in, h), 0.0f);
  EXPECT_GT(viscosity_laplacian(in, h), 0.0f);
  EXPECT_GT(cohesion_w(in, h), 0.0f);
}

TEST(Kernels, AreSymmetricAndGradientsAntisymmetric) {
  // W(x_i - x_j) = W(x_j - x_i) and grad_i W = -grad_j W, bit for bit (negation is exact),
  // which is what makes pair forces sum to zero.
  Pcg32 rng(11);
  const float h = 0.02f;
  for (int n = 0; n < 1000; ++n) {
    const Vec3f v{rng.uniform(-h, h), rng.uniform(-h, h), rng.uniform(-h, h)};
    EXPECT_EQ(poly6_w_r2(dot(v, v), h), poly6_w_r2(dot(-v, -v), h));
    EXPECT_EQ(spiky_w(length(v), h), spiky_w(length(-v), h));
    EXPECT_EQ(spiky_grad(-v, h), -spiky_grad(v, h));
    EXPECT_EQ(poly6_grad(-v, h), -poly6_grad(v, h));
  }
  EXPECT_EQ(spiky_grad(Vec3f{}, h), Vec3f{});  // undefined direction at r = 0 -> zero
}

// Central difference of a scalar field f at p along every axis, with step d (m). The
// denominator is the float difference actually taken.
Vec3f central_gradient(const std::function<float(Vec3f)>& f, Vec3f p, float d) {
  Vec3f g;
  for (int a = 0; a < 3; ++a) {
    Vec3f hi = p, lo = p;
    hi[a] += d;
    lo[a] -= d;
    g[a] = float((double(f(hi)) - double(f(lo))) / (double(hi[a]) - double(lo[a])));
  }
  return g;
}

TEST_P(KernelAtScale, GradientsMatchCentralDifferences) {
  const float h = GetParam();
  Pcg32 rng(5);
  const float d = 1e-3f * h;
  // Scale of the gradients: |grad W| <= 45/(pi h^4) (spiky at r -> 0).
  const float scale = 45.0f / kPiF / (h * h * h * h);
  for (int n = 0; n < 500; ++n) {
    // Directions uniform on the sphere, r in [0.05 h, 0.95 h] (both sides of the step inside).
    Vec3f dir;
    do dir = {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    while (dot(dir, dir) > 1.0f || dot(dir, dir) < 1e-4f);
    const Vec3f p = normalize(dir) * (h * rng.uniform(0.05f, 0.95f));
    // Truncation error (d^2/6) W''' ~ 1e-6 relative; float round-off eps W / d ~ 1e-4 of
    // the gradient scale. So 1e-3 relative plus 2e-4 of the scale (measured worst: 0.11 of
    // that bound).
    const Vec3f gs = spiky_grad(p, h);
    const Vec3f fs = central_gradient([&](Vec3f x) { return spiky_w(length(x), h); }, p, d);
    EXPECT_LE(length(gs - fs), 1e-3f * length(gs) + 2e-4f * scale) << "spiky at r/h = " << length(p) / h;
    const Vec3f gp = poly6_grad(p, h);
    const Vec3f fp = central_gradient([&](Vec3f x) { return poly6_w_r2(dot(x, x), h); }, p, d);
    EXPECT_LE(length(gp - fp), 1e-3f * length(gp) + 2e-4f * scale) << "poly6 at r/h = " << length(p) / h;
    // The gradient points from i towards j: against r_vec = x_i - x_j.
    EXPECT_LT(dot(gs, p), 0.0f);
    EXPECT_LT(dot(gp, p), 0.0f);
  }
}

TEST_P(KernelAtScale, ViscosityLaplacianMatchesFiniteDifferences) {
  const float h = GetParam();
  Pcg32 rng(9);
  const float d = 5e-3f * h;
  const float scale = 45.0f / kPiF / (h * h * h * h * h);  // lap W at r = 0
  for (int n = 0; n < 200; ++n) {
    Vec3f dir;
    do dir = {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    while (dot(dir, dir) > 1.0f || dot(dir, dir) < 1e-4f);
    // r >= 0.3 h: the 1/r term's fourth derivative (~24/q^5) keeps the truncation error
    // (d^2/12) W'''' below ~2e-3 of the scale; round-off eps W / d^2 ~ 5e-3 of it.
    // Measured worst: 5.8e-3 of the scale; tolerance 1.5e-2.
    const Vec3f p = normalize(dir) * (h * rng.uniform(0.3f, 0.95f));
    double lap = 0;
    const double w0 = viscosity_w(length(p), h);
    for (int a = 0; a < 3; ++a) {
      Vec3f hi = p, lo = p;
      hi[a] += d;
      lo[a] -= d;
      // Three-point second difference on the float steps actually taken (a != b by an ulp).
      const double a_step = double(hi[a]) - double(p[a]), b_step = double(p[a]) - double(lo[a]);
      const double up = (double(viscosity_w(length(hi), h)) - w0) / a_step;
      const double down = (w0 - double(viscosity_w(length(lo), h))) / b_step;
      lap += 2.0 * (up - down) / (a_step + b_step);
    }
    EXPECT_NEAR(lap, viscosity_laplacian(length(p), h), 1.5e-2 * scale) << "r/h = " << length(p) / h;
  }
}

}  // namespace
}  // namespace bubbles
