#version 450
// MultigridPreconditioner::factor_coarsest with variable coefficients (two-phase), as
// pressure_mg_coarsest_factor.comp but the off-diagonal of the face at the upper cell p
// along a is -coef_a[p]. One workgroup: the list of the
// coarsest fluid cells (diag != 0, in index order), the dense matrix, its Cholesky factor
// A = L L^T (column by column: every entry is the CPU's expression with the same order of
// subtractions, in double), and from it the explicit inverse A^{-1} (one column per
// thread), so each V-cycle's coarsest solve is one parallel matrix-vector product.
// flag: status[BUBBLES_CG_FLAGS] = 1 on a non-positive pivot (the CPU throws there).
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
#include "common/pressure.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuCoarsest p; };
BUBBLES_BUFFER_RO(0, float, diag);
BUBBLES_BUFFER(1, uint, cells);
BUBBLES_BUFFER(2, double, chol);
BUBBLES_BUFFER(3, double, inv);
BUBBLES_BUFFER(4, double, status);
BUBBLES_BUFFER(5, uint, count);
BUBBLES_BUFFER_RO(6, float, cx);
BUBBLES_BUFFER_RO(7, float, cy);
BUBBLES_BUFFER_RO(8, float, cz);
shared uint s_n;
void main() {
  const uint t = gl_LocalInvocationID.x;
  if (t == 0u) {
    uint n = 0u;
    for (int k = 0; k < p.nz; ++k)
      for (int j = 0; j < p.ny; ++j)
        for (int i = 0; i < p.nx; ++i) {
          const uint c = padded_index(i, j, k, p.nx, p.ny);
          if (diag[c] != 0.0 && n < p.capacity) cells[n++] = c;
        }
    count[0] = n;
    s_n = n;
  }
  barrier();
  const uint n = s_n;
  const uint stride[3] = uint[3](1u, padded_sy(p.nx), padded_sz(p.nx, p.ny));
  for (uint r = t; r < n; r += BUBBLES_LOCAL_1D) {
    for (uint q = 0u; q < n; ++q) chol[r * n + q] = 0.0;
    chol[r * n + r] = double(diag[cells[r]]);
    for (uint q = 0u; q < r; ++q) {
      const uint d = cells[r] - cells[q];
      for (int a = 0; a < 3; ++a)
        if (d == stride[a]) chol[r * n + q] = -double(a == 0 ? cx[cells[r]] : (a == 1 ? cy[cells[r]] : cz[cells[r]]));
    }
  }
  barrier();
  for (uint q = 0u; q < n; ++q) {
    if (t == 0u) {
      precise double s = chol[q * n + q];
      for (uint m = 0u; m < q; ++m) s -= chol[q * n + m] * chol[q * n + m];
      if (!(s > 0.0)) {
        status[BUBBLES_CG_FLAGS] = 1.0;
        s = 1.0;
      }
      chol[q * n + q] = sqrt(s);
    }
    barrier();
    for (uint r = q + 1u + t; r < n; r += BUBBLES_LOCAL_1D) {
      precise double s = chol[r * n + q];
      for (uint m = 0u; m < q; ++m) s -= chol[r * n + m] * chol[q * n + m];
      chol[r * n + q] = s / chol[q * n + q];
    }
    barrier();
  }
  // Column e of A^{-1}: L y = e_e, then L^T x = y, as solve_coarsest, in place.
  for (uint e = t; e < n; e += BUBBLES_LOCAL_1D) {
    for (uint r = 0u; r < n; ++r) {
      precise double s = r == e ? 1.0 : 0.0;
      for (uint q = 0u; q < r; ++q) s -= chol[r * n + q] * inv[q * n + e];
      inv[r * n + e] = s / chol[r * n + r];
    }
    for (uint r = n; r-- > 0u;) {
      precise double s = inv[r * n + e];
      for (uint q = r + 1u; q < n; ++q) s -= chol[q * n + r] * inv[q * n + e];
      inv[r * n + e] = s / chol[r * n + r];
    }
  }
}
