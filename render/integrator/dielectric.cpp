#include "render/integrator/dielectric.h"

#include <algorithm>
#include <cmath>

#include "render/integrator/path_tracer.h"

namespace bubbles::render {
namespace {
constexpr float kPi = 3.14159265358979f;

/// Orthonormal basis with w = n (Duff et al. 2017).
void basis(const Vec3f& n, Vec3f* t, Vec3f* b) {
  const float s = std::copysign(1.0f, n.z);
  const float a = -1.0f / (s + n.z);
  const float c = n.x * n.y * a;
  *t = Vec3f(1.0f + s * n.x * n.x * a, s * c, -s * n.x);
  *b = Vec3f(c, s + n.y * n.y * a, -n.y);
}
}  // namespace

float fresnel_dielectric(float cos_i, float eta) {
  // Exact unpolarised Fresnel reflectance (Born & Wolf): mean of s and p.
  cos_i = clampv(std::abs(cos_i), 0.0f, 1.0f);
  const float sin2_t = (1.0f - cos_i * cos_i) / (eta * eta);
  if (sin2_t >= 1.0f) return 1.0f;  // total internal reflection
  const float cos_t = std::sqrt(1.0f - sin2_t);
  const float rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
  const float rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
  return 0.5f * (rs * rs + rp * rp);
}

float ggx_d(float cos_m, float alpha) {
  if (cos_m <= 0.0f) return 0.0f;
  const float c2 = cos_m * cos_m, a2 = alpha * alpha;
  const float tan2 = (1.0f - c2) / c2;
  return a2 / (kPi * c2 * c2 * sqr(a2 + tan2));
}

float ggx_g1(float cos_v, float alpha) {
  const float c2 = std::max(cos_v * cos_v, 1e-12f);
  const float tan2 = std::max(0.0f, (1.0f - c2) / c2);
  return 2.0f / (1.0f + std::sqrt(1.0f + alpha * alpha * tan2));
}

InterfaceSample sample_water_interface(const Vec3f& d, const Vec3f& n_out, float ior, float alpha, float u0,
                                       float u1, float u2) {
  InterfaceSample s;
  const bool entering = dot(d, n_out) < 0.0f;  // from air into water
  const Vec3f nn = entering ? n_out : -n_out;  // normal on the incident side
  const float etap = entering ? ior : 1.0f / ior;  // n_t / n_i
  const Vec3f i = -d;                              // towards the incident side
  const float cos_in = dot(i, nn);
  if (!(cos_in > 0.0f)) return s;
  // Microfacet normal: the macro normal when smooth, else GGX (Walter 2007 eqs. 35-36).
  Vec3f m = nn;
  if (alpha > 0.0f) {
    const float tan2 = alpha * alpha * u1 / std::max(1.0f - u1, 1e-7f);
    const float cos_m = 1.0f / std::sqrt(1.0f + tan2);
    const float sin_m = std::sqrt(std::max(0.0f, 1.0f - cos_m * cos_m));
    const float phi = 2.0f * kPi * u2;
    Vec3f t, b;
    basis(nn, &t, &b);
    m = normalize(t * (sin_m * std::cos(phi)) + b * (sin_m * std::sin(phi)) + nn * cos_m);
  }
  const float c = dot(i, m);
  if (!(c > 0.0f)) return s;  // the microfacet faces away: zero contribution
  const float F = fresnel_dielectric(c, etap);
  if (u0 < F) {
    s.d = normalize(m * (2.0f * c) - i);  // mirror about m
    s.transmitted = false;
    if (dot(s.d, nn) <= 0.0f) return s;  // reflected below the surface
  } else {
    // Snell about m (Walter 2007 eq. 40) with eta = n_i / n_t.
    const float eta = 1.0f / etap;
    const float k = 1.0f + eta * eta * (c * c - 1.0f);
    s.d = normalize(m * (eta * c - std::sqrt(std::max(k, 0.0f))) - i * eta);
    s.transmitted = true;
    if (dot(s.d, nn) >= 0.0f) return s;  // failed to cross
  }
  s.weight = 1.0f;
  if (alpha > 0.0f) {
    // Walter 2007 eq. 41: |i.m| G(i,o,m) / (|i.n| |m.n|), the Fresnel factor cancelled by
    // the choice probability.
    const float cos_out = dot(s.d, nn), cos_mn = dot(m, nn);
    const float o_m = dot(s.d, m);
    // chi+ tests: v.m and v.n on the same side for both directions.
    if (o_m * cos_out <= 0.0f) {
      s.weight = 0.0f;
      return s;
    }
    const float G = ggx_g1(cos_in, alpha) * ggx_g1(cos_out, alpha);
    s.weight = std::abs(c) * G / (std::abs(cos_in) * std::abs(cos_mn));
  }
  if (s.transmitted) s.weight /= etap * etap;  // radiance scaling (n_i / n_t)^2
  s.valid = true;
  return s;
}

}  // namespace bubbles::render
