#pragma once
/// What both device projections (device_projection.h, device_two_phase.h) hand their
/// classification, assembly and velocity kernels: the GpuProjectionSetup push block, the
/// open walls the multigrid hierarchy sees, and the per-axis face dispatch shape.
#include <array>

#include "shaders/layout.h"
#include "sim/grid/mac_grid.h"
#include "sim/vulkan/device_grid.h"
#include "sim/vulkan/pressure/device_multigrid.h"
#include "sim/vulkan/pressure/device_surface_tension.h"

namespace bubbles::gpu {

/// Open walls -x,+x,-y,+y,-z,+z of grid g as the projection treats them: a slab's
/// (res.z == 1) z walls are closed whatever `solids` says.
inline std::array<bool, 6> projection_open_walls(const GridDesc& g, const DeviceSolids& solids) {
  const bool slab = g.res.z == 1;
  std::array<bool, 6> open{};
  for (int w = 0; w < 6; ++w) open[size_t(w)] = solids.walls.type[w] == BUBBLES_WALL_OPEN && !(slab && w >= 4);
  return open;
}

/// The push block for grid g: resolution, wall types, slab flag, has_solid = 1 (an
/// all-zero mask classifies as no solid), axis 0, and the surface-tension scale
/// (surface_tension_scale, 0 = off) with the cell width.
inline GpuProjectionSetup projection_setup(const GridDesc& g, const DeviceSolids& solids, double sigma_scale) {
  GpuProjectionSetup setup{};
  setup.nx = g.res.x;
  setup.ny = g.res.y;
  setup.nz = g.res.z;
  for (int w = 0; w < 6; ++w) setup.walls[w] = solids.walls.type[w];
  setup.slab = g.res.z == 1 ? 1 : 0;
  setup.has_solid = 1;
  set_surface_tension(setup, sigma_scale, g.dx);
  return setup;
}

/// Calls f(a, sa, gf) for each face axis a of grid g: sa is `setup` with axis = a, gf the
/// workgroups over face_res(a) (one thread per face).
template <class F>
void for_each_face_axis(const GridDesc& g, const GpuProjectionSetup& setup, F&& f) {
  for (int a = 0; a < 3; ++a) {
    GpuProjectionSetup sa = setup;
    sa.axis = a;
    const Vec3i fr = g.face_res(a);
    f(a, sa, groups_3d(fr.x, fr.y, fr.z));
  }
}

}  // namespace bubbles::gpu
