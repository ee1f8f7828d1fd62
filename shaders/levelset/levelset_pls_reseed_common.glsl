// Shared by the reseeding kernels (ParticleLevelSet::reseed): the holding cell of a world
// point, as sorted_keys() computes it. Include after layout.h and common/grid.glsl.
#ifndef BUBBLES_SHADERS_PLS_RESEED_COMMON_GLSL
#define BUBBLES_SHADERS_PLS_RESEED_COMMON_GLSL

/// Index of the cell holding world point x (m): floor((x - origin) / dx) per axis,
/// clamped to the grid (ParticleLevelSet::sorted_keys).
uint holding_cell(GpuGrid g, vec3 x) {
  const ivec3 n = grid_res(g);
  const vec3 o = grid_origin(g);
  ivec3 c;
  for (int a = 0; a < 3; ++a) {
    precise const float u = (x[a] - o[a]) / g.dx;
    c[a] = clamp(int(floor(u)), 0, n[a] - 1);
  }
  return array_index(n, c);
}

/// ParticleLevelSet::seeding_cell: whether a cell with centre value phi_c (m) seeds sign s.
bool seeding_cell(float phi_c, int s, float half_diag, float b_max) {
  precise const float sp = float(s) * phi_c;
  return sp > -half_diag && sp < b_max;
}

#endif
