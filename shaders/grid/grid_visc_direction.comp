#version 450
// ViscositySolver::solve, the search direction: p = D^-1 r + beta p (beta = visc_scalar),
// computed in double and stored as float.
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
#include "common/grid.glsl"
#include "common/dispatch.glsl"
#include "grid/grid_visc_common.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuViscosity p; };
BUBBLES_BUFFER_RO(0, float, r);
BUBBLES_BUFFER_RO(1, float, inv_diag);
BUBBLES_BUFFER(2, float, pv);
void main() {
  const uint n = dispatch_thread_index();
  if (n >= p.total) return;
  pv[n] = float(double(r[n]) * double(inv_diag[n]) + visc_scalar(p) * double(pv[n]));
}
