#version 450
// MacCormack correction of one field (Selle et al. 2008, eqs. 5-7; advection.cpp
// advect_field): scratch holds the forward semi-Lagrangian step; the backward step of it
// gives the round-trip error, half of which is added back, clamped to the extrema of the
// forward step's stencil. Samples fed from beyond an open wall, or (with the liquid level
// set) near the surface, keep the semi-Lagrangian value. One invocation per sample.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/grid.glsl"
#include "grid/grid_common.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuAdvect p; };
BUBBLES_BUFFER_RO(0, float, u0);
BUBBLES_BUFFER_RO(1, float, u1);
BUBBLES_BUFFER_RO(2, float, u2);
BUBBLES_BUFFER_RO(3, float, fin);
BUBBLES_BUFFER_RO(4, float, scratch);
BUBBLES_BUFFER_WO(5, float, fout);
BUBBLES_BUFFER_RO(6, float, liquid_phi);
BUBBLES_GRID_DEFINE_TRACE_BACK(u0, u1, u2)
BUBBLES_DEFINE_TRILINEAR(tri_scratch, scratch)
BUBBLES_DEFINE_TRILINEAR(tri_phi, liquid_phi)
BUBBLES_GRID_DEFINE_STENCIL_BOUNDS(bounds_in, fin)
void main() {
  const ivec3 n = grid_field_res(p.grid, p.axis);
  const ivec3 c = ivec3(gl_GlobalInvocationID);
  if (any(greaterThanEqual(c, n))) return;
  const uint e = array_index(n, c);
  const vec3 x = grid_sample_position(p.grid, p.axis, c);
  const vec3 p0 = grid_trace_back(p.grid, x, p.dt);
  const vec3 back = grid_trace_back(p.grid, x, -p.dt);  // where the forward step's value lands
  if (p.use_outside != 0 &&
      (grid_beyond_open_wall(p.grid, p.outside_walls, p0) || grid_beyond_open_wall(p.grid, p.outside_walls, back))) {
    fout[e] = scratch[e];  // fed from outside an open wall: no correction
    return;
  }
  if (p.use_liquid_phi != 0) {
    const ivec3 r = grid_res(p.grid);
    const float s0 = tri_phi(r, to_cell_space(p.grid, p0)), s1 = tri_phi(r, to_cell_space(p.grid, x));
    precise const float band = -p.surface_band * p.grid.dx;
    if (grid_std_max(s0, s1) > band) {
      fout[e] = scratch[e];  // near the surface: keep the semi-Lagrangian value
      return;
    }
  }
  const vec2 b = bounds_in(n, grid_staggered_cell_space(p.grid, p.axis, p0));
  const float phi_hat_n = tri_scratch(n, grid_staggered_cell_space(p.grid, p.axis, back));
  precise const float corrected = scratch[e] + 0.5 * (fin[e] - phi_hat_n);
  fout[e] = grid_clampv(corrected, b.x, b.y);
}
