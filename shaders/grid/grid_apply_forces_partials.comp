#version 450
// Force phase of Simulation::step for one component (eq. 1, f term; face_forces.h):
// u += dt (g + cap(ext)), cap(e) = e clamped to [-max_accel, max_accel], ext = 0, the
// clamped faces counted into capped[0], and the impulse face_mass * dt * cap(ext) summed
// in double: workgroup w handles the BUBBLES_REDUCE_CHUNK elements from w * chunk, summing
// by a fixed tree into partial[op.red.offset + w] (grid_reduce_sum_final adds them up).
// op.red: n elements, a = dt (s), b = gravity component (m/s^2), scale = face mass (kg).
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuApplyForces op; };
BUBBLES_BUFFER(0, float, u);
BUBBLES_BUFFER(1, float, ext);
BUBBLES_BUFFER_WO(2, double, partial);
BUBBLES_BUFFER(3, uint, capped);
shared double s[BUBBLES_LOCAL_1D];
shared uint sc[BUBBLES_LOCAL_1D];
void main() {
  const uint t = gl_LocalInvocationID.x;
  const uint base = gl_WorkGroupID.x * BUBBLES_REDUCE_CHUNK;
  const double mass = packDouble2x32(uvec2(op.red.scale_lo, op.red.scale_hi));
  const float amax = op.max_accel;
  precise const double mdt = mass * double(op.red.a);
  precise double acc = 0.0;
  uint count = 0u;
  for (uint k = t; k < BUBBLES_REDUCE_CHUNK; k += BUBBLES_LOCAL_1D) {
    const uint n = base + k;
    if (n < op.red.n) {
      const float raw = ext[n];
      // cap_reaction: the same comparisons as the CPU (a NaN passes, uncounted).
      float e = raw;
      if (raw > amax) e = amax;
      else if (raw < -amax) e = -amax;
      if (raw > amax || raw < -amax) count += 1u;
      precise const float accel = op.red.b + e;
      precise const float v = u[n] + op.red.a * accel;
      u[n] = v;
      ext[n] = 0.0;
      precise const double imp = mdt * double(e);
      acc += imp;
    }
  }
  s[t] = acc;
  sc[t] = count;
  barrier();
  for (uint w = BUBBLES_LOCAL_1D / 2; w > 0; w >>= 1) {
    if (t < w) {
      s[t] += s[t + w];
      sc[t] += sc[t + w];
    }
    barrier();
  }
  if (t == 0) {
    partial[op.red.offset + gl_WorkGroupID.x] = s[0];
    if (sc[0] != 0u) atomicAdd(capped[0], sc[0]);
  }
}
