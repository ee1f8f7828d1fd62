#version 450
// Second pass of the viscosity reductions: one workgroup combines the p.groups doubles of
// one slot of the group partials (slot 1 when p.flags & BUBBLES_VISC_REDUCE_SLOT1) by a
// fixed strided order and tree, a sum or (p.flags & BUBBLES_VISC_REDUCE_MAX) a NaN-sticky
// max, into status[p.slot]. Deterministic: the order depends only on p.groups.
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
#include "common/grid.glsl"
#include "common/dispatch.glsl"
#include "grid/grid_visc_common.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuViscosity p; };
BUBBLES_BUFFER_RO(0, double, partial);
BUBBLES_BUFFER(1, double, status);
shared double s[BUBBLES_LOCAL_1D];
void main() {
  const uint t = gl_LocalInvocationID.x;
  const bool is_max = (p.flags & BUBBLES_VISC_REDUCE_MAX) != 0u;
  const uint base = (p.flags & BUBBLES_VISC_REDUCE_SLOT1) != 0u ? p.groups : 0u;
  double acc = 0.0LF;
  for (uint k = t; k < p.groups; k += BUBBLES_LOCAL_1D) {
    const double v = partial[base + k];
    acc = is_max ? visc_nan_max(acc, v) : acc + v;
  }
  s[t] = acc;
  barrier();
  for (uint w = BUBBLES_LOCAL_1D / 2; w > 0; w >>= 1) {
    if (t < w) s[t] = is_max ? visc_nan_max(s[t], s[t + w]) : s[t] + s[t + w];
    barrier();
  }
  if (t == 0) status[p.slot] = s[0];
}
