#pragma once
/// Everything that decides how a frame looks and how it is sampled: the [render],
/// [camera], [environment], [light] sections of a scene (docs/scenes.md), and what
/// `bubbles lookdev --vary` changes between variants. Plain data, so the scene loader
/// (sim/scene) fills it without including render/; render/camera.h makes rays from it.
/// Units: metres, degrees where named, linear RGB.
#include <cstdint>
#include <string>
#include <vector>
#include "sim/core/vec.h"

namespace bubbles {

/// Pinhole camera. Image pixel (px, py) has py = 0 at the TOP row.
struct CameraSettings {
  Vec3f eye{0.5f, 0.5f, 2.0f};     ///< m
  Vec3f target{0.5f, 0.5f, 0.5f};  ///< m; the view direction is target - eye
  Vec3f up{0.0f, 1.0f, 0.0f};      ///< approximate up (re-orthogonalised)
  float fov_y_deg = 40.0f;         ///< full vertical field of view (degrees), (0, 180)
  int width = 640;                 ///< pixels
  int height = 360;                ///< pixels
};

/// Environment light seen by rays that leave the scene.
struct EnvironmentSettings {
  enum class Kind { Sky, Uniform, Hdr };
  Kind kind = Kind::Sky;
  Vec3f color{1.0f, 1.0f, 1.0f};  ///< Uniform: radiance (linear RGB)
  std::string hdr_path;           ///< Hdr: equirectangular Radiance .hdr (or any stb_image float file)
  float intensity = 1.0f;         ///< multiplies the environment's radiance
  float rotation_deg = 0.0f;      ///< rotation about +y (degrees)
  // Procedural sky: zenith/horizon gradient above the horizon, ground below, optional sun.
  Vec3f sky_zenith{0.25f, 0.45f, 0.9f};
  Vec3f sky_horizon{0.9f, 0.95f, 1.0f};
  Vec3f ground{0.3f, 0.28f, 0.25f};
  Vec3f sun_direction{0.3f, 0.8f, 0.5f};   ///< towards the sun (normalised on use)
  float sun_angular_radius_deg = 2.0f;     ///< 0: no sun disk
  Vec3f sun_radiance{40.0f, 38.0f, 34.0f};
  /// Every field equal (lookdev rebuilds an Environment only when this is false).
  bool operator==(const EnvironmentSettings&) const = default;
};

/// Optional one-sided parallelogram emitter: corner + s*edge_u + t*edge_v, s,t in [0,1],
/// emitting on the side of cross(edge_u, edge_v).
struct AreaLightSettings {
  bool enabled = false;
  Vec3f corner{};
  Vec3f edge_u{1, 0, 0};
  Vec3f edge_v{0, 0, 1};
  Vec3f radiance{10.0f, 10.0f, 10.0f};
};

/// The water/air material of the CSG solid (validation-data.md §8).
struct WaterLook {
  float ior = 1.333f;           ///< water relative to air, at every water/air interface
  float bubble_ior = 1.333f;    ///< IOR used at bubble walls (lookdev; physical = ior)
  Vec3f absorption{0.34f, 0.0325f, 0.0114f};  ///< sigma_a (1/m), Pope & Fry 1997 RGB
  float absorption_scale = 1.0f;  ///< multiplies `absorption`
  float roughness = 0.0f;       ///< GGX alpha of the water surface, 0 = smooth (exact Fresnel)
  float bubble_roughness = 0.0f;  ///< GGX alpha of bubble walls
};

/// Sampling and output.
struct RenderSettings {
  bool enabled = false;         ///< the scene has render sections: `bubbles run` renders its frames
  CameraSettings camera;
  EnvironmentSettings environment;
  AreaLightSettings area_light;
  WaterLook water;
  int spp = 16;                 ///< samples per pixel
  int max_depth = 32;           ///< path vertices before termination
  int rr_depth = 8;             ///< Russian roulette starts after this many vertices
  uint64_t seed = 1;            ///< same seed (and settings), same image, any thread count
  float exposure = 0.0f;        ///< stops; PNG = tonemap(2^exposure * radiance)
  float bubble_radius_scale = 1.0f;  ///< multiplies every bubble radius at frame build
  int tile_size = 16;           ///< pixels per tile edge (tiles render in parallel)
};

/// A bubble of a still frame ([[bubble]] in a scene): centre and radius (m).
struct StillBubble {
  Vec3f center{};
  float radius = 0.0f;
};

/// Randomly placed bubbles of a still frame ([[bubble_cloud]]): `count` bubbles with
/// centres uniform in the box [min, max] and radii uniform in [radius_min, radius_max],
/// from the scene seed (same seed, same cloud).
struct StillBubbleCloud {
  Vec3f min{}, max{};
  int64_t count = 0;
  float radius_min = 0.0f, radius_max = 0.0f;
};

/// The still-frame content a scene may describe (rendered by `bubbles render SCENE`
/// without simulating): the initial water of the scene plus these bubbles.
struct StillFrameSettings {
  std::vector<StillBubble> bubbles;
  std::vector<StillBubbleCloud> clouds;
  bool floor = false;             ///< add a diffuse floor quad at y = floor_y under the domain
  float floor_y = 0.0f;           ///< m
  Vec3f floor_albedo{0.7f, 0.7f, 0.7f};
  bool floor_checker = true;
  float floor_checker_size = 0.05f;  ///< m
  bool obstacles = true;          ///< obstacles of the scene as diffuse meshes
};

}  // namespace bubbles
