#pragma once
/// Draws one RenderFrame with GL through a HeadlessGl context (issue 7, "Preview"):
/// the scene's meshes in grey (floor checker kept), bubbles as instanced low-poly shaded
/// spheres (point sprites when under 2 px), the water mesh as a light-blue translucent
/// surface (Lambert + Blinn-Phong specular + Schlick Fresnel rim and opacity), glass tank
/// walls as faint translucent panes, under one directional light, seen by the scene
/// camera (preview_camera.h).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>
#include "render/preview/headless_gl.h"
#include "render/preview/water_mesher.h"
#include "render/scene/render_frame.h"
#include "sim/scene/render_settings.h"

namespace bubbles::render {

/// Colours (display sRGB in [0,1]) and light of the preview; not the path tracer's materials.
struct PreviewLook {
  Vec3f light_direction{0.3f, 0.8f, 0.5f};    ///< towards the light, world space (normalised on use)
  Vec3f background{0.16f, 0.18f, 0.22f};      ///< every pixel nothing covers, exactly
  Vec3f water_color{0.45f, 0.70f, 0.95f};
  float water_opacity = 0.45f;                ///< at normal incidence; Schlick rises it to 1 at grazing
  Vec3f bubble_color{0.70f, 0.80f, 0.90f};    ///< facing the eye; rims go to white
  Vec3f glass_color{0.85f, 0.90f, 0.95f};
  float glass_opacity = 0.06f;
};

/// The look for a scene: lit from its environment's sun direction.
PreviewLook preview_look(const RenderSettings& settings);

/// An 8-bit RGB image, row 0 at the top (render::write_png's layout).
struct PreviewImage {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  ///< width * height * 3 bytes
};

/// Bubbles by how they are drawn, chosen per bubble from its projected radius r (pixels)
/// so that the drawn silhouette lies within ~0.25 px of the sphere's.
struct BubbleLodCounts {
  std::size_t tiny = 0;    ///< r < 2: point sprites (a shaded disc of diameter max(1, 2r) px)
  std::size_t small = 0;   ///< r < 6: 80-triangle icospheres
  std::size_t medium = 0;  ///< r < 20: 320-triangle icospheres
  std::size_t large = 0;   ///< 1280-triangle icospheres
};

/// Draws frames through one context. Shaders are compiled on the first draw and kept.
class PreviewRenderer {
 public:
  /// `gl` must outlive the renderer; its GL objects are freed with the context.
  explicit PreviewRenderer(HeadlessGl& gl);
  ~PreviewRenderer();
  PreviewRenderer(const PreviewRenderer&) = delete;
  PreviewRenderer& operator=(const PreviewRenderer&) = delete;

  /// Draws `frame`'s meshes and bubbles and `water` (its level set meshed by mesh_water)
  /// seen by `camera` at camera.width x camera.height pixels. Same inputs, same pixels.
  /// `lod`, when given, receives how many bubbles each tessellation drew. Throws
  /// std::runtime_error on a GL error.
  PreviewImage draw(const RenderFrame& frame, const WaterMesh& water, const CameraSettings& camera,
                    const PreviewLook& look, BubbleLodCounts* lod = nullptr);

  /// The context's description (HeadlessGl::describe) once a frame was drawn.
  std::string backend() const { return gl_.describe(); }

 private:
  struct Gl;
  HeadlessGl& gl_;
  std::unique_ptr<Gl> state_;
};

}  // namespace bubbles::render
