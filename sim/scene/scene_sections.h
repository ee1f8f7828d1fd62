#pragma once
/// Section apply functions: one validated table -> the matching part of Scene, plus the
/// checks that involve several keys (min < max, whole cells, shapes inside the domain).
/// Internal to sim/scene; the schema (scene_schema.cpp) points at these.
#include <array>
#include "sim/scene/checked_table.h"
#include "sim/scene/scene.h"

namespace bubbles {

/// [scene]: name (kept as the file stem when absent) and seed.
void apply_scene_section(const CheckedTable& t, Scene& scene);
/// [domain]: box, resolution from cubic cells (whole-cell check), slab (z walls solid), walls.
void apply_domain_section(const CheckedTable& t, Scene& scene);
/// [physics]: gravity (m/s^2), fluid model, densities (kg/m^3), viscosities (Pa s), surface
/// tension (N/m); with the two-phase model air_density < density.
void apply_physics_section(const CheckedTable& t, Scene& scene);
/// [solver]: SolverSettings.
void apply_solver_section(const CheckedTable& t, Scene& scene);
/// [output]: OutputSettings.
void apply_output_section(const CheckedTable& t, Scene& scene);
/// One [[water]] element: appends its shape (checked against the built domain).
void apply_water_section(const CheckedTable& t, Scene& scene);
/// One [[air]] element: appends its shape to Scene::air (checked against the built domain).
void apply_air_section(const CheckedTable& t, Scene& scene);
/// One [[source]] element: shape, velocity (m/s), start < end (s).
void apply_source_section(const CheckedTable& t, Scene& scene);
/// One [[obstacle]] element: appends its shape.
void apply_obstacle_section(const CheckedTable& t, Scene& scene);

/// [bubbles]: BubbleScene (preset and SPH switches; radii default 0.3 / 0.8 dx; fluid
/// densities and gravity from [physics], which is applied first).
void apply_bubbles_section(const CheckedTable& t, Scene& scene);
/// One [[emitter]] element: a BubbleEmitter (box inside the domain, radii within the
/// [bubbles] range rules); turns bubbles on unless bubbles.enabled = false.
void apply_emitter_section(const CheckedTable& t, Scene& scene);

/// [render]: RenderSettings sampling and WaterLook (bubble_ior = ior when absent),
/// render.enabled (the table written, or `enabled`), seed = scene seed, still.obstacles;
/// width * height <= kMaxRenderPixels.
void apply_render_section(const CheckedTable& t, Scene& scene);
/// [camera]: CameraSettings (eye != target, up not parallel to the view); eye absent (or no
/// [camera]): auto_frame_camera. Applied after [render] (the aspect ratio).
void apply_camera_section(const CheckedTable& t, Scene& scene);
/// [environment]: EnvironmentSettings; kind = "hdr" needs `file`, resolved against the
/// scene file's folder and required to exist.
void apply_environment_section(const CheckedTable& t, Scene& scene);
/// [light]: AreaLightSettings, enabled when written; edges non-zero and not parallel.
void apply_light_section(const CheckedTable& t, Scene& scene);
/// [floor]: the still-frame floor (enabled when written), y <= domain min.y.
void apply_floor_section(const CheckedTable& t, Scene& scene);
/// One [[bubble]]: a StillBubble, 0 < radius <= the domain's largest extent.
void apply_bubble_section(const CheckedTable& t, Scene& scene);
/// One [[bubble_cloud]]: a StillBubbleCloud, min < max, radius_min <= radius_max <= the
/// domain's largest extent.
void apply_bubble_cloud_section(const CheckedTable& t, Scene& scene);

/// Largest image a scene may ask for (pixels): 64 Mpixel.
inline constexpr int64_t kMaxRenderPixels = int64_t(1) << 26;

/// The auto-framed camera of a domain (m): looks at `target` from the direction
/// (0, sin 15 deg, cos 15 deg), at the smallest distance at which all 8 corners of the
/// box [lo, hi] lie within 95 % of the vertical field of view camera.fov_y_deg and of the
/// horizontal one (tan of the half-angle times width / height). Sets eye and target only.
void auto_frame_camera(CameraSettings& camera, const Vec3f& lo, const Vec3f& hi, const Vec3f& target);

/// Grid resolution for a domain of `extent` (m) with `cells` along x:
/// dx = extent.x / cells, ny = round(extent.y / dx), nz = round(extent.z / dx) (1 for a slab).
/// No integrality check: the loader does that with a message.
Vec3i derive_resolution(const std::array<double, 3>& extent, int64_t cells, bool slab);

/// True when `length` (m) is a whole number of cells of `dx` (m), within the tolerance the
/// loader's [domain] check uses (1e-3 cells).
bool whole_cells(double length, double dx);

}  // namespace bubbles
