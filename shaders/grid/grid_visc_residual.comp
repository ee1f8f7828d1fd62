#version 450
// ViscositySolver::solve, the true residual: r = b - A x on the unknowns (A x from
// grid_visc_apply_d in ap), 0 elsewhere, stored as float; group partials of ||r||_inf
// (slot 0, NaN-sticky) and <r, D^-1 r> (slot 1), from the double r as on the CPU.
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
BUBBLES_BUFFER_RO(3, float, ap);
BUBBLES_BUFFER_RO(4, float, inv_diag);
BUBBLES_BUFFER_WO(5, float, r);
BUBBLES_BUFFER(6, double, partial);
BUBBLES_VISC_DEFINE_REDUCE2(partial)
void face(uint n, inout double mx, inout double sm) {
  const double rv = mask[n] != 0u ? visc_rhs(p, rho[n], u[n]) - double(ap[n]) : 0.0LF;
  r[n] = float(rv);
  mx = visc_nan_max(mx, abs(rv));
  sm += rv * rv * double(inv_diag[n]);
}
BUBBLES_VISC_DEFINE_REDUCING_MAIN(face)
