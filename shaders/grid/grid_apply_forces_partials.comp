#version 450
// Force phase of Simulation::step for one component (eq. 1, f term): u += dt (g + ext),
// ext = 0, and the impulse face_mass * dt * ext summed in double: workgroup w handles
// the BUBBLES_REDUCE_CHUNK elements from w * chunk, summing by a fixed tree into
// partial[op.offset + w] (grid_reduce_sum_final adds the partials up).
// op: n elements, a = dt (s), b = gravity component (m/s^2), scale = face mass (kg).
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuGridReduce op; };
BUBBLES_BUFFER(0, float, u);
BUBBLES_BUFFER(1, float, ext);
BUBBLES_BUFFER_WO(2, double, partial);
shared double s[BUBBLES_LOCAL_1D];
void main() {
  const uint t = gl_LocalInvocationID.x;
  const uint base = gl_WorkGroupID.x * BUBBLES_REDUCE_CHUNK;
  const double mass = packDouble2x32(uvec2(op.scale_lo, op.scale_hi));
  precise const double mdt = mass * double(op.a);
  precise double acc = 0.0;
  for (uint k = t; k < BUBBLES_REDUCE_CHUNK; k += BUBBLES_LOCAL_1D) {
    const uint n = base + k;
    if (n < op.n) {
      const float e = ext[n];
      precise const float accel = op.b + e;
      precise const float v = u[n] + op.a * accel;
      u[n] = v;
      ext[n] = 0.0;
      precise const double imp = mdt * double(e);
      acc += imp;
    }
  }
  s[t] = acc;
  barrier();
  for (uint w = BUBBLES_LOCAL_1D / 2; w > 0; w >>= 1) {
    if (t < w) s[t] += s[t + w];
    barrier();
  }
  if (t == 0) partial[op.offset + gl_WorkGroupID.x] = s[0];
}
