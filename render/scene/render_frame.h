#pragma once
/// What the renderer draws for one frame (DESIGN "Rendering"): the water level set, the
/// bubble spheres and the triangle meshes of the tank, floor and obstacles. Built from a
/// still scene (water shapes sampled into a level set, an explicit bubble list), from a
/// simulation state or from a cache frame; the renderer never sees sim/'s solver types.
#include <cstdint>
#include <string>
#include <vector>
#include "sim/core/array3.h"
#include "sim/core/vec.h"
#include "sim/grid/mac_grid.h"

namespace bubbles::render {

/// The water body: a level set sampled at cell centres of `grid` (m, negative in water,
/// positive in air; the surface is its zero set under trilinear interpolation).
/// Empty (phi.count() == 0) when the frame has no water.
struct WaterLevelSet {
  GridDesc grid;   ///< cell (i,j,k) has its centre at grid.cell_center(i,j,k)
  Array3f phi;     ///< m; res == grid.res
  bool empty() const { return phi.count() == 0; }
};

/// Surface kind of a mesh: what the integrator does when a path hits it.
enum class MeshMaterial : uint8_t {
  Diffuse,  ///< Lambertian with `albedo` (floor, obstacles)
  Glass     ///< thin clear wall (tank): refracts through both faces with `ior`
};

/// A triangle mesh in world space (m). Triangles wind counter-clockwise seen from outside
/// (the geometric normal (v1-v0)x(v2-v0) points out of a closed solid).
struct Mesh {
  std::string name;                 ///< for logs and AOV labels ("floor", "obstacle 2")
  std::vector<Vec3f> vertices;      ///< m
  std::vector<Vec3i> triangles;     ///< vertex indices
  MeshMaterial material = MeshMaterial::Diffuse;
  Vec3f albedo{0.8f, 0.8f, 0.8f};   ///< linear RGB reflectance in [0,1] (Diffuse)
  bool checker = false;             ///< Diffuse: modulate albedo by a 2-tone checker of `checker_size`
  float checker_size = 0.05f;       ///< m
  float ior = 1.5f;                 ///< Glass
};

/// One frame to render. Bubbles are packed x, y, z, r (m) per bubble, 4 floats, 16-byte
/// stride: the layout Embree's sphere points read, so the buffer is shared with Embree
/// without a copy (rtcSetSharedGeometryBuffer).
struct RenderFrame {
  int frame = 1;                 ///< 1-based frame number (labels, file names)
  double time = 0.0;             ///< s
  WaterLevelSet water;
  std::vector<float> bubbles;    ///< 4 floats per bubble: x, y, z (m), radius (m)
  std::vector<Mesh> meshes;
  std::size_t bubble_count() const { return bubbles.size() / 4; }
  void add_bubble(const Vec3f& c, float r) { bubbles.insert(bubbles.end(), {c.x, c.y, c.z, r}); }
};

}  // namespace bubbles::render
