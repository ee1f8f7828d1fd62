#version 450
// Reseeding, pass 3 (ParticleLevelSet::add_particles), one thread per new-particle slot
// j < total: the slot's bucket b (offset[b] <= j < offset[b+1], offset = exclusive scan
// of the buckets' needs) and its place l = j - offset[b] in it; the bucket's Pcg32
// stream (pls_rng_seed, b) advanced by the 4 draws of each earlier slot; then the CPU's
// steps: a uniform point in the cell (inactive axes at the centre), a goal level
// s * U[b_min, b_max), and the attraction x <- x + lambda (phi_goal - phi(x)) N(x),
// lambda = 1, 1/2, ... (Enright et al. 2002, particle initialisation) until s*phi(x) is
// in [b_min, b_max]; ok[j] = 1 then, with radius clamp(s*phi, r_min, r_max).
#extension GL_GOOGLE_include_directive : require
#include "layout.h"
#include "common/grid.glsl"
#include "common/dispatch.glsl"
#include "levelset/pcg32.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuPlsReseedParams p; };
BUBBLES_BUFFER_RO(0, float, phi);
BUBBLES_BUFFER_RO(1, uint, offset);
BUBBLES_BUFFER_WO(2, float, nx_);
BUBBLES_BUFFER_WO(3, float, ny_);
BUBBLES_BUFFER_WO(4, float, nz_);
BUBBLES_BUFFER_WO(5, float, nr_);
BUBBLES_BUFFER_WO(6, int, ns_);
BUBBLES_BUFFER_WO(7, uint, ok);
BUBBLES_DEFINE_TRILINEAR(tri_phi, phi)

float clampv(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }

/// level_set_gradient (sim/levelset/level_set.cpp): central differences at cell c,
/// one-sided at the grid's faces, 0 on inactive axes.
vec3 cell_gradient(ivec3 n, ivec3 c) {
  vec3 g = vec3(0.0);
  const float here = phi[array_index(n, c)];
  for (int a = 0; a < 3; ++a) {
    if (n[a] <= 1) continue;
    ivec3 o = ivec3(0);
    o[a] = 1;
    const bool has_lo = c[a] > 0, has_hi = c[a] < n[a] - 1;
    const float lo = has_lo ? phi[array_index(n, c - o)] : here;
    const float hi = has_hi ? phi[array_index(n, c + o)] : here;
    precise const float span = float((has_lo ? 1 : 0) + (has_hi ? 1 : 0)) * p.grid.dx;
    precise const float d = (hi - lo) / span;
    g[a] = d;
  }
  return g;
}

/// sample_level_set_gradient: the trilinear blend of the 8 cell gradients around world
/// point x (m), weights multiplied x, y, z in that order; zero weights skipped.
vec3 sample_gradient(ivec3 n, vec3 x) {
  const vec3 c = to_cell_space(p.grid, x);
  ivec3 base;
  vec3 t;
  for (int a = 0; a < 3; ++a) {
    const float f = clampv(c[a], 0.0, float(n[a] - 1));
    base[a] = min(int(f), max(n[a] - 2, 0));
    precise const float ta = f - float(base[a]);
    t[a] = n[a] > 1 ? ta : 0.0;
  }
  precise vec3 grad = vec3(0.0);
  for (int corner = 0; corner < 8; ++corner) {
    const int di = corner & 1, dj = (corner >> 1) & 1, dk = (corner >> 2) & 1;
    precise const float wx = di != 0 ? t.x : 1.0 - t.x;
    precise const float wy = dj != 0 ? t.y : 1.0 - t.y;
    precise const float wz = dk != 0 ? t.z : 1.0 - t.z;
    precise const float w = (wx * wy) * wz;
    if (w == 0.0) continue;
    const ivec3 cc = min(base + ivec3(di, dj, dk), n - 1);
    precise const vec3 gw = cell_gradient(n, cc) * w;
    grad = grad + gw;
  }
  return grad;
}

/// normalize (sim/core/vec.h): a / |a|, 0 for a zero vector.
vec3 normalize_or_zero(vec3 a) {
  precise const float l2 = a.x * a.x + a.y * a.y + a.z * a.z;
  precise const float l = sqrt(l2);
  if (!(l > 0.0)) return vec3(0.0);
  precise const vec3 r = vec3(a.x / l, a.y / l, a.z / l);
  return r;
}

/// ParticleLevelSet::clamp_to_domain.
vec3 clamp_to_domain(vec3 x, ivec3 res, vec3 origin, bool act[3]) {
  for (int a = 0; a < 3; ++a) {
    if (!act[a]) continue;
    precise const float lo = origin[a], hi = origin[a] + float(res[a]) * p.grid.dx;
    precise const float margin = 1e-4 * p.grid.dx;
    precise const float lo_m = lo + margin, hi_m = hi - margin;
    x[a] = clampv(x[a], lo_m, hi_m);
  }
  return x;
}

void main() {
  const uint j = dispatch_thread_index();
  if (j >= p.total) return;
  // The slot's bucket: the last b with offset[b] <= j (upper bound minus one).
  uint lo = 0u, hi = 2u * p.cells;  // offset[hi] = total > j
  while (hi - lo > 1u) {
    const uint mid = (lo + hi) >> 1;
    if (offset[mid] <= j) lo = mid;
    else hi = mid;
  }
  const uint b = lo, l = j - offset[b];
  const uint cell = b >> 1;
  const int s = (b & 1u) != 0u ? 1 : -1;
  const ivec3 n = grid_res(p.grid);
  const ivec3 ijk = array_coord(n, cell);
  const float h = p.grid.dx;
  const vec3 origin = grid_origin(p.grid);
  bool act[3] = bool[3](p.active_x != 0, p.active_y != 0, p.active_z != 0);
  precise const vec3 corner = origin + vec3(ijk) * h;

  Pcg32 rng = pcg_seeded(uvec2(p.seed_lo, p.seed_hi), uvec2(b, 0u));
  pcg_advance(rng, 4u * l);
  vec3 x;
  for (int a = 0; a < 3; ++a) {
    const float u = pcg_uniform(rng);
    precise const float xa = corner[a] + (act[a] ? u : 0.5) * h;
    x[a] = xa;
  }
  precise const float goal = float(s) * pcg_uniform(rng, p.b_min, p.b_max);

  float lambda = 1.0;
  float ph = tri_phi(n, to_cell_space(p.grid, x));
  bool placed = false;
  for (int it = 0; it < p.iterations; ++it) {
    const vec3 normal = normalize_or_zero(sample_gradient(n, x));
    if (normal == vec3(0.0)) break;
    precise const float step = lambda * (goal - ph);
    precise const vec3 moved = x + normal * step;
    x = clamp_to_domain(moved, n, origin, act);
    ph = tri_phi(n, to_cell_space(p.grid, x));
    precise const float sp = float(s) * ph;
    if (sp >= p.b_min && sp <= p.b_max) {
      placed = true;
      break;
    }
    lambda *= 0.5;
  }
  if (!placed) {
    ok[j] = 0u;
    return;
  }
  precise const float sp = float(s) * ph;
  nx_[j] = x.x;
  ny_[j] = x.y;
  nz_[j] = x.z;
  nr_[j] = clampv(sp, p.r_min, p.r_max);
  ns_[j] = s;
  ok[j] = 1u;
}
