#version 450
// Reinitialisation, step 2, for small grids: one workgroup runs a whole sweep, plane
// after plane (i'+j'+k' = 0, 1, ...), with a buffer memory barrier and a workgroup
// barrier between planes instead of one dispatch per plane. Same per-cell updates and
// plane order as levelset_reinit_sweep, so the same result (p.round < 0: second order).
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
#include "common/grid.glsl"
#include "levelset/levelset_reinit.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuReinitParams p; };
BUBBLES_BUFFER_RO(0, float, phi);
BUBBLES_BUFFER_RO(1, uint, frozen);
// coherent: other invocations of the workgroup read these after the barrier.
layout(std430, binding = 2) coherent buffer Buffer2 { float d[]; };
layout(std430, binding = 3) coherent buffer Buffer3 { uint flags[]; };
#include "levelset/levelset_reinit_update.glsl"
void main() {
  const int nx = p.grid.nx, ny = p.grid.ny, nz = p.grid.nz;
  const int planes = nx + ny + nz - 2;
  for (int plane = 0; plane < planes; ++plane) {
    const int k0 = max(0, plane - (nx - 1) - (ny - 1)), k1 = min(nz - 1, plane);
    const int j0 = max(0, plane - k1 - (nx - 1)), j1 = min(ny - 1, plane - k0);
    const int nj = j1 - j0 + 1, cells = nj * (k1 - k0 + 1);
    for (int e = int(gl_LocalInvocationID.x); e < cells; e += BUBBLES_LOCAL_1D) {
      const int tj = j0 + e % nj, tk = k0 + e / nj;
      const int ti = plane - tj - tk;
      if (ti < 0 || ti >= nx) continue;
      const ivec3 c = ivec3(p.dir_x > 0 ? ti : nx - 1 - ti, p.dir_y > 0 ? tj : ny - 1 - tj, p.dir_z > 0 ? tk : nz - 1 - tk);
      if (p.round >= 0)
        first_order_update(c);
      else
        second_order_update(c);
    }
    memoryBarrierBuffer();
    barrier();
  }
}
