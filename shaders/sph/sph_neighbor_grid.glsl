// GLSL twins of NeighborGrid's cell arithmetic (sim/sph/neighbor_grid.h) for the sph
// kernels (and, through common/dispatch.glsl, the flat index of 1-D kernels).
#ifndef BUBBLES_SPH_NEIGHBOR_GRID_GLSL
#define BUBBLES_SPH_NEIGHBOR_GRID_GLSL
#include "common/dispatch.glsl"

/// NeighborGrid::axis_cell: floor((x - origin) / cell_size) via the host's 1/cell_size,
/// clamped in float before the cast (NaN -> 0).
int sph_axis_cell(float x, float o, float inv_cell, int dim) {
  precise float d = x - o;
  precise float c = floor(d * inv_cell);
  const float hi = float(dim - 1);
  return !(c > 0.0) ? 0 : (c < hi ? int(c) : dim - 1);
}

/// NeighborGrid::cell_coord: clamped cell coordinates of the point x (world m).
ivec3 sph_cell_coord(GpuSphGrid g, vec3 x) {
  return ivec3(sph_axis_cell(x.x, g.ox, g.inv_cell, g.nx), sph_axis_cell(x.y, g.oy, g.inv_cell, g.ny),
               sph_axis_cell(x.z, g.oz, g.inv_cell, g.nz));
}

/// NeighborGrid::cell_index: x-fastest linear index of cell c (inside the grid).
uint sph_cell_index(GpuSphGrid g, ivec3 c) { return uint(c.x) + uint(g.nx) * (uint(c.y) + uint(g.ny) * uint(c.z)); }

/// |a - b|^2 formed as dot(r_vec, r_vec) on the CPU: dx*dx + dy*dy + dz*dz, left to right,
/// no fused multiply-add. r_vec = a - b is returned too.
float sph_dist2(vec3 a, vec3 b, out vec3 r_vec) {
  precise float dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
  precise float d2 = dx * dx + dy * dy + dz * dz;
  r_vec = vec3(dx, dy, dz);
  return d2;
}

#endif
