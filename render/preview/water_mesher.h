#pragma once
/// The water surface of a frame as triangles: the zero set of the level set, meshed with
/// OpenVDB's volumeToMesh (dual contouring at isovalue 0, no adaptivity), with per-vertex
/// normals from the level set's gradient.
#include <cstdint>
#include <vector>
#include "render/scene/render_frame.h"
#include "sim/core/vec.h"

namespace bubbles::render {

/// An indexed triangle mesh in world space (m).
struct WaterMesh {
  std::vector<Vec3f> positions;   ///< m
  std::vector<Vec3f> normals;     ///< unit, pointing out of the water (grad phi); one per position
  std::vector<uint32_t> indices;  ///< 3 per triangle (winding unspecified: drawn two-sided)
  std::size_t triangle_count() const { return indices.size() / 3; }
};

/// Meshes the zero set of `water` (phi sampled at water.grid.cell_center(i,j,k)). Outside
/// the cell-centre lattice counts as air, as for the path tracer, so water touching the
/// lattice's border is closed there. An empty level set gives an empty mesh.
WaterMesh mesh_water(const WaterLevelSet& water);

}  // namespace bubbles::render
