#version 450
// level_set_volume (sim/levelset/level_set.cpp), first pass: sum over cells of
// 1 - H_eps(phi) in double (smeared Heaviside, Sussman, Smereka & Osher 1994), cells with
// mask != 0 counting nothing when op.flags & 1; per BUBBLES_REDUCE_CHUNK cells by a fixed
// tree into partial[op.offset + w] (op.flags & 4: in the CPU's sequential order instead).
// op.a = eps (m). With op.flags & 2 the sum is of the smeared delta times op.b (the cell
// volume, per element as the CPU multiplies) instead (smeared_delta: the interface area of Simulation::correct_volume;
// GLSL has no double sin/cos, and its float ones are not correctly rounded, so both are
// evaluated here from a double series: the sine rounded to float matches the CPU's sinf to
// its rounding, the cosine is the CPU's double cos to ~1e-16).
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuGridReduce op; };
BUBBLES_BUFFER_RO(0, float, phi);
BUBBLES_BUFFER_RO(1, uint, mask);
BUBBLES_BUFFER_WO(2, double, partial);
shared double s[BUBBLES_LOCAL_1D];
#include "grid/heaviside.glsl"
/// smeared_delta (level_set.cpp): (1 + cos(pi phi/eps)) / (2 eps) inside the band (1/m).
double delta(float x, float eps) {
  if (!(abs(x) < eps)) return 0.0;
  const double pi = 3.14159265358979323846LF;
  return (1.0 + cos_d(pi * double(x) / double(eps))) / (2.0 * double(eps));
}
void main() {
  const uint t = gl_LocalInvocationID.x;
  const uint base = gl_WorkGroupID.x * BUBBLES_REDUCE_CHUNK;
  const bool area = (op.flags & 2u) != 0u, masked = (op.flags & 1u) != 0u;
  if ((op.flags & 4u) != 0u) {
    // The CPU's order (parallel_reduce: one chunk of 4096, summed in index order), so the
    // sum is bitwise the CPU's: one thread per chunk (these sums run twice per step).
    if (t != 0u) return;
    precise double acc = 0.0;
    for (uint k = 0u; k < BUBBLES_REDUCE_CHUNK; ++k) {
      const uint n = base + k;
      if (n >= op.n) break;
      if (masked && mask[n] != 0u) continue;
      acc += area ? delta(phi[n], op.a) * double(op.b) : 1.0 - double(heaviside(phi[n], op.a));
    }
    partial[op.offset + gl_WorkGroupID.x] = acc;
    return;
  }
  precise double acc = 0.0;
  for (uint k = t; k < BUBBLES_REDUCE_CHUNK; k += BUBBLES_LOCAL_1D) {
    const uint n = base + k;
    if (n < op.n && !(masked && mask[n] != 0u))
      acc += area ? delta(phi[n], op.a) * double(op.b) : 1.0 - double(heaviside(phi[n], op.a));
  }
  s[t] = acc;
  barrier();
  for (uint w = BUBBLES_LOCAL_1D / 2; w > 0; w >>= 1) {
    if (t < w) s[t] += s[t + w];
    barrier();
  }
  if (t == 0) partial[op.offset + gl_WorkGroupID.x] = s[0];
}
