#version 450
// MultigridPreconditioner::solve_coarsest: x = A^{-1} b on the coarsest fluid cells (the
// inverse from pressure_mg_coarsest_factor, products summed in double in index order);
// the caller zeroes x first. One thread per coarsest fluid cell.
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
layout(local_size_x = 64) in;
layout(push_constant) uniform Push { GpuCoarsest p; };
BUBBLES_BUFFER_RO(0, float, b);
BUBBLES_BUFFER_RO(1, uint, cells);
BUBBLES_BUFFER_RO(2, double, inv);
BUBBLES_BUFFER_RO(3, uint, count);
BUBBLES_BUFFER(4, float, x);
void main() {
  const uint n = count[0];
  const uint r = gl_GlobalInvocationID.x;
  if (r >= n) return;
  precise double s = 0.0;
  for (uint q = 0u; q < n; ++q) s += inv[r * n + q] * double(b[cells[q]]);
  x[cells[r]] = float(s);
}
