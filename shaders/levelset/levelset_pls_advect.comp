#version 450
// Particle level set advection (ParticleLevelSet::advect(const MacVelocity&, dt)):
// Ralston's RK3 through the trilinear MAC velocity (sample_velocity), inactive axes held
// by keep = 0, then clamp_to_domain; inside[q] = 1 when the clamp left the point as it
// was (the CPU drops the others when drop_particles_leaving_domain).
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/grid.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuPlsParams p; };
BUBBLES_BUFFER(0, float, px);
BUBBLES_BUFFER(1, float, py);
BUBBLES_BUFFER(2, float, pz);
BUBBLES_BUFFER_RO(3, float, vel_u);
BUBBLES_BUFFER_RO(4, float, vel_v);
BUBBLES_BUFFER_RO(5, float, vel_w);
BUBBLES_BUFFER_WO(6, uint, inside);
BUBBLES_DEFINE_TRILINEAR(tri_u, vel_u)
BUBBLES_DEFINE_TRILINEAR(tri_v, vel_v)
BUBBLES_DEFINE_TRILINEAR(tri_w, vel_w)
BUBBLES_DEFINE_FACE_SAMPLER(sample_u, tri_u, 0)
BUBBLES_DEFINE_FACE_SAMPLER(sample_v, tri_v, 1)
BUBBLES_DEFINE_FACE_SAMPLER(sample_w, tri_w, 2)

vec3 velocity(vec3 x) { return vec3(sample_u(p.grid, x), sample_v(p.grid, x), sample_w(p.grid, x)); }

/// clampv(v, lo, hi) of sim/core/vec.h.
float clampv(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }

void main() {
  const uint q = gl_GlobalInvocationID.x;
  if (q >= p.n) return;
  const vec3 keep = vec3(p.keep_x, p.keep_y, p.keep_z);
  const float dt = p.dt;
  const vec3 x0 = vec3(px[q], py[q], pz[q]);
  precise const float h1 = 0.5 * dt, h2 = 0.75 * dt, w = dt / 9.0;
  precise const vec3 k1 = velocity(x0) * keep;
  precise const vec3 xa = x0 + k1 * h1;
  precise const vec3 k2 = velocity(xa) * keep;
  precise const vec3 xb = x0 + k2 * h2;
  precise const vec3 k3 = velocity(xb) * keep;
  precise const vec3 x = x0 + (k1 * 2.0 + k2 * 3.0 + k3 * 4.0) * w;
  vec3 x1 = x;
  const ivec3 res = grid_res(p.grid);
  const vec3 origin = grid_origin(p.grid);
  const int act[3] = int[3](p.active_x, p.active_y, p.active_z);
  for (int a = 0; a < 3; ++a) {
    if (act[a] == 0) continue;
    precise const float lo = origin[a], hi = origin[a] + float(res[a]) * p.grid.dx;
    precise const float margin = 1e-4 * p.grid.dx;
    precise const float lo_m = lo + margin, hi_m = hi - margin;
    x1[a] = clampv(x1[a], lo_m, hi_m);
  }
  inside[q] = x1 == x ? 1u : 0u;
  px[q] = x1.x;
  py[q] = x1.y;
  pz[q] = x1.z;
}
