#version 450
// ViscositySolver::solve, end: u = x rounded to float on every stacked face (blocked faces 0).
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
#include "common/grid.glsl"
#include "common/dispatch.glsl"
#include "grid/grid_visc_common.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuViscosity p; };
BUBBLES_BUFFER_RO(0, double, x);
BUBBLES_BUFFER_WO(1, float, u);
void main() {
  const uint n = dispatch_thread_index();
  if (n >= p.total) return;
  u[n] = float(x[n]);
}
