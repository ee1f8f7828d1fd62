#version 450
// Reaction spreading, per bubble (ReactionAccumulator::add_impulses, grid_transfer.cpp):
// the centre of the base cell of its stencils (world m, binned by DeviceNeighborGrid with
// the simulation grid's cells) and, per axis a, how its impulse
// j_a = double(force_a) double(dt) reaches the faces: mode 0 none (j_a == 0 or all 8
// faces blocked: dropped), 1 weight w_k * coef (coef = j_a, or j_a / sum of the unblocked
// weights when some are blocked), 2 equal shares coef = j_a / n_open (the unblocked faces
// all weigh 0). totals[6n + a] = j_a (0 when j_a == 0), totals[6n + 3 + a] = dropped part.
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
#include "layout/sph_bubble.h"
#include "common/grid.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuBubbleReaction op; };
BUBBLES_BUFFER_RO(0, float, px);
BUBBLES_BUFFER_RO(1, float, py);
BUBBLES_BUFFER_RO(2, float, pz);
BUBBLES_BUFFER_RO(3, float, force);
BUBBLES_BUFFER_RO(4, uint, mask0);
BUBBLES_BUFFER_RO(5, uint, mask1);
BUBBLES_BUFFER_RO(6, uint, mask2);
BUBBLES_BUFFER_WO(7, float, bx);
BUBBLES_BUFFER_WO(8, float, by);
BUBBLES_BUFFER_WO(9, float, bz);
BUBBLES_BUFFER_WO(10, double, coef);
BUBBLES_BUFFER_WO(11, uint, mode);
BUBBLES_BUFFER_WO(12, double, totals);

uint blocked(int a, uint i) { return a == 0 ? mask0[i] : (a == 1 ? mask1[i] : mask2[i]); }

// face_stencil_cell_space: lower/upper index and weight t per axis b.
void face_stencil(int a, vec3 c0, out ivec3 lo, out ivec3 hi, out vec3 t) {
  vec3 c = c0;
  precise float q = c[a] + 0.5;
  c[a] = q;
  const ivec3 nr = face_res(op.grid, a);
  for (int b = 0; b < 3; ++b) {
    const float top = float(nr[b] - 1);
    float f = c[b] > 0.0 ? c[b] : 0.0;
    f = f < top ? f : top;
    lo[b] = min(int(f), max(nr[b] - 2, 0));
    hi[b] = min(lo[b] + 1, nr[b] - 1);
    precise float tt = f - float(lo[b]);
    t[b] = tt;
  }
}

void main() {
  const uint n = gl_GlobalInvocationID.x;
  if (n >= op.n) return;
  const vec3 c = to_cell_space(op.grid, vec3(px[n], py[n], pz[n]));
  ivec3 base;
  for (int a = 0; a < 3; ++a) {
    ivec3 lo, hi;
    vec3 t;
    face_stencil(a, c, lo, hi, t);
    base[a] = lo[a];
    precise double j = double(force[n * op.stride + op.offset + a]) * double(op.dt);
    uint md = 1u;
    double cf = j, dropped = 0.0LF;
    if (j == 0.0LF) {
      md = 0u;
    } else if (op.masked != 0u) {
      const ivec3 nr = face_res(op.grid, a);
      const double wx[2] = double[2](1.0LF - double(t.x), double(t.x)), wy[2] = double[2](1.0LF - double(t.y), double(t.y)),
                   wz[2] = double[2](1.0LF - double(t.z), double(t.z));
      precise double open_sum = 0.0LF;
      int n_open = 0;
      for (int k = 0; k < 8; ++k) {
        const ivec3 f = ivec3((k & 1) != 0 ? hi.x : lo.x, (k & 2) != 0 ? hi.y : lo.y, (k & 4) != 0 ? hi.z : lo.z);
        if (blocked(a, array_index(nr, f)) != 0u) continue;
        precise double w = wx[k & 1] * wy[(k >> 1) & 1] * wz[k >> 2];
        open_sum += w;
        ++n_open;
      }
      if (n_open == 0) {
        md = 0u;
        dropped = j;
      } else if (n_open < 8) {
        const bool equal = !(open_sum > 0.0LF);
        precise double sc = equal ? j / double(n_open) : j / open_sum;
        cf = sc;
        md = equal ? 2u : 1u;
      }
    }
    coef[3 * n + a] = cf;
    mode[3 * n + a] = md;
    totals[6 * n + a] = j;
    totals[6 * n + 3 + a] = dropped;
  }
  const vec3 centre = cell_center(op.grid, base);
  bx[n] = centre.x;
  by[n] = centre.y;
  bz[n] = centre.z;
}
