#pragma once
/// Unidirectional path tracer for the water-minus-bubbles dielectric solid (DESIGN
/// "Rendering"): exact unpolarised Fresnel at every water/air interface, refraction and
/// total internal reflection, Beer-Lambert absorption on segments inside water, diffuse
/// meshes with next-event estimation of the area light, environment light (procedural
/// sky, uniform or equirectangular HDR), depth limit and Russian roulette. Tiles render in
/// parallel; each pixel's random stream depends only on (seed, pixel, sample), so the
/// image is the same for any thread count.
#include <memory>
#include "render/geometry/scene_geometry.h"
#include "render/image/image.h"
#include "render/camera.h"
#include "sim/scene/render_settings.h"
#include "render/scene/render_frame.h"

namespace bubbles::render {

/// Radiance lookup of the environment; built once per settings (loads the HDR file).
class Environment {
 public:
  /// Throws InputError naming the file if an Hdr environment cannot be read.
  explicit Environment(const EnvironmentSettings& s);
  ~Environment();
  Environment(Environment&&) noexcept;
  Environment& operator=(Environment&&) noexcept;
  /// Radiance (linear RGB) arriving from direction `d` (unit, world space, pointing away
  /// from the scene).
  Vec3f radiance(const Vec3f& d) const;

  /// The procedural sky's sun disk, for next-event estimation: a cone of directions
  /// (cos of its half angle) of constant radiance (intensity applied). Present only for
  /// a Sky environment with sun_angular_radius_deg > 0.
  struct SunDisk {
    Vec3f direction{};   ///< unit, towards the sun
    float cos_max = 1;   ///< cos of the angular radius
    Vec3f radiance{};    ///< linear RGB, inside the cone (on top of the sky gradient)
  };
  /// True (and *out filled) when the environment has a sun disk.
  bool sun_disk(SunDisk* out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Fresnel reflectance of unpolarised light at a smooth dielectric interface, exact (not
/// Schlick). cos_i = |cos| of the incidence angle, eta = n_t / n_i. Returns 1 for total
/// internal reflection.
float fresnel_dielectric(float cos_i, float eta);

/// Statistics of one render.
struct RenderStats {
  double seconds = 0.0;
  int64_t rays = 0;        ///< intersect + occluded queries
  double rays_per_second = 0.0;
};

/// Renders `geometry` (built from `frame`, whose meshes give the materials) with
/// `settings`. `env` must have been built from settings.environment.
Image render_image(const SceneGeometry& geometry, const RenderFrame& frame, const RenderSettings& settings,
                   const Environment& env, RenderStats* stats = nullptr);

/// Primary-ray AOVs only (depth, normal, mask; beauty left black), one ray per pixel
/// centre: what render-csg validates and what the depth/mask of render_image hold.
Image render_aovs(const SceneGeometry& geometry, const CameraSettings& camera);

}  // namespace bubbles::render
