#version 450
// One axis of the 3x3x3 box sum of the per-cell bubble counts: out[c] = in[c - e_a] +
// in[c] + in[c + e_a] (terms outside the grid omitted). Three passes give, per cell, the
// bubbles binned in its neighbourhood: the gather skips faces whose neighbourhood is empty.
// With op.masked == 1 `values` is a cell_start array (cells + 1) and the count of cell c
// is values[c + 1] - values[c].
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "layout/sph_bubble.h"
#include "common/grid.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuBubbleReaction op; };
BUBBLES_BUFFER_RO(0, uint, values);
BUBBLES_BUFFER_WO(1, uint, result);
uint value(uint i) { return op.masked == 1u ? values[i + 1] - values[i] : values[i]; }
void main() {
  const uint i = gl_GlobalInvocationID.x;
  if (i >= op.n) return;
  const ivec3 res = grid_res(op.grid);
  const ivec3 c = array_coord(res, i);
  const int a = op.axis;
  ivec3 e = ivec3(0);
  e[a] = 1;
  uint s = value(i);
  if (c[a] > 0) s += value(array_index(res, c - e));
  if (c[a] < res[a] - 1) s += value(array_index(res, c + e));
  result[i] = s;
}
