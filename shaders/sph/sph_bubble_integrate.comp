#version 450
// One substep's per-bubble integration, BubbleSystem::substep (sim/sph/bubble_system.cpp)
// operation for operation: the non-exchanged forces of add_bubble_coupling_forces with
// drag and lift off (buoyancy volume/terminal §4.4, disturbance §4.3 for lone bubbles)
// added to the pair forces in fx..fz, the water feedback and self-induced correction
// (reaction_feedback.h, self_induced.h), lift eq. (6), the velocity update implicit in
// drag eq. (5), the slip cap and the reaction impulse J = -(m dv - dt F_nw) in double.
// Writes v, f = F_nw, the scratch record's J (and own impulse), the trail, counters[SLIP].
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#extension GL_ARB_gpu_shader_int64 : require
#include "layout.h"
#include "layout/sph_bubble.h"
#include "common/grid.glsl"
#include "sph/sph_bubble_common.glsl"
#include "sph/sph_bubble_fp64.glsl"
#include "sph/sph_bubble_rng.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuBubbleIntegrate P; };
BUBBLES_BUFFER_RO(0, float, px);
BUBBLES_BUFFER_RO(1, float, py);
BUBBLES_BUFFER_RO(2, float, pz);
BUBBLES_BUFFER(3, float, pvx);
BUBBLES_BUFFER(4, float, pvy);
BUBBLES_BUFFER(5, float, pvz);
BUBBLES_BUFFER_RO(6, float, radius);
BUBBLES_BUFFER(7, float, pfx);
BUBBLES_BUFFER(8, float, pfy);
BUBBLES_BUFFER(9, float, pfz);
BUBBLES_BUFFER(10, float, scratch);
BUBBLES_BUFFER(11, GpuOwnTrail, trails);
BUBBLES_BUFFER_RO(12, double, rconst);
BUBBLES_BUFFER_RO(13, uint, ids);
BUBBLES_BUFFER_RO(14, uint, others);
BUBBLES_BUFFER(15, uint, counters);

bool on(uint f) { return (P.flags & f) != 0u; }

// DragKEvaluator::with_shape (bubble_forces.h).
double drag_k_with_shape(double r, double speed, double shape) {
  if (on(BUBBLES_INT_DRAG_CONSTANT)) return double(P.drag_k);
  precise double re = unpack_double(P.re_lo, P.re_hi) * max(speed, 1e-9LF) * (2.0LF * r);
  precise double schiller = 1.0LF + 0.15LF * pow_0687(re);
  precise double sphere = on(BUBBLES_INT_CLEAN) ? min(16.0LF / re * schiller, 48.0LF / re) : 24.0LF / re * schiller;
  precise double k = unpack_double(P.kcd_lo, P.kcd_hi) * max(sphere, shape);
  return k;
}

// HatOverlapAt (self_induced.h).
struct Hat {
  float i0, f;
};
Hat hat_at(float s) {
  Hat h;
  h.i0 = float(int(s));
  if (h.i0 > s) h.i0 -= 1.0;
  precise float f = s - h.i0;
  h.f = f;
  return h;
}
float hat_value(Hat h, float t) {
  precise float a = 1.0 - abs(t - h.i0), b = 1.0 - abs(t - h.i0 - 1.0);
  precise float v = (1.0 - h.f) * (a > 0.0 ? a : 0.0) + h.f * (b > 0.0 ? b : 0.0);
  return v;
}
vec3 trail_tag(GpuOwnTrail tr, uint h) { return vec3(tr.tag[3 * h], tr.tag[3 * h + 1], tr.tag[3 * h + 2]); }
vec3 trail_imp(GpuOwnTrail tr, uint h) { return vec3(tr.imp[3 * h], tr.imp[3 * h + 1], tr.imp[3 * h + 2]); }
vec3 trail_drift(GpuOwnTrail tr) { return vec3(tr.drift[0], tr.drift[1], tr.drift[2]); }

// self_induced_velocity(tr, c, dx, inv_mass, from, to).
vec3 self_induced_velocity(GpuOwnTrail tr, vec3 c, float dx, float inv_mass, uint from, uint to) {
  precise vec3 u = vec3(0.0);
  if (from >= to) return u;
  precise float inv_dx = 1.0 / dx;
  Hat centre[3], face[3];
  for (int d = 0; d < 3; ++d) {
    centre[d] = hat_at(c[d]);
    precise float cf = c[d] + 0.5;
    face[d] = hat_at(cf);
  }
  const vec3 drift = trail_drift(tr);
  for (uint h = from; h < to; ++h) {
    precise vec3 y = c - (drift - trail_tag(tr, h)) * inv_dx;
    float kc[3], kf[3];
    for (int d = 0; d < 3; ++d) {
      kc[d] = hat_value(centre[d], y[d]);
      precise float yf = y[d] + 0.5;
      kf[d] = hat_value(face[d], yf);
    }
    const vec3 imp = trail_imp(tr, h);
    u.x += imp.x * kf[0] * kc[1] * kc[2];
    u.y += imp.y * kc[0] * kf[1] * kc[2];
    u.z += imp.z * kc[0] * kc[1] * kf[2];
  }
  precise vec3 r = u * inv_mass;
  return r;
}

void merge_into(inout GpuOwnTrail tr, uint h, vec3 tag2, vec3 imp2) {
  const vec3 tag = trail_tag(tr, h), imp = trail_imp(tr, h);
  const float a = length3(imp), b = length3(imp2);
  precise float ab = a + b;
  precise vec3 t = tag;
  if (ab > 0.0) {
    precise float inv = 1.0 / ab;
    t = (tag * a + tag2 * b) * inv;
  }
  precise vec3 s = imp + imp2;
  for (int d = 0; d < 3; ++d) {
    tr.tag[3 * h + d] = t[d];
    tr.imp[3 * h + d] = s[d];
  }
}
void trail_copy(inout GpuOwnTrail tr, uint to, uint from) {
  for (int d = 0; d < 3; ++d) {
    tr.tag[3 * to + d] = tr.tag[3 * from + d];
    tr.imp[3 * to + d] = tr.imp[3 * from + d];
  }
}

// record_own_impulse(tr, J, dx).
void record_own_impulse(inout GpuOwnTrail tr, vec3 J, float dx) {
  const vec3 drift = trail_drift(tr);
  uint w = 0u, current_from = 0u;
  precise float two_dx = 2.0 * dx;
  for (uint h = 0u; h < tr.count; ++h) {
    precise vec3 off = drift - trail_tag(tr, h);
    if (abs(off.x) < two_dx && abs(off.y) < two_dx && abs(off.z) < two_dx) {
      trail_copy(tr, w, h);
      ++w;
    }
    if (h + 1u == tr.current_from) current_from = w;
  }
  tr.count = w;
  tr.current_from = current_from;
  if (tr.count > tr.current_from) {
    precise vec3 off = drift - trail_tag(tr, tr.count - 1u);
    precise float m = 0.25 * dx;
    if (abs(off.x) < m && abs(off.y) < m && abs(off.z) < m) {
      merge_into(tr, tr.count - 1u, drift, J);
      return;
    }
  }
  if (tr.count == uint(BUBBLES_TRAIL_CAP)) {
    merge_into(tr, 0u, trail_tag(tr, 1u), trail_imp(tr, 1u));
    for (uint h = 1u; h + 1u < tr.count; ++h) trail_copy(tr, h, h + 1u);
    --tr.count;
    tr.current_from = tr.current_from >= 2u ? tr.current_from - 1u : 0u;
  }
  for (int d = 0; d < 3; ++d) {
    tr.tag[3 * tr.count + d] = drift[d];
    tr.imp[3 * tr.count + d] = J[d];
  }
  ++tr.count;
}

void main() {
  const uint n = gl_GlobalInvocationID.x;
  if (n >= P.n) return;
  const uint s = n * BUBBLES_SCRATCH_FLOATS;
  const uint rc = n * BUBBLES_RCONST_DOUBLES;
  const float r = radius[n];
  const float m = float(rconst[rc + BUBBLES_RCONST_MASS]);
  const float V = float(rconst[rc + BUBBLES_RCONST_VOLUME]);
  precise float inv_m = 1.0 / m;
  const vec3 v = vec3(pvx[n], pvy[n], pvz[n]);
  const vec3 u_at = vec3(scratch[s + BUBBLES_SCRATCH_U], scratch[s + BUBBLES_SCRATCH_U + 1], scratch[s + BUBBLES_SCRATCH_U + 2]);
  const vec3 up = vec3(P.up[0], P.up[1], P.up[2]);

  // add_bubble_coupling_forces with drag and lift off, kAdd onto the pair forces.
  precise vec3 f = vec3(0.0);
  if (on(BUBBLES_INT_BUOYANCY)) {
    if (!on(BUBBLES_INT_TERMINAL)) {
      precise float sc = -P.drho * V;
      f += vec3(P.gravity[0], P.gravity[1], P.gravity[2]) * sc;
    } else {
      precise vec3 v_rel0 = v - u_at;
      precise float v_up = v_rel0.x * up.x + v_rel0.y * up.y + v_rel0.z * up.z;
      const float u_t = float(rconst[rc + BUBBLES_RCONST_UT]);
      precise float mag = 0.0 + P.k_t * m * (u_t - v_up);
      f += up * mag;
    }
  }
  if (on(BUBBLES_INT_DISTURBANCE) && (!on(BUBBLES_INT_HAVE_OTHERS) || others[n] == 0u)) {
    const uint64_t seed = packUint2x32(uvec2(P.seed_lo, P.seed_hi));
    const uint64_t step = packUint2x32(uvec2(P.step_lo, P.step_hi));
    f += disturbance_force(seed, uint64_t(ids[n]), step, P.dist_accel, m);
  }
  f += vec3(pfx[n], pfy[n], pfz[n]);
  precise vec3 f_nw = f;
  if (on(BUBBLES_INT_BUOYANCY) && on(BUBBLES_INT_TERMINAL) && on(BUBBLES_INT_DRAG))
    f_nw += up * float(rconst[rc + BUBBLES_RCONST_DRAG_UT]);

  // Water feedback and self-induced correction.
  precise vec3 du = vec3(0.0), lambda_inv_M = vec3(0.0), u_water = vec3(0.0);
  GpuOwnTrail tr;
  const bool self_correct = on(BUBBLES_INT_FEEDBACK) && on(BUBBLES_INT_SELF);
  if (self_correct) tr = trails[n];
  if (on(BUBBLES_INT_FEEDBACK)) {
    const vec3 inv_M = vec3(scratch[s + BUBBLES_SCRATCH_INV_M], scratch[s + BUBBLES_SCRATCH_INV_M + 1],
                            scratch[s + BUBBLES_SCRATCH_INV_M + 2]);
    const vec3 own = vec3(scratch[s + BUBBLES_SCRATCH_OWN], scratch[s + BUBBLES_SCRATCH_OWN + 1],
                          scratch[s + BUBBLES_SCRATCH_OWN + 2]);
    du = vec3(scratch[s + BUBBLES_SCRATCH_DU], scratch[s + BUBBLES_SCRATCH_DU + 1], scratch[s + BUBBLES_SCRATCH_DU + 2]);
    u_water = u_at + du;
    precise vec3 u_self = vec3(0.0), u_self_now = vec3(0.0);
    if (self_correct) {
      const vec3 c = to_cell_space(P.grid, vec3(px[n], py[n], pz[n]));
      u_self = self_induced_velocity(tr, c, P.grid.dx, P.inv_cell_mass, 0u, tr.current_from);
      u_self_now = self_induced_velocity(tr, c, P.grid.dx, P.inv_cell_mass, tr.current_from, tr.count);
    }
    for (int a = 0; a < 3; ++a) {
      precise float mi = m * inv_M[a];
      const float lambda = min(1.0, mi);
      precise float oml = 1.0 - lambda;
      if (self_correct) u_self[a] += oml * u_self_now[a];
      else du[a] -= oml * own[a] * inv_M[a];
      lambda_inv_M[a] = lambda * inv_M[a];
    }
    if (self_correct) {
      const float cap = length3(v - u_water), us = length3(u_self);
      if (us > cap) {
        precise float q = cap / us;
        u_self *= q;
      }
      du -= u_self;
    }
  }
  precise vec3 uu = u_at + du;
  precise vec3 v_rel = v - uu;
  precise vec3 fl = f_nw;
  if (on(BUBBLES_INT_LIFT)) {
    const vec3 w = vec3(scratch[s + BUBBLES_SCRATCH_W], scratch[s + BUBBLES_SCRATCH_W + 1], scratch[s + BUBBLES_SCRATCH_W + 2]);
    precise vec3 cr = vec3(v_rel.y * w.z - v_rel.z * w.y, v_rel.z * w.x - v_rel.x * w.z, v_rel.x * w.y - v_rel.y * w.x);
    precise float kv = -P.k_lift * V;
    fl += cr * kv;
  }
  float c = 0.0;
  if (on(BUBBLES_INT_DRAG)) {
    const float sp = length3(v_rel);
    precise double cd = drag_k_with_shape(double(r), double(sp), rconst[rc + BUBBLES_RCONST_SHAPE_CD]) * double(r) *
                        double(r) * double(sp);
    c = float(cd);
  }
  precise float h = P.dt * inv_m;
  precise vec3 vn;
  for (int a = 0; a < 3; ++a) {
    precise float inv_mm = inv_m + lambda_inv_M[a];
    precise float slip = (v[a] - uu[a] + h * fl[a]) / (1.0 + P.dt * c * inv_mm);
    vn[a] = v[a] + h * fl[a] - h * c * slip;
  }
  if (on(BUBBLES_INT_SLIP_CAP)) {
    precise vec3 slip = vn - uu;
    const float sl = length3(slip);
    if (sl > P.slip_max) {
      precise float q = P.slip_max / sl;
      vn = uu + slip * q;
      atomicAdd(counters[BUBBLES_COUNTER_SLIP], 1u);
    }
  }
  vec3 J;
  for (int a = 0; a < 3; ++a) {
    precise double jd = -(double(m) * (double(vn[a]) - double(v[a])) - double(P.dt) * double(f_nw[a]));
    J[a] = float(jd);
  }
  for (int a = 0; a < 3; ++a) scratch[s + BUBBLES_SCRATCH_J + a] = J[a];
  if (self_correct) {
    record_own_impulse(tr, J, P.grid.dx);
    precise vec3 dd = (vn - u_water) * P.dt;
    for (int d = 0; d < 3; ++d) tr.drift[d] += dd[d];
    trails[n] = tr;
  } else if (on(BUBBLES_INT_FEEDBACK)) {
    for (int a = 0; a < 3; ++a) scratch[s + BUBBLES_SCRATCH_OWN + a] += J[a];
  }
  pfx[n] = f_nw.x;
  pfy[n] = f_nw.y;
  pfz[n] = f_nw.z;
  pvx[n] = vn.x;
  pvy[n] = vn.y;
  pvz[n] = vn.z;
}
