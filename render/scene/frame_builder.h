#pragma once
/// Builds the RenderFrame the renderer draws, from a still scene, a simulation state or a
/// cache frame, and the scene's meshes (obstacles, floor).
#include <string>
#include "render/scene/render_frame.h"
#include "sim/scene/scene.h"

namespace bubbles {
struct BubbleParticles;
struct SurfaceFrame;
}

namespace bubbles::render {

/// Meshes of a scene: its obstacles (boxes exactly, spheres/capsules tessellated finely
/// enough that the chord error is below dx/20) and the still-frame floor when asked for.
std::vector<Mesh> scene_meshes(const Scene& scene);

/// The still frame of `scene` (frame 1, time 0): the initial water (initial_water_sdf of
/// its water and air shapes) sampled at the domain's cell centres, the [[bubble]] and
/// [[bubble_cloud]] bubbles (clouds drawn from the scene seed), radii multiplied by
/// scene.render.bubble_radius_scale, and scene_meshes(scene).
RenderFrame still_frame(const Scene& scene);

/// A frame of a running simulation: its level set on `grid`, its bubbles (positions and
/// radii, radii scaled by scene.render.bubble_radius_scale), scene_meshes(scene).
RenderFrame frame_from_state(const Scene& scene, const GridDesc& grid, const Array3f& phi,
                             const BubbleParticles* bubbles, int frame, double time);

/// A cache frame (surface level set, moved in; bubbles once the cache holds them) with
/// the scene's meshes when the scene is known (nullptr: no meshes).
RenderFrame frame_from_cache(SurfaceFrame cached, const Scene* scene);

}  // namespace bubbles::render
