#version 450
// Reinitialisation, step 1 (reinitialize.cpp: interface_distance): per cell, the frozen
// distance of an interface cell (frozen = 1, d = min(dist, far)), else d = far,
// frozen = 0. Mirrors crossing_fraction / interface_distance operation for operation
// (the |grad phi| estimate in double, as on the CPU).
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
#include "common/grid.glsl"
#include "levelset/levelset_reinit.glsl"
layout(local_size_x = BUBBLES_LOCAL_3D_X, local_size_y = BUBBLES_LOCAL_3D_Y, local_size_z = BUBBLES_LOCAL_3D_Z) in;
layout(push_constant) uniform Push { GpuReinitParams p; };
BUBBLES_BUFFER_RO(0, float, phi);
BUBBLES_BUFFER_WO(1, float, d);
BUBBLES_BUFFER_WO(2, uint, frozen);

float minmod(float a, float b) {
  precise const float ab = a * b;
  return ab <= 0.0 ? 0.0 : (abs(a) < abs(b) ? a : b);
}

/// crossing_fraction (Min 2010 subcell crossing); has_*: whether before/after exist.
float crossing_fraction(float p0, float p1, bool has_before, float before, bool has_after, float after) {
  float dd = 0.0;
  if (has_before && has_after) {
    precise const float d0 = before - 2.0 * p0 + p1;
    precise const float d1 = p0 - 2.0 * p1 + after;
    dd = minmod(d0, d1);
  }
  precise const float lin = p0 / (p0 - p1);
  precise const float c2 = 0.5 * dd;
  precise const float c1 = p1 - p0 - c2;
  const float c0 = p0;
  precise const float tol = 1e-6 * abs(p1 - p0);
  if (abs(c2) <= tol) return lin;
  precise const float disc = c1 * c1 - 4.0 * c2 * c0;
  if (disc < 0.0) return lin;
  const float root = sqrt(disc);
  const float signed_root = (floatBitsToUint(c1) >> 31) != 0u ? -root : root;  // copysign
  precise const float qq = -0.5 * (c1 + signed_root);
  precise const float r0 = qq / c2;
  precise const float r1q = c0 / qq;
  const float r1 = qq != 0.0 ? r1q : r0;
  if (r0 >= 0.0 && r0 <= 1.0) return r0;
  if (r1 >= 0.0 && r1 <= 1.0) return r1;
  return lin;
}

float phi_at(ivec3 n, ivec3 c) { return phi[array_index(n, c)]; }

/// interface_distance: frozen distance (m) of cell c, or -1.
float interface_distance(ivec3 n, ivec3 c) {
  const float pc = phi_at(n, c);
  if (pc == 0.0) return 0.0;
  const bool neg = pc < 0.0;
  float cap = 2.0;
  precise double grad2 = 0.0lf;
  float jump = 0.0;
  for (int a = 0; a < 3; ++a) {
    if (n[a] <= 1) continue;
    ivec3 o = ivec3(0);
    o[a] = 1;
    const int m = c[a];
    const bool has_lo = m - 1 >= 0, has_hi = m + 1 < n[a];
    const bool has_lo2 = m - 2 >= 0, has_hi2 = m + 2 < n[a];
    const float lo = has_lo ? phi_at(n, c - o) : 0.0;
    const float hi = has_hi ? phi_at(n, c + o) : 0.0;
    const float lo2 = has_lo2 ? phi_at(n, c - 2 * o) : 0.0;
    const float hi2 = has_hi2 ? phi_at(n, c + 2 * o) : 0.0;
    if (has_lo && (lo < 0.0) != neg) cap = cpu_min(cap, crossing_fraction(pc, lo, has_hi, hi, has_lo2, lo2));
    if (has_hi && (hi < 0.0) != neg) cap = cpu_min(cap, crossing_fraction(pc, hi, has_lo, lo, has_hi2, hi2));
    if (has_lo && has_hi) {
      precise const float dj = (hi - pc) - (pc - lo);
      jump = cpu_max(jump, abs(dj));
    }
    const float span = float((has_lo ? 1 : 0) + (has_hi ? 1 : 0));
    precise const float diff = (has_hi ? hi : pc) - (has_lo ? lo : pc);
    precise const float slope_q = diff / span;
    const float slope = span > 0.0 ? slope_q : 0.0;
    grad2 += double(slope) * double(slope);
  }
  if (cap > 1.0) return -1.0;
  precise double dist = double(abs(pc));
  precise const double root = sqrt(grad2);
  precise const double grad = root / double(p.grid.dx);
  precise const double half_root = 0.5lf * root;
  const bool is_smooth = double(jump) <= half_root;
  if (is_smooth && grad > 0.0lf) {
    precise const double hi_end = 1.0lf + 0.1lf, lo_end = 1.0lf - 0.1lf;
    if (grad > hi_end) dist /= grad / hi_end;
    if (grad < lo_end) dist /= grad / lo_end;
  }
  precise const double capm = double(cap) * double(p.grid.dx);
  return float(capm < dist ? capm : dist);
}

void main() {
  const ivec3 n = grid_res(p.grid);
  const ivec3 c = ivec3(gl_GlobalInvocationID);
  if (any(greaterThanEqual(c, n))) return;
  const uint idx = array_index(n, c);
  const float dist = interface_distance(n, c);
  if (dist >= 0.0) {
    d[idx] = cpu_min(dist, p.far);
    frozen[idx] = 1u;
  } else {
    d[idx] = p.far;
    frozen[idx] = 0u;
  }
}
