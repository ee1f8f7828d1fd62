#version 450
// One breadth-first ring of extrapolation.cpp extend_by_rings: every sample not yet
// known with known 6-neighbours takes their mean (neighbours summed in the order -x, +x,
// -y, +y, -z, +z, as valid_neighbour_mean) and becomes known in `next`. Reads only
// samples known before the ring, which the ring never writes, so f is updated in place.
// With BUBBLES_GRID_RING_ZERO_UNREACHED, samples still unknown after the ring are set to
// 0 (extrapolate_velocity's last step).
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/grid.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuExtendRing p; };
BUBBLES_BUFFER(0, float, f);
BUBBLES_BUFFER_RO(1, uint, known);
BUBBLES_BUFFER_WO(2, uint, next);
void main() {
  const ivec3 n = ivec3(p.nx, p.ny, p.nz);
  const ivec3 c = ivec3(gl_GlobalInvocationID);
  if (any(greaterThanEqual(c, n))) return;
  const uint e = array_index(n, c);
  const uint k = known[e];
  if (k != 0u) {
    next[e] = k;
    return;
  }
  bool reached = false;
  if ((p.mode & BUBBLES_GRID_RING_EXTEND) != 0u) {
    const ivec3 off[6] = ivec3[6](ivec3(-1, 0, 0), ivec3(1, 0, 0), ivec3(0, -1, 0), ivec3(0, 1, 0), ivec3(0, 0, -1),
                                  ivec3(0, 0, 1));
    precise float sum = 0.0;
    int count = 0;
    for (int q = 0; q < 6; ++q) {
      const ivec3 d = c + off[q];
      if (all(greaterThanEqual(d, ivec3(0))) && all(lessThan(d, n))) {
        const uint de = array_index(n, d);
        if (known[de] != 0u) {
          sum += f[de];
          ++count;
        }
      }
    }
    if (count > 0) {
      f[e] = sum / float(count);
      reached = true;
    }
  }
  next[e] = reached ? 1u : 0u;
  if (!reached && (p.mode & BUBBLES_GRID_RING_ZERO_UNREACHED) != 0u) f[e] = 0.0;
}
