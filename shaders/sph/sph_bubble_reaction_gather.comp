#version 450
// Reaction spreading, per face of axis op.axis (ReactionAccumulator::add_impulses as a
// gather): J[f] += the terms of every bubble whose stencil holds face f. Such bubbles
// have their base cell in f + {-1, 0, 1}^3 ({-1, 0} along a; grid_transfer.cpp,
// stencil_base); they are visited cell by cell (z, y, x) and in ascending index within a
// cell, and summed in double: a fixed order, so the result is deterministic. Blocked
// faces get nothing; faces with no bubble binned nearby return at once.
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
BUBBLES_BUFFER_RO(3, uint, mask);
BUBBLES_BUFFER_RO(4, double, coef);
BUBBLES_BUFFER_RO(5, uint, mode);
BUBBLES_BUFFER_RO(6, uint, cell_start);  // DeviceNeighborGrid::cell_start (cells + 1)
BUBBLES_BUFFER_RO(7, uint, order);       // DeviceNeighborGrid::sorted (ascending per cell)
BUBBLES_BUFFER(8, double, J);
BUBBLES_BUFFER_RO(9, uint, near_count);

void main() {
  const uint fi = gl_GlobalInvocationID.x;
  if (fi >= op.n) return;
  const int a = op.axis;
  if (op.masked != 0u && mask[fi] != 0u) return;
  const ivec3 nr = face_res(op.grid, a);
  const ivec3 res = grid_res(op.grid);
  const ivec3 f = array_coord(nr, fi);
  // Bubbles binned in the 3x3x3 cells around min(f, res - 1), a superset of the candidates.
  if (near_count[array_index(res, min(f, res - ivec3(1)))] == 0u) return;
  precise double sum = 0.0LF;
  bool any_term = false;
  // Along axis a the base is the lower index B of the bubble's own component stencil,
  // whose faces are B and B + 1: only f - 1 and f; along the other axes f - 1 .. f + 1.
  ivec3 top = ivec3(1);
  top[a] = 0;
  for (int dz = -1; dz <= top.z; ++dz)
    for (int dy = -1; dy <= top.y; ++dy)
      for (int dx = -1; dx <= top.x; ++dx) {
        const ivec3 cell = f + ivec3(dx, dy, dz);
        if (any(lessThan(cell, ivec3(0))) || any(greaterThanEqual(cell, res))) continue;
        const uint ci = array_index(res, cell);
        const uint b = cell_start[ci], e = cell_start[ci + 1];
        for (uint s = b; s < e; ++s) {
          const uint q = order[s];
          const uint md = mode[3 * q + uint(a)];
          if (md == 0u) continue;
          vec3 c = to_cell_space(op.grid, vec3(px[q], py[q], pz[q]));
          precise float qa = c[a] + 0.5;
          c[a] = qa;
          ivec3 lo, hi;
          vec3 t;
          for (int d = 0; d < 3; ++d) {
            const float top = float(nr[d] - 1);
            float v = c[d] > 0.0 ? c[d] : 0.0;
            v = v < top ? v : top;
            lo[d] = min(int(v), max(nr[d] - 2, 0));
            hi[d] = min(lo[d] + 1, nr[d] - 1);
            precise float tt = v - float(lo[d]);
            t[d] = tt;
          }
          const double cf = coef[3 * q + uint(a)];
          for (int k = 0; k < 8; ++k) {
            const ivec3 fk = ivec3((k & 1) != 0 ? hi.x : lo.x, (k & 2) != 0 ? hi.y : lo.y, (k & 4) != 0 ? hi.z : lo.z);
            if (fk != f) continue;
            precise double wx = (k & 1) != 0 ? double(t.x) : 1.0LF - double(t.x);
            precise double wy = (k & 2) != 0 ? double(t.y) : 1.0LF - double(t.y);
            precise double wz = (k & 4) != 0 ? double(t.z) : 1.0LF - double(t.z);
            precise double w = wx * wy * wz;
            sum += (md == 2u ? 1.0LF : w) * cf;
            any_term = true;
          }
        }
      }
  if (any_term) J[fi] += sum;
}
