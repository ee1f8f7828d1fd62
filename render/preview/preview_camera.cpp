#include "render/preview/preview_camera.h"

#include <cmath>

namespace bubbles::render {

namespace {

// The camera frame of camera_ray (render/camera.h), the same expressions in the same order.
struct Frame {
  Vec3f u, v, w;
  float tan_half_fov, aspect;
};

Frame camera_frame(const CameraSettings& c) {
  Frame f;
  f.w = normalize(c.target - c.eye);
  f.u = normalize(cross(f.w, c.up));
  f.v = cross(f.u, f.w);
  f.tan_half_fov = std::tan(0.5f * c.fov_y_deg * 3.14159265358979f / 180.0f);
  f.aspect = float(c.width) / float(c.height);
  return f;
}

}  // namespace

Mat4 operator*(const Mat4& a, const Mat4& b) {
  Mat4 r;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      float s = 0.0f;
      for (int k = 0; k < 4; ++k) s += a(i, k) * b(k, j);
      r(i, j) = s;
    }
  return r;
}

Mat4 view_matrix(const CameraSettings& c) {
  const Frame f = camera_frame(c);
  Mat4 m;
  const Vec3f rows[3] = {f.u, f.v, -f.w};
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) m(r, k) = rows[r][k];
    m(r, 3) = -dot(rows[r], c.eye);
  }
  m(3, 3) = 1.0f;
  return m;
}

Mat4 projection_matrix(const CameraSettings& c, float z_near, float z_far) {
  // camera_ray: film x <-> sx = x_eye / depth = (2 fx / W - 1) tan(fov/2) aspect, and
  // film y <-> sy = y_eye / depth = (1 - 2 fy / H) tan(fov/2): gluPerspective's x and y.
  const Frame f = camera_frame(c);
  Mat4 m;
  m(0, 0) = 1.0f / (f.tan_half_fov * f.aspect);
  m(1, 1) = 1.0f / f.tan_half_fov;
  m(2, 2) = -(z_far + z_near) / (z_far - z_near);
  m(2, 3) = -2.0f * z_far * z_near / (z_far - z_near);
  m(3, 2) = -1.0f;
  return m;
}

Vec3f project_to_film(const CameraSettings& c, const Vec3f& p) {
  const Frame f = camera_frame(c);
  const Vec3f d = p - c.eye;
  const float depth = dot(d, f.w);
  const float sx = dot(d, f.u) / depth, sy = dot(d, f.v) / depth;
  const float fx = 0.5f * float(c.width) * (sx / (f.tan_half_fov * f.aspect) + 1.0f);
  const float fy = 0.5f * float(c.height) * (1.0f - sy / f.tan_half_fov);
  return {fx, fy, depth};
}

}  // namespace bubbles::render
