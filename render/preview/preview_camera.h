#pragma once
/// The path tracer's pinhole camera (render/camera.h) as OpenGL matrices: a world point
/// lands on the film point whose primary ray (camera_ray) passes through it, so the
/// preview and the final render frame the scene identically.
#include <array>
#include "sim/core/vec.h"
#include "sim/scene/render_settings.h"

namespace bubbles::render {

/// 4x4 matrix in OpenGL's column-major layout: element (row r, column c) is m[4*c + r].
struct Mat4 {
  std::array<float, 16> m{};  ///< all zero by default
  /// Element at row r, column c (0..3).
  float& operator()(int r, int c) { return m[std::size_t(4 * c + r)]; }
  /// Element at row r, column c (0..3).
  float operator()(int r, int c) const { return m[std::size_t(4 * c + r)]; }
};

/// Matrix product a * b (b applied first).
Mat4 operator*(const Mat4& a, const Mat4& b);

/// World (m) -> eye space: rows u (right), v (up), -w (w = view direction), the frame
/// camera_ray builds from eye, target and up; the eye at the origin looking down -z.
Mat4 view_matrix(const CameraSettings& c);

/// Eye -> clip space: a symmetric perspective with vertical field of view c.fov_y_deg and
/// aspect c.width / c.height, depth range [z_near, z_far] (m along the view direction,
/// 0 < z_near < z_far). With GL's viewport (0, 0, width, height), clip x maps to film x and
/// clip y to film (height - y): rows are flipped when the framebuffer is read (row 0 at top).
Mat4 projection_matrix(const CameraSettings& c, float z_near, float z_far);

/// Film point of world point p (m): x, y in pixels as camera_ray takes them (row 0 at the
/// top, pixel (px, py) centred at (px + 0.5, py + 0.5)); z = depth along the view
/// direction (m; <= 0 behind the eye, where x and y are meaningless).
Vec3f project_to_film(const CameraSettings& c, const Vec3f& p);

}  // namespace bubbles::render
