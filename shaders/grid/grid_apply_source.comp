#version 450
// Simulation::apply_sources for one source region on one field: axis < 0, the level set,
// phi = min(phi, sdf(cell centre)); axis a, velocity component a, u = value on every face
// whose centre is inside (sdf < 0). The SDFs repeat Shape::sdf (sim/scene/shapes.h)
// operation for operation.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/grid.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuSource src; };
BUBBLES_BUFFER(0, float, field);
float dot_exact(vec3 a, vec3 b) {
  precise float r = a.x * b.x + a.y * b.y + a.z * b.z;
  return r;
}
float length_exact(vec3 a) { return sqrt(dot_exact(a, a)); }
float shape_sdf(vec3 p) {
  const vec3 a = vec3(src.ax, src.ay, src.az), b = vec3(src.bx, src.by, src.bz);
  if (src.kind == BUBBLES_SHAPE_SPHERE) {
    precise float d = length_exact(p - a) - src.radius;
    return d;
  }
  if (src.kind == BUBBLES_SHAPE_CAPSULE) {
    precise const vec3 ab = b - a;
    const float len2 = dot_exact(ab, ab);
    precise const float t0 = dot_exact(p - a, ab) / len2;
    const float t = len2 > 0.0 ? (t0 < 0.0 ? 0.0 : (t0 > 1.0 ? 1.0 : t0)) : 0.0;
    precise const vec3 q = p - (a + ab * t);
    precise float d = length_exact(q) - src.radius;
    return d;
  }
  precise const vec3 c = (a + b) * 0.5, h = (b - a) * 0.5;
  precise const vec3 q = abs(p - c) - h;
  const vec3 qpos = max(q, vec3(0.0));
  precise float d = length_exact(qpos) + min(max(q.x, max(q.y, q.z)), 0.0);
  return d;
}
void main() {
  const int axis = src.axis;
  const ivec3 n = axis < 0 ? grid_res(src.grid) : face_res(src.grid, axis);
  const uint e = gl_GlobalInvocationID.x;
  if (e >= uint(n.x * n.y * n.z)) return;
  const ivec3 c = array_coord(n, e);
  if (axis < 0) {
    field[e] = min(field[e], shape_sdf(cell_center(src.grid, c)));
  } else if (shape_sdf(face_center(src.grid, axis, c)) < 0.0) {
    field[e] = src.value;
  }
}
