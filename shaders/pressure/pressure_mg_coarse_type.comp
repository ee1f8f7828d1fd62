#version 450
// MultigridPreconditioner::build_coarse_level, types: coarse ghosts are Dirichlet outside
// open walls and Neumann otherwise; an interior coarse cell is Dirichlet if any child is,
// else fluid if any child is, else Neumann (McAdams et al. 2010). One thread per padded
// coarse cell.
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/pressure.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuPoissonTransfer t; };
BUBBLES_BUFFER_RO(0, uint, ftype);
BUBBLES_BUFFER_WO(1, uint, ctype);
void main() {
  const ivec3 q = ivec3(gl_GlobalInvocationID) - 1;
  if (q.x > t.cnx || q.y > t.cny || q.z > t.cnz) return;
  const ivec3 cres = ivec3(t.cnx, t.cny, t.cnz);
  const uint c = padded_index(q.x, q.y, q.z, t.cnx, t.cny);
  for (int a = 0; a < 3; ++a) {
    if (q[a] < 0 || q[a] >= cres[a]) {
      ctype[c] = t.open[2 * a + (q[a] < 0 ? 0 : 1)] != 0 ? BUBBLES_POISSON_DIRICHLET : BUBBLES_POISSON_NEUMANN;
      return;
    }
  }
  const ivec3 co = ivec3(t.cx, t.cy, t.cz);
  const ivec3 fres = ivec3(t.fnx, t.fny, t.fnz);
  ivec3 lo, hi;
  for (int a = 0; a < 3; ++a) {
    lo[a] = co[a] != 0 ? 2 * q[a] : q[a];
    hi[a] = co[a] != 0 ? min(2 * q[a] + 1, fres[a] - 1) : q[a];
  }
  bool any_dirichlet = false, any_fluid = false;
  for (int k = lo.z; k <= hi.z; ++k)
    for (int j = lo.y; j <= hi.y; ++j)
      for (int i = lo.x; i <= hi.x; ++i) {
        const uint ty = ftype[padded_index(i, j, k, t.fnx, t.fny)];
        any_dirichlet = any_dirichlet || ty == BUBBLES_POISSON_DIRICHLET;
        any_fluid = any_fluid || ty == BUBBLES_POISSON_FLUID;
      }
  ctype[c] = any_dirichlet ? BUBBLES_POISSON_DIRICHLET : (any_fluid ? BUBBLES_POISSON_FLUID : BUBBLES_POISSON_NEUMANN);
}
