#version 450
// ReactionAccumulator::apply_to: a[f] += float(J[f] / (rho dx^3 dt_grid)) where J[f] != 0.
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
#include "layout/sph_bubble.h"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuBubbleReaction op; };
BUBBLES_BUFFER_RO(0, double, J);
BUBBLES_BUFFER(1, float, accel);
void main() {
  const uint fi = gl_GlobalInvocationID.x;
  if (fi >= op.n) return;
  const double j = J[fi];
  if (j == 0.0LF) return;
  precise double v = j * packDouble2x32(uvec2(op.d_lo, op.d_hi));
  precise float r = accel[fi] + float(v);
  accel[fi] = r;
}
