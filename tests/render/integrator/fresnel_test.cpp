// Interface optics of the water-minus-bubbles solid (validation-data.md section 8): the
// Fresnel formula, the reflected fraction measured by tracing rays at a flat water surface
// through the integrator's interface sampling, and the total-internal-reflection share of
// a bubble's disk seen from within water, measured by tracing parallel rays.
#include <gtest/gtest.h>

#include <cmath>

#include "render/integrator/dielectric.h"
#include "render/integrator/path_tracer.h"
#include "sim/core/rng.h"
#include "tests/render/support/analytic_geometry.h"

namespace bubbles::render {
namespace {

using testing::AnalyticGeometry;
constexpr float kIor = 1.333f;

TEST(Fresnel, NormalIncidenceIsR0OfTheFormula) {
  // R0 = ((n - 1) / (n + 1))^2 = 0.0204 for n = 1.333 (validation-data.md section 8); the
  // same from either side.
  const float r0 = sqr((kIor - 1.0f) / (kIor + 1.0f));
  EXPECT_NEAR(r0, 0.0204f, 5e-5f);
  EXPECT_NEAR(fresnel_dielectric(1.0f, kIor), r0, 1e-6f);
  EXPECT_NEAR(fresnel_dielectric(1.0f, 1.0f / kIor), r0, 1e-6f);
}

TEST(Fresnel, TotalInternalReflectionBeyondTheCriticalAngle) {
  // Critical angle inside water asin(1 / 1.333) = 48.6 degrees.
  const float crit = std::asin(1.0f / kIor);
  EXPECT_NEAR(crit * 180.0f / 3.14159265f, 48.6f, 0.05f);
  EXPECT_EQ(fresnel_dielectric(std::cos(crit + 1e-3f), 1.0f / kIor), 1.0f);
  EXPECT_LT(fresnel_dielectric(std::cos(crit - 1e-3f), 1.0f / kIor), 1.0f);
  EXPECT_NEAR(fresnel_dielectric(0.0f, kIor), 1.0f, 1e-6f);  // grazing from air
}

TEST(Fresnel, IsReciprocalAndVanishesForPAtBrewster) {
  // Reciprocity: R(theta_i, n) = R(theta_t, 1/n) with Snell's law between them.
  for (float deg = 5.0f; deg < 89.0f; deg += 7.0f) {
    const float ti = deg * 3.14159265f / 180.0f;
    const float tt = std::asin(std::sin(ti) / kIor);
    EXPECT_NEAR(fresnel_dielectric(std::cos(ti), kIor), fresnel_dielectric(std::cos(tt), 1.0f / kIor), 2e-6f);
  }
  // At Brewster's angle tan(theta_B) = n the p part is zero: R = rs^2 / 2 with
  // rs = (cos_i - n cos_t) / (cos_i + n cos_t).
  const float tb = std::atan(kIor);
  const float ci = std::cos(tb), ct = std::cos(std::asin(std::sin(tb) / kIor));
  EXPECT_NEAR(fresnel_dielectric(ci, kIor), 0.5f * sqr((ci - kIor * ct) / (ci + kIor * ct)), 1e-6f);
}

/// A pool of water below y = 0.
AnalyticGeometry pool() {
  AnalyticWater w;
  w.has_plane = true;
  w.below_y = 0.0f;
  return AnalyticGeometry(w, std::vector<float>{});
}

/// Fraction of N rays, aimed at the pool surface along d from the side `from_above`,
/// that the integrator's interface sampling reflects.
double traced_reflected_fraction(const Vec3f& d, bool from_above, int n, uint64_t seed) {
  const AnalyticGeometry g = pool();
  Pcg32 rng(seed);
  int reflected = 0;
  for (int k = 0; k < n; ++k) {
    Ray r;
    r.d = d;
    r.o = Vec3f(rng.uniform(-1.0f, 1.0f), 0.0f, rng.uniform(-1.0f, 1.0f)) - d * 0.5f;
    const Hit h = g.intersect(r);
    EXPECT_EQ(h.kind, HitKind::WaterSurface);
    EXPECT_EQ(g.inside_water(r.o), !from_above);
    const InterfaceSample s = sample_water_interface(r.d, h.n, kIor, 0.0f, rng.uniform(), rng.uniform(), rng.uniform());
    EXPECT_TRUE(s.valid);
    if (!s.transmitted) {
      ++reflected;
      EXPECT_NEAR(s.d.y, -d.y, 1e-5f);  // mirror direction
    } else {
      // Snell: n1 sin1 = n2 sin2, sin = |horizontal component|.
      const float sin_i = std::sqrt(d.x * d.x + d.z * d.z), sin_t = std::sqrt(s.d.x * s.d.x + s.d.z * s.d.z);
      EXPECT_NEAR(from_above ? sin_i : kIor * sin_i, from_above ? kIor * sin_t : sin_t, 1e-5f);
    }
  }
  return double(reflected) / n;
}

TEST(Fresnel, TracedReflectanceAtAFlatSurfaceMatchesFormula) {
  // Bernoulli(R) count over N rays: standard error sqrt(R (1 - R) / N); 3 sigma.
  const int n = 200000;
  const double r0 = fresnel_dielectric(1.0f, kIor);  // 0.0204
  const double sigma0 = std::sqrt(r0 * (1 - r0) / n);
  EXPECT_NEAR(traced_reflected_fraction({0, -1, 0}, true, n, 1), r0, 3 * sigma0);  // air -> water
  EXPECT_NEAR(traced_reflected_fraction({0, 1, 0}, false, n, 2), r0, 3 * sigma0);  // water -> air
  // 60 degrees from air: R from the formula (0.0588).
  const Vec3f d60(std::sin(1.0471976f), -std::cos(1.0471976f), 0.0f);
  const double r60 = fresnel_dielectric(0.5f, kIor);
  EXPECT_NEAR(traced_reflected_fraction(d60, true, n, 3), r60, 3 * std::sqrt(r60 * (1 - r60) / n));
}

TEST(Fresnel, TotalInternalReflectionCoversAFractionOfABubbleDisk) {
  // A bubble (r = 0.1 m) inside a water sphere, hit by parallel rays from within water on a
  // regular 1000 x 1000 grid over its projected square. TIR where the impact parameter
  // rho > r / n: the share 1 - 1/n^2 = 0.437 of the disk (validation-data.md section 8).
  // The grid counts cells by their centre: the miscounted cells lie along the two circles
  // rho = r and rho = r / n, about 2 pi (1 + 1/n) 1000 / 2 / 4 of ~785 000, i.e. a relative
  // error < 2e-3 of the fraction, and they cancel on average; tolerance 2e-3.
  AnalyticWater w;
  w.sphere_centers = {{0, 0, 0}};
  w.sphere_radii = {1.0f};
  const float rb = 0.1f;
  const AnalyticGeometry g(w, {0.0f, 0.0f, 0.0f, rb});
  const int n = 1000;
  int64_t on_disk = 0, tir = 0, tir_traced = 0;
  Pcg32 rng(5);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const float x = rb * (2.0f * (float(i) + 0.5f) / n - 1.0f), y = rb * (2.0f * (float(j) + 0.5f) / n - 1.0f);
      Ray r;
      r.o = {x, y, -0.5f};
      r.d = {0, 0, 1};
      ASSERT_TRUE(g.inside_water(r.o));
      const Hit h = g.intersect(r);
      if (h.kind != HitKind::BubbleWall) continue;
      ++on_disk;
      // From water into the bubble: eta = n_air / n_water.
      if (fresnel_dielectric(std::abs(dot(r.d, h.n)), 1.0f / kIor) == 1.0f) ++tir;
      // The sampler reflects under TIR whatever the uniform: u0 just below 1 transmits
      // every non-TIR ray (F < 0.999 on this grid except within ~1e-4 rad of critical).
      const InterfaceSample s = sample_water_interface(r.d, h.n, kIor, 0.0f, 0.999f, rng.uniform(), rng.uniform());
      if (!s.transmitted) ++tir_traced;
    }
  const double expect = 1.0 - 1.0 / (double(kIor) * kIor);  // 0.4372
  EXPECT_NEAR(expect, 0.437, 5e-4);
  EXPECT_NEAR(double(on_disk) / (double(n) * n), 3.14159265 / 4, 2e-3);
  EXPECT_NEAR(double(tir) / double(on_disk), expect, 2e-3);
  EXPECT_NEAR(double(tir_traced) / double(on_disk), expect, 2e-3);
}

TEST(GgxInterface, SmallRoughnessApproachesTheSmoothInterface) {
  // alpha = 1e-4: the microfacet normal tilts by tan(theta_m) = alpha sqrt(u / (1 - u)),
  // beyond 0.015 rad (direction error > 1e-3) only for u > 1 - 4e-5, so all but ~0.004 %
  // of samples (we allow 0.1 %) are mirror / straight through with weight within 1e-3 of
  // 1 (times the radiance scaling 1/n^2 when transmitted); the reflected fraction is R0
  // within the Bernoulli 3 sigma.
  Pcg32 rng(9);
  const int n = 100000;
  int refl = 0, off = 0;
  for (int k = 0; k < n; ++k) {
    const InterfaceSample s =
        sample_water_interface({0, -1, 0}, {0, 1, 0}, kIor, 1e-4f, rng.uniform(), rng.uniform(), rng.uniform());
    ASSERT_TRUE(s.valid);
    refl += !s.transmitted;
    const float w = s.transmitted ? s.weight * kIor * kIor : s.weight;
    off += std::abs(std::abs(s.d.y) - 1.0f) > 1e-3f || std::abs(w - 1.0f) > 1e-3f;
  }
  EXPECT_LE(off, n / 1000);
  const double r0 = fresnel_dielectric(1.0f, kIor);
  EXPECT_NEAR(double(refl) / n, r0, 3 * std::sqrt(r0 * (1 - r0) / n));
}

TEST(GgxInterface, MeanReflectionWeightMatchesNumericalAlbedo) {
  // Oracle: the directional albedo of the rough *reflection* lobe, integral over o of
  // F(i.h) D(h) G(i,o) / (4 |i.n|) d omega_o, evaluated by brute-force quadrature over the
  // hemisphere. The sampler's estimate of the same quantity is mean(weight * [reflected]).
  // At 40 degrees from air with alpha = 0.3 this is a few percent; tolerance 4 sigma of the
  // Monte Carlo estimate (computed from the samples) plus 1 % quadrature error.
  const float alpha = 0.3f, th = 40.0f * 3.14159265f / 180.0f;
  const Vec3f d(std::sin(th), -std::cos(th), 0.0f), nrm(0, 1, 0), i = -d;
  Pcg32 rng(12);
  const int n = 400000;
  double sum = 0, sum2 = 0;
  for (int k = 0; k < n; ++k) {
    const InterfaceSample s = sample_water_interface(d, nrm, kIor, alpha, rng.uniform(), rng.uniform(), rng.uniform());
    const double v = (s.valid && !s.transmitted) ? s.weight : 0.0;
    sum += v;
    sum2 += v * v;
  }
  const double mean = sum / n, se = std::sqrt(std::max(0.0, sum2 / n - mean * mean) / n);
  // Quadrature over (theta_o, phi_o), midpoint rule 400 x 800.
  double quad = 0;
  const int nt = 400, np = 800;
  for (int a = 0; a < nt; ++a)
    for (int b = 0; b < np; ++b) {
      const double to = (a + 0.5) * (3.14159265358979 / 2) / nt, po = (b + 0.5) * 2 * 3.14159265358979 / np;
      const Vec3f o(float(std::sin(to) * std::cos(po)), float(std::cos(to)), float(std::sin(to) * std::sin(po)));
      const Vec3f hv = normalize(i + o);
      const float ih = dot(i, hv);
      const double f = fresnel_dielectric(ih, kIor) * ggx_d(hv.y, alpha) * ggx_g1(i.y, alpha) * ggx_g1(o.y, alpha) /
                       (4.0 * i.y * o.y);
      quad += f * o.y * std::sin(to) * (3.14159265358979 / 2 / nt) * (2 * 3.14159265358979 / np);
    }
  EXPECT_GT(quad, 0.02);
  EXPECT_NEAR(mean, quad, 4 * se + 0.01 * quad);
}

}  // namespace
}  // namespace bubbles::render
