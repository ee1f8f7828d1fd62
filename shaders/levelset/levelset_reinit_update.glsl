// Per-cell updates of the reinitialisation sweeps, shared by the plane-per-dispatch
// kernels and the one-workgroup kernel. Include after levelset_reinit.glsl with these
// buffers declared: phi (float, ro), frozen (uint, ro), d (float, rw), flags (uint, rw),
// and the push constant `p` (GpuReinitParams).
#ifndef BUBBLES_SHADERS_LEVELSET_REINIT_UPDATE_GLSL
#define BUBBLES_SHADERS_LEVELSET_REINIT_UPDATE_GLSL

/// sweep_sign's update of cell c (first-order Godunov, Zhao 2005): both signs; a round
/// of a sign runs only when that sign's previous round changed something.
void first_order_update(ivec3 c) {
  const ivec3 n = grid_res(p.grid);
  const uint idx = array_index(n, c);
  if (frozen[idx] != 0u) return;
  const uint sign_slot = phi[idx] < 0.0 ? 0u : 4u;
  if (p.round > 0 && flags[sign_slot + uint(p.round) - 1u] == 0u) return;
  const uint sx = 1u, sy = uint(n.x), sz = uint(n.x) * uint(n.y);
  float a0 = kLevelsetInf, a1 = kLevelsetInf, a2 = kLevelsetInf;
  if (p.active_x != 0) a0 = cpu_min(c.x > 0 ? d[idx - sx] : kLevelsetInf, c.x < n.x - 1 ? d[idx + sx] : kLevelsetInf);
  if (p.active_y != 0) a1 = cpu_min(c.y > 0 ? d[idx - sy] : kLevelsetInf, c.y < n.y - 1 ? d[idx + sy] : kLevelsetInf);
  if (p.active_z != 0) a2 = cpu_min(c.z > 0 ? d[idx - sz] : kLevelsetInf, c.z < n.z - 1 ? d[idx + sz] : kLevelsetInf);
  const float a_min = cpu_min(a0, cpu_min(a1, a2));
  const float dc = d[idx];
  precise const float reach = a_min + p.min_step;
  if (reach >= dc) return;
  const float x = godunov_eikonal_update(a0, a1, a2, p.h);
  if (x < dc) {
    precise const float drop = dc - x;
    precise const float tol = 1e-6 * p.h;
    d[idx] = x;
    if (drop > tol) atomicOr(flags[sign_slot + uint(p.round)], 1u);
  }
}

/// Value of cell idx as seen from a cell of sign neg (refine_second_order's value()).
float signed_value(uint idx, bool neg) { return (phi[idx] < 0.0) == neg ? d[idx] : -d[idx]; }

/// refine_second_order's update of cell c (second-order upwind, Sethian 1999).
void second_order_update(ivec3 c) {
  const ivec3 n = grid_res(p.grid);
  const uint idx = array_index(n, c);
  const float dc = d[idx];
  if (frozen[idx] != 0u || dc >= p.limit) return;
  const bool neg = phi[idx] < 0.0;
  const float h = p.h;
  const uint stride[3] = uint[3](1u, uint(n.x), uint(n.x) * uint(n.y));
  const int act[3] = int[3](p.active_x, p.active_y, p.active_z);
  float alpha[3], beta[3], t[3];
  int m = 0;
  for (int a = 0; a < 3; ++a) {
    if (act[a] == 0) continue;
    float v1 = kLevelsetInf;
    int side = 0;
    if (c[a] > 0 && signed_value(idx - stride[a], neg) < v1) { v1 = signed_value(idx - stride[a], neg); side = -1; }
    if (c[a] < n[a] - 1 && signed_value(idx + stride[a], neg) < v1) { v1 = signed_value(idx + stride[a], neg); side = 1; }
    precise const float reach = dc + h;
    if (side == 0 || v1 >= reach) continue;
    const int c2 = c[a] + 2 * side;
    float v2 = kLevelsetInf;
    if (c2 >= 0 && c2 < n[a]) v2 = signed_value(side < 0 ? idx - 2u * stride[a] : idx + 2u * stride[a], neg);
    if (v2 <= v1) {
      precise const float al = 1.5 / h;
      precise const float be = (4.0 * v1 - v2) / (2.0 * h);
      alpha[m] = al;
      beta[m] = be;
    } else {
      precise const float al = 1.0 / h;
      precise const float be = v1 / h;
      alpha[m] = al;
      beta[m] = be;
    }
    precise const float tq = beta[m] / alpha[m];
    t[m] = tq;
    ++m;
  }
  if (m == 0) return;
  // Sort the axes by t (insertion sort, as on the CPU).
  for (int x = 1; x < m; ++x)
    for (int y = x; y > 0 && t[y - 1] > t[y]; --y) {
      float s = t[y - 1]; t[y - 1] = t[y]; t[y] = s;
      s = alpha[y - 1]; alpha[y - 1] = alpha[y]; alpha[y] = s;
      s = beta[y - 1]; beta[y - 1] = beta[y]; beta[y] = s;
    }
  // sum_a (alpha_a x - beta_a)^2 = 1 over the first q axes, in double.
  float x = kLevelsetInf;
  precise double A = 0.0lf, B = 0.0lf, C = -1.0lf;
  for (int q = 0; q < m; ++q) {
    A += double(alpha[q]) * double(alpha[q]);
    B += double(alpha[q]) * double(beta[q]);
    C += double(beta[q]) * double(beta[q]);
    precise const double disc = B * B - A * C;
    if (disc < 0.0lf) break;
    precise const double xd = (B + sqrt(disc)) / A;
    const float xq = float(xd);
    x = xq;
    if (q + 1 == m || xq <= t[q + 1]) break;
  }
  if (x < kLevelsetInf && x >= 0.0) d[idx] = x;
}

#endif
