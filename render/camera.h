#pragma once
/// Primary rays of the pinhole camera (CameraSettings, sim/scene/render_settings.h).
/// Film coordinates (fx, fy) in [0, width) x [0, height), row 0 at the top; the pixel
/// (px, py) has its centre at (px + 0.5, py + 0.5).
#include <cmath>
#include "render/geometry/scene_geometry.h"
#include "sim/scene/render_settings.h"

namespace bubbles::render {

/// Unit-direction primary ray through film point (fx, fy), origin at the eye, tnear 0.
inline Ray camera_ray(const CameraSettings& c, float fx, float fy) {
  const Vec3f w = normalize(c.target - c.eye);
  const Vec3f u = normalize(cross(w, c.up));
  const Vec3f v = cross(u, w);
  const float th = std::tan(0.5f * c.fov_y_deg * 3.14159265358979f / 180.0f);
  const float aspect = float(c.width) / float(c.height);
  const float sx = (2.0f * fx / float(c.width) - 1.0f) * th * aspect;
  const float sy = (1.0f - 2.0f * fy / float(c.height)) * th;
  Ray r;
  r.o = c.eye;
  r.d = normalize(w + u * sx + v * sy);
  return r;
}

}  // namespace bubbles::render
