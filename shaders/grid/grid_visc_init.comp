#version 450
// ViscositySolver::solve, start: the iterate x = u* on the unknowns, 0 elsewhere (double),
// and the group partials of ||b||_inf, b = rho u* / dt rounded to float (slot 0, NaN-sticky).
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
#include "common/grid.glsl"
#include "common/dispatch.glsl"
#include "grid/grid_visc_common.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuViscosity p; };
BUBBLES_BUFFER_RO(0, float, u);
BUBBLES_BUFFER_RO(1, float, rho);
BUBBLES_BUFFER_RO(2, uint, mask);
BUBBLES_BUFFER_WO(3, double, x);
BUBBLES_BUFFER(4, double, partial);
BUBBLES_VISC_DEFINE_REDUCE2(partial)
void face(uint n, inout double mx, inout double sm) {
  const bool on = mask[n] != 0u;
  x[n] = on ? double(u[n]) : 0.0LF;
  if (on) mx = visc_nan_max(mx, abs(visc_rhs(p, rho[n], u[n])));
}
BUBBLES_VISC_DEFINE_REDUCING_MAIN(face)
