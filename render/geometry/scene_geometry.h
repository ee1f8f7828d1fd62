#pragma once
/// The ray queries the integrator needs from a scene, whatever answers them: the Embree
/// CSG scene (embree_csg_scene.h) or an analytic one in tests. The solid they describe is
/// WATER MINUS THE UNION OF BUBBLE SPHERES, plus opaque/glass meshes (DESIGN "Rendering").
#include <cstdint>
#include <limits>
#include "sim/core/vec.h"

namespace bubbles::render {

/// A ray o + t d, t in (tnear, tfar). `d` need not be unit length; t is in units of |d|
/// (callers pass unit d, so t is metres).
struct Ray {
  Vec3f o{};
  Vec3f d{0, 0, 1};
  float tnear = 0.0f;
  float tfar = std::numeric_limits<float>::infinity();
};

/// What a hit landed on (also the value of the "mask" AOV).
enum class HitKind : uint8_t {
  None = 0,          ///< escaped to the environment
  WaterSurface = 1,  ///< the level set's zero set, outside every bubble
  BubbleWall = 2,    ///< a bubble sphere, inside water and outside every other bubble
  Mesh = 3           ///< tank, floor, obstacle ("other")
};

/// The accepted closest hit of a ray.
struct Hit {
  HitKind kind = HitKind::None;
  float t = std::numeric_limits<float>::infinity();  ///< ray parameter of the hit
  /// Unit normal. Water surface and bubble wall: pointing OUT OF THE WATER (into air or
  /// into the bubble); so dot(d, n) < 0 means the ray enters water. Mesh: the geometric
  /// normal of the triangle as wound (out of the solid).
  Vec3f n{};
  uint32_t mesh = 0;     ///< RenderFrame::meshes index (kind == Mesh)
  uint32_t bubble = 0;   ///< bubble index (kind == BubbleWall)
  float u = 0, v = 0;    ///< barycentrics on a mesh triangle
  uint32_t primitive = 0;  ///< triangle index (Mesh)
};

/// Ray queries on water minus bubbles plus meshes. Implementations are immutable after
/// construction and safe to call from many threads at once.
class SceneGeometry {
 public:
  virtual ~SceneGeometry() = default;
  /// The closest hit accepted by the CSG rule in (tnear, tfar); kind None if none.
  virtual Hit intersect(const Ray& r) const = 0;
  /// True if any accepted hit lies in (tnear, tfar) (shadow rays; same rule).
  virtual bool occluded(const Ray& r) const = 0;
  /// True if point p lies in the water solid: phi(p) < 0 and outside every bubble.
  virtual bool inside_water(const Vec3f& p) const = 0;
};

}  // namespace bubbles::render
