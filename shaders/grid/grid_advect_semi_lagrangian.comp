#version 450
// Semi-Lagrangian advection of one field (Stam 1999): out(c) = in at the RK2 departure
// point of sample c (advection.cpp semi_lagrangian_sample), or the outside value when
// that point lies beyond an open wall. One invocation per sample of the field.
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
BUBBLES_BUFFER_WO(4, float, fout);
BUBBLES_GRID_DEFINE_TRACE_BACK(u0, u1, u2)
BUBBLES_DEFINE_TRILINEAR(tri_in, fin)
void main() {
  const ivec3 n = grid_field_res(p.grid, p.axis);
  const ivec3 c = ivec3(gl_GlobalInvocationID);
  if (any(greaterThanEqual(c, n))) return;
  const vec3 x = grid_sample_position(p.grid, p.axis, c);
  const vec3 p0 = grid_trace_back(p.grid, x, p.dt);
  float v;
  if (p.use_outside != 0 && grid_beyond_open_wall(p.grid, p.outside_walls, p0)) v = p.outside_value;
  else v = tri_in(n, grid_staggered_cell_space(p.grid, p.axis, p0));
  fout[array_index(n, c)] = v;
}
