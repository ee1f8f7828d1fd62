#pragma once
/// Exact ray / CSG for analytic scenes: a water body made of spheres and half-space
/// slabs, minus the union of bubble spheres, computed by interval arithmetic (all
/// entry/exit pairs along the ray merged in order). Independent of Embree and of the
/// level set: it is the reference of `bubbles validate render-csg`, of the voxel
/// baseline's error in `bubbles bench render`, and of the tests' oracle. Double precision.
#include <cstdint>
#include <vector>
#include "render/geometry/scene_geometry.h"
#include "render/scene/render_frame.h"
#include "sim/core/vec.h"

namespace bubbles::render {

/// A water body given analytically: the union of spheres (centre, radius, m) and of
/// water below the plane y = below_y when has_plane (a pool surface).
struct AnalyticWater {
  std::vector<Vec3f> sphere_centers;
  std::vector<float> sphere_radii;
  bool has_plane = false;
  float below_y = 0.0f;
  /// Signed distance (m, negative in water): exact for one sphere or the plane, the min
  /// over the parts for a union (what gets sampled into the level set).
  double sdf(const Vec3f& p) const;
};

/// The level set of `water` on `grid`: its sdf at every cell centre (what a still scene
/// or a test hands the renderer, with `water` as the exact reference).
WaterLevelSet sample_water_level_set(const AnalyticWater& water, const GridDesc& grid);

/// First hit of the exact CSG, in the same conventions as SceneGeometry::intersect
/// (kind, t, normal out of the water).
struct AnalyticHit {
  HitKind kind = HitKind::None;
  double t = 0.0;
  Vec3f n{};
  int64_t bubble = -1;  ///< bubble index when kind == BubbleWall
};

/// Water minus the union of `bubbles` (packed x, y, z, r as RenderFrame::bubbles). Builds
/// a uniform grid over the bubbles so a ray visits only the cells it crosses; exact
/// either way.
class AnalyticCsg {
 public:
  AnalyticCsg(AnalyticWater water, const std::vector<float>& bubbles);
  /// Closest accepted hit in (r.tnear, r.tfar).
  AnalyticHit first_hit(const Ray& r) const;
  /// Every CSG boundary crossing along the ray in (tnear, tfar), in order: the oracle
  /// the Embree filters are compared with.
  std::vector<AnalyticHit> all_hits(const Ray& r) const;
  /// Point inside water and outside every bubble.
  bool inside(const Vec3f& p) const;

 private:
  AnalyticWater water_;
  std::vector<float> bubbles_;
  // uniform grid over the bubbles' bounds
  Vec3f grid_min_{};
  float cell_ = 1.0f;
  Vec3i grid_res_{};
  std::vector<uint32_t> cell_start_, cell_items_;
};

}  // namespace bubbles::render
