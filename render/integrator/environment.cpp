#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "render/integrator/path_tracer.h"
#include "sim/core/error.h"

#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#include "stb_image.h"

namespace bubbles::render {
namespace {
constexpr float kPi = 3.14159265358979f;
}

struct Environment::Impl {
  EnvironmentSettings s;
  Vec3f sun_dir{};
  float cos_sun = 2.0f;  // > 1: no sun disk
  float cos_rot = 1.0f, sin_rot = 0.0f;
  int w = 0, h = 0;
  std::vector<float> rgb;  // Hdr: w*h texels, row 0 = +y (top of the equirect map)

  Vec3f texel(int x, int y) const {
    x = ((x % w) + w) % w;  // wrap in longitude
    y = clampv(y, 0, h - 1);
    const float* p = &rgb[3 * (size_t(y) * size_t(w) + size_t(x))];
    return {p[0], p[1], p[2]};
  }

  Vec3f hdr(const Vec3f& dw) const {
    // Undo the environment's rotation about +y (a rotation by +angle turns the map).
    const Vec3f d(cos_rot * dw.x - sin_rot * dw.z, dw.y, sin_rot * dw.x + cos_rot * dw.z);
    // Equirectangular: u = 0.5 + atan2(x, -z) / 2pi (u = 0.5 looks along -z), v = acos(y) / pi.
    const float u = 0.5f + std::atan2(d.x, -d.z) / (2.0f * kPi);
    const float v = std::acos(clampv(d.y, -1.0f, 1.0f)) / kPi;
    // Bilinear between texel centres at ((i + 0.5) / w, (j + 0.5) / h).
    const float fx = u * float(w) - 0.5f, fy = v * float(h) - 0.5f;
    const float x0 = std::floor(fx), y0 = std::floor(fy);
    const float ax = fx - x0, ay = fy - y0;
    const int ix = int(x0), iy = int(y0);
    return (texel(ix, iy) * (1 - ax) + texel(ix + 1, iy) * ax) * (1 - ay) +
           (texel(ix, iy + 1) * (1 - ax) + texel(ix + 1, iy + 1) * ax) * ay;
  }

  Vec3f sky(const Vec3f& d) const {
    Vec3f c;
    if (d.y >= 0.0f) {
      const float t = std::sqrt(d.y);  // gradient: horizon at the horizon, zenith overhead
      c = s.sky_horizon * (1.0f - t) + s.sky_zenith * t;
    } else {
      c = s.ground;
    }
    if (dot(d, sun_dir) >= cos_sun) c += s.sun_radiance;
    return c;
  }
};

Environment::Environment(const EnvironmentSettings& s) : impl_(std::make_unique<Impl>()) {
  impl_->s = s;
  impl_->sun_dir = normalize(s.sun_direction);
  if (s.sun_angular_radius_deg > 0.0f) impl_->cos_sun = std::cos(s.sun_angular_radius_deg * kPi / 180.0f);
  impl_->cos_rot = std::cos(s.rotation_deg * kPi / 180.0f);
  impl_->sin_rot = std::sin(s.rotation_deg * kPi / 180.0f);
  if (s.kind == EnvironmentSettings::Kind::Hdr) {
    int w = 0, h = 0, c = 0;
    float* data = stbi_loadf(s.hdr_path.c_str(), &w, &h, &c, 3);
    if (data == nullptr)
      throw InputError(s.hdr_path, 0, "environment.hdr",
                       std::string("cannot read environment image: ") + stbi_failure_reason(),
                       "an equirectangular .hdr (or any image stb_image reads)");
    impl_->w = w;
    impl_->h = h;
    impl_->rgb.assign(data, data + size_t(w) * size_t(h) * 3);
    stbi_image_free(data);
  }
}

Environment::~Environment() = default;
Environment::Environment(Environment&&) noexcept = default;
Environment& Environment::operator=(Environment&&) noexcept = default;

Vec3f Environment::radiance(const Vec3f& d) const {
  const Impl& e = *impl_;
  switch (e.s.kind) {
    case EnvironmentSettings::Kind::Uniform: return e.s.color * e.s.intensity;
    case EnvironmentSettings::Kind::Hdr: return e.hdr(d) * e.s.intensity;
    case EnvironmentSettings::Kind::Sky: break;
  }
  return e.sky(d) * e.s.intensity;
}

bool Environment::sun_disk(SunDisk* out) const {
  const Impl& e = *impl_;
  if (e.s.kind != EnvironmentSettings::Kind::Sky || !(e.cos_sun < 1.0f)) return false;
  out->direction = e.sun_dir;
  out->cos_max = e.cos_sun;
  out->radiance = e.s.sun_radiance * e.s.intensity;
  return true;
}

}  // namespace bubbles::render
