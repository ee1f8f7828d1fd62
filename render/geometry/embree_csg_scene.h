#pragma once
/// Water minus the union of bubble spheres, on Embree, decided per hit in one traversal
/// (Hong et al. 2008 §5: "on-the-fly Boolean operations that subtract air bubbles from
/// water bodies"; DESIGN "Rendering").
///
/// - The level set is an Embree user geometry with one primitive per brick of
///   kBrickCells^3 cells holding a sign change; a ray marches the brick and refines each
///   root of the interpolated phi (tricubic or trilinear, CsgSceneOptions) to ~1e-9
///   relative in t; normal = grad phi of the same interpolant.
/// - Bubbles are Embree sphere points sharing RenderFrame::bubbles (x, y, z, r).
/// - Meshes are Embree triangle geometries.
/// - CSG rule, in the intersection filters: a water-surface hit counts only outside every
///   bubble; a sphere hit (entry or exit) counts only inside water (phi < 0, the same
///   interpolated field) and outside every other bubble. Overlapping bubbles make one
///   cavity; a bubble crossing the surface opens it. Occlusion rays use the same rule.
///
/// Embree's headers stay in the .cpp (STYLE 19); every Embree error goes through one
/// checker that throws NumericalError naming the call.
#include <memory>
#include "render/geometry/level_set_field.h"
#include "render/geometry/scene_geometry.h"
#include "render/scene/render_frame.h"

namespace bubbles::render {

/// Cells per brick edge of the level-set user geometry.
inline constexpr int kBrickCells = 8;

/// How the scene is built.
struct CsgSceneOptions {
  /// Reconstruction of the water level set between its samples, used alike by the surface
  /// search, its normals, the bubble-wall filter's inside-water test and inside_water().
  /// Tricubic: depth error O(dx^3) (render-csg p999 at res 128 within the 1e-4 target).
  SurfaceInterpolation interpolation = SurfaceInterpolation::Tricubic;
};

/// Build statistics of one frame's scene.
struct CsgBuildStats {
  int64_t bricks = 0;            ///< level-set primitives (bricks with a sign change)
  int64_t bubbles = 0;
  int64_t triangles = 0;
  double build_seconds = 0.0;    ///< BVH build (all geometries, rtcCommitScene)
};

class EmbreeCsgScene final : public SceneGeometry {
 public:
  /// Builds the Embree scene for `frame`. `frame` must outlive this object (its bubble
  /// buffer and level set are shared, not copied). Throws NumericalError on Embree errors.
  explicit EmbreeCsgScene(const RenderFrame& frame);
  /// As above, with explicit build options (the one-argument form uses CsgSceneOptions{}).
  EmbreeCsgScene(const RenderFrame& frame, const CsgSceneOptions& options);
  ~EmbreeCsgScene() override;
  EmbreeCsgScene(const EmbreeCsgScene&) = delete;
  EmbreeCsgScene& operator=(const EmbreeCsgScene&) = delete;

  Hit intersect(const Ray& r) const override;
  bool occluded(const Ray& r) const override;
  bool inside_water(const Vec3f& p) const override;

  /// Rebuilds only the bubble geometry after frame.bubbles changed (same or different
  /// count); the level set and meshes are kept.
  void update_bubbles();

  const CsgBuildStats& stats() const { return stats_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  CsgBuildStats stats_;
};

}  // namespace bubbles::render
