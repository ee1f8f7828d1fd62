#pragma once
/// Analytic shapes used by scenes (water bodies, air pockets, sources, obstacles), as signed
/// distance.
#include <algorithm>
#include <vector>
#include "sim/core/vec.h"

namespace bubbles {

/// A box, sphere or capsule in world space (m). Signed distance is negative inside.
struct Shape {
  enum class Kind { Box, Sphere, Capsule };
  Kind kind = Kind::Box;
  Vec3f a{};            ///< box: min corner; sphere: centre; capsule: first end point (m)
  Vec3f b{};            ///< box: max corner; capsule: second end point (m); unused for sphere
  float radius = 0.0f;  ///< sphere / capsule radius (m)

  static Shape box(Vec3f lo, Vec3f hi) { return {Kind::Box, lo, hi, 0.0f}; }
  static Shape sphere(Vec3f c, float r) { return {Kind::Sphere, c, c, r}; }
  static Shape capsule(Vec3f p0, Vec3f p1, float r) { return {Kind::Capsule, p0, p1, r}; }

  /// Signed distance (m) from world point p: < 0 inside, exact for all three kinds.
  float sdf(const Vec3f& p) const {
    switch (kind) {
      case Kind::Sphere: return length(p - a) - radius;
      case Kind::Capsule: {
        const Vec3f ab = b - a;
        const float len2 = dot(ab, ab);
        const float t = len2 > 0 ? clampv(dot(p - a, ab) / len2, 0.0f, 1.0f) : 0.0f;
        return length(p - (a + ab * t)) - radius;
      }
      case Kind::Box:
      default: {
        const Vec3f c = (a + b) * 0.5f, h = (b - a) * 0.5f;
        const Vec3f q = Vec3f(std::fabs(p.x - c.x), std::fabs(p.y - c.y), std::fabs(p.z - c.z)) - h;
        const Vec3f qpos = vmax(q, Vec3f(0.0f));
        return length(qpos) + std::min(std::max(q.x, std::max(q.y, q.z)), 0.0f);
      }
    }
  }
};

/// Signed distance (m) to the union of shapes (min of the distances); +large when empty.
inline float union_sdf(const std::vector<Shape>& shapes, const Vec3f& p) {
  float d = 1e30f;
  for (const Shape& s : shapes) d = std::min(d, s.sdf(p));
  return d;
}

/// Initial level set (m, negative in water) of the union of `water` with the union of
/// `air` cut out of it: max(phi_water, -phi_air), the CSG difference ([[air]] of the scene
/// file). Not an exact distance near where the two surfaces cross (reinitialisation fixes
/// that); with no air shapes it equals union_sdf(water, p).
inline float initial_water_sdf(const std::vector<Shape>& water, const std::vector<Shape>& air, const Vec3f& p) {
  return air.empty() ? union_sdf(water, p) : std::max(union_sdf(water, p), -union_sdf(air, p));
}

}  // namespace bubbles
