#include "render/preview/water_mesher.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/Dense.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <algorithm>
#include <cmath>

namespace bubbles::render {

WaterMesh mesh_water(const WaterLevelSet& water) {
  WaterMesh mesh;
  if (water.empty()) return mesh;
  openvdb::initialize();
  const GridDesc& g = water.grid;
  const float dx = g.dx;
  // Values further than `band` from the surface do not move the zero set: clamp them, so
  // the dense interior and exterior collapse into constant tiles.
  const float band = 3.0f * dx;

  // Index (i,j,k) -> world cell centre origin + (i + 1/2, j + 1/2, k + 1/2) dx.
  openvdb::math::Transform::Ptr xform = openvdb::math::Transform::createLinearTransform(double(dx));
  const Vec3f c0 = g.cell_center(0, 0, 0);
  xform->postTranslate(openvdb::Vec3d(c0.x, c0.y, c0.z));
  openvdb::FloatGrid::Ptr grid = openvdb::FloatGrid::create(band);
  grid->setTransform(xform);
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  {
    const openvdb::CoordBBox box(openvdb::Coord(0, 0, 0), openvdb::Coord(g.res.x - 1, g.res.y - 1, g.res.z - 1));
    openvdb::tools::Dense<float, openvdb::tools::LayoutXYZ> dense(box);  // x fastest, as Array3
    float* dst = dense.data();
    const std::size_t n = water.phi.count();
    for (std::size_t i = 0; i < n; ++i) dst[i] = std::clamp(water.phi[i], -band, band);
    openvdb::tools::copyFromDense(dense, *grid, /*tolerance=*/0.0f);
  }

  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(*grid, points, triangles, quads, /*isovalue=*/0.0, /*adaptivity=*/0.0);

  // Normals: grad phi by central differences of the trilinear interpolant (h = dx / 2).
  const openvdb::tools::GridSampler<openvdb::FloatGrid, openvdb::tools::BoxSampler> sampler(*grid);
  const double h = 0.5 * dx;
  mesh.positions.reserve(points.size());
  mesh.normals.reserve(points.size());
  for (const openvdb::Vec3s& p : points) {
    const openvdb::Vec3d q(p);
    const double gx = sampler.wsSample(q + openvdb::Vec3d(h, 0, 0)) - sampler.wsSample(q - openvdb::Vec3d(h, 0, 0));
    const double gy = sampler.wsSample(q + openvdb::Vec3d(0, h, 0)) - sampler.wsSample(q - openvdb::Vec3d(0, h, 0));
    const double gz = sampler.wsSample(q + openvdb::Vec3d(0, 0, h)) - sampler.wsSample(q - openvdb::Vec3d(0, 0, h));
    const double len = std::sqrt(gx * gx + gy * gy + gz * gz);
    mesh.positions.push_back({p.x(), p.y(), p.z()});
    mesh.normals.push_back(len > 0.0 ? Vec3f(float(gx / len), float(gy / len), float(gz / len)) : Vec3f(0, 1, 0));
  }
  mesh.indices.reserve(3 * triangles.size() + 6 * quads.size());
  for (const openvdb::Vec3I& t : triangles) mesh.indices.insert(mesh.indices.end(), {t[0], t[1], t[2]});
  for (const openvdb::Vec4I& q : quads) mesh.indices.insert(mesh.indices.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
  return mesh;
}

}  // namespace bubbles::render
