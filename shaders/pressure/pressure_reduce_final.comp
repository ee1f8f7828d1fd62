#version 450
// Second pass of the CG reductions, one workgroup over op.count partials (fixed strided
// order, fixed tree), written into the status block:
//   mode 0: sum -> status[op.slot]          mode 1: max (NaN wins) -> status[op.slot]
//   mode 2: pq = sum; alpha = rz / pq when pq > 0 and pq, rz are finite, else 0
//   mode 3: rz = sum (first direction)      mode 4: beta = sum / rz; rz = sum
//   mode 5: rmax = max(rmax, |sum|) (pinned residual of an enclosed region)
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuCgOp op; };
BUBBLES_BUFFER_RO(0, double, partial);
BUBBLES_BUFFER(1, double, status);
shared double s[BUBBLES_LOCAL_1D];
shared uint bad;
bool finite(double v) { return !isnan(v) && !isinf(v); }
void main() {
  const uint t = gl_LocalInvocationID.x;
  const bool is_max = op.mode == 1;
  if (t == 0u) bad = 0u;
  barrier();
  double acc = 0.0;
  for (uint k = t; k < op.count; k += BUBBLES_LOCAL_1D) {
    const double v = partial[k];
    if (is_max) {
      if (isnan(v)) bad = 1u;
      acc = acc < v ? v : acc;
    } else {
      acc += v;
    }
  }
  s[t] = acc;
  barrier();
  for (uint w = BUBBLES_LOCAL_1D / 2; w > 0; w >>= 1) {
    if (t < w) s[t] = is_max ? (s[t] < s[t + w] ? s[t + w] : s[t]) : s[t] + s[t + w];
    barrier();
  }
  if (t != 0u) return;
  const double v = s[0];
  const double zero = 0.0;
  if (op.mode == 0) {
    status[op.slot] = v;
  } else if (op.mode == 1) {
    status[op.slot] = bad != 0u ? zero / zero : v;
  } else if (op.mode == 2) {
    const double rz = status[BUBBLES_CG_RZ];
    status[BUBBLES_CG_PQ] = v;
    status[BUBBLES_CG_ALPHA] = (finite(v) && finite(rz) && v > 0.0) ? rz / v : 0.0;
  } else if (op.mode == 3) {
    status[BUBBLES_CG_RZ] = v;
  } else if (op.mode == 4) {
    status[BUBBLES_CG_BETA] = v / status[BUBBLES_CG_RZ];
    status[BUBBLES_CG_RZ] = v;
  } else {
    const double a = abs(v), m = status[BUBBLES_CG_RMAX];
    status[BUBBLES_CG_RMAX] = m < a ? a : m;
  }
}
