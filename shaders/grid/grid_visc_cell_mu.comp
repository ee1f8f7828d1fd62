#version 450
// cell_viscosity (sim/grid/viscosity.cpp): mu = mu_g + (mu_l - mu_g) (1 - H_eps(phi)) per
// cell, eps = 1.5 dx (kHeavisideHalfWidthCells), smeared Heaviside of level_set.cpp
// (Sussman, Smereka & Osher 1994) as the CPU rounds it (grid/heaviside.glsl).
// p.a = mu_l, p.b = mu_g (Pa s), p.total = cells.
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
#include "common/dispatch.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuViscosity p; };
BUBBLES_BUFFER_RO(0, float, phi);
BUBBLES_BUFFER_WO(1, float, mu);
#include "grid/heaviside.glsl"
void main() {
  const uint n = dispatch_thread_index();
  if (n >= p.total) return;
  precise const float eps = 1.5 * p.dx;
  precise const float m = p.b + (p.a - p.b) * (1.0 - heaviside(phi[n], eps));
  mu[n] = m;
}
