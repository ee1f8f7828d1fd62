#version 450
// Reinitialisation, step 2 (reinitialize.cpp: sweep_sign / refine_second_order): one
// hyperplane of one Gauss-Seidel sweep, both signs at once (a non-frozen cell's 6
// neighbours share its sign; the other sign's cells within 2 along an axis are frozen),
// first order (p.round >= 0) or second order (p.round < 0). In sweep direction dir,
// cells on plane i'+j'+k' = P read only planes P-1, P-2 (already swept) and P+1, P+2
// (not yet), exactly as in the sequential sweep, so plane-by-plane dispatch reproduces
// it (Detrixhe, Gibou & Min 2013, JCP 237:46).
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
#include "common/grid.glsl"
#include "levelset/levelset_reinit.glsl"
layout(local_size_x = BUBBLES_PLANE_LOCAL_X, local_size_y = BUBBLES_PLANE_LOCAL_Y) in;
layout(push_constant) uniform Push { GpuReinitParams p; };
BUBBLES_BUFFER_RO(0, float, phi);
BUBBLES_BUFFER_RO(1, uint, frozen);
BUBBLES_BUFFER(2, float, d);
BUBBLES_BUFFER(3, uint, flags);
#include "levelset/levelset_reinit_update.glsl"
void main() {
  ivec3 c;
  if (!plane_cell(p, gl_GlobalInvocationID.xy, c)) return;
  if (p.round >= 0)
    first_order_update(c);
  else
    second_order_update(c);
}
