#include "sim/sph/sph_forces.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#if defined(__SSE2__)
#include <immintrin.h>
#endif
#include "sim/core/error.h"
#include "sim/core/parallel.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace bubbles {
namespace {

/// Writes the force sums (N, double) of particle i: replaced or added per mode.
inline void store_force(BubbleParticles& p, size_t i, double ax, double ay, double az, ForceWrite mode) {
  if (mode == ForceWrite::kOverwrite) {
    p.fx[i] = float(ax);
    p.fy[i] = float(ay);
    p.fz[i] = float(az);
  } else {
    p.fx[i] = float(double(p.fx[i]) + ax);
    p.fy[i] = float(double(p.fy[i]) + ay);
    p.fz[i] = float(double(p.fz[i]) + az);
  }
}

// Branch-free scalar helpers for the pair loops (the compiler turns std::max and
// float(bool) into branches there, which mispredict: which pairs fall inside which
// support is data-dependent). max0f(v) = v > 0 ? v : 0 (NaN -> 0); keep_if_less(a, b, v)
// = a < b ? v : +0.
#if defined(__SSE2__)
inline float max0f(float v) { return _mm_cvtss_f32(_mm_max_ss(_mm_set_ss(v), _mm_setzero_ps())); }
inline float keep_if_less(float a, float b, float v) {
  return _mm_cvtss_f32(_mm_and_ps(_mm_cmplt_ss(_mm_set_ss(a), _mm_set_ss(b)), _mm_set_ss(v)));
}
#else
inline float max0f(float v) { return v > 0.0f ? v : 0.0f; }
inline float keep_if_less(float a, float b, float v) { return a < b ? v : 0.0f; }
#endif

// Set-bit positions and counts of a 4-bit mask (unused positions 0).
constexpr uint8_t kBitPos[16][4] = {{0, 0, 0, 0}, {0, 0, 0, 0}, {1, 0, 0, 0}, {0, 1, 0, 0}, {2, 0, 0, 0}, {0, 2, 0, 0},
                                    {1, 2, 0, 0}, {0, 1, 2, 0}, {3, 0, 0, 0}, {0, 3, 0, 0}, {1, 3, 0, 0}, {0, 1, 3, 0},
                                    {2, 3, 0, 0}, {0, 2, 3, 0}, {1, 2, 3, 0}, {0, 1, 2, 3}};
constexpr uint8_t kBitCount[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};

// Bit q set when |x - p_q|^2 < r2 for the 4 points p_q = (px[q], py[q], pz[q]); the
// squared distance is formed as dx*dx + dy*dy + dz*dz, left to right (as dot()).
inline unsigned hit_mask4(const float* px, const float* py, const float* pz, Vec3f x, float r2) {
#if defined(__SSE2__)
  const __m128 dx = _mm_sub_ps(_mm_set1_ps(x.x), _mm_loadu_ps(px));
  const __m128 dy = _mm_sub_ps(_mm_set1_ps(x.y), _mm_loadu_ps(py));
  const __m128 dz = _mm_sub_ps(_mm_set1_ps(x.z), _mm_loadu_ps(pz));
  const __m128 d2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
  return unsigned(_mm_movemask_ps(_mm_cmplt_ps(d2, _mm_set1_ps(r2))));
#else
  unsigned m = 0;
  for (int q = 0; q < 4; ++q) {
    const float dx = x.x - px[q], dy = x.y - py[q], dz = x.z - pz[q];
    m |= (dx * dx + dy * dy + dz * dz < r2 ? 1u : 0u) << q;
  }
  return m;
#endif
}

// Appends to list (storage, of which the first `size` entries are in use; grown as
// needed) the sorted slots of the particles within radius of slot `self`, in the order of
// NeighborGrid::for_each_neighbor (same padded cell range; ascending cell, ascending
// particle index inside a cell), self included, stopping once `cap` slots other than
// `self` are in. Candidates go in chunks of kChunk: the distances are computed in a
// vectorisable loop, then the hits are compacted straight into the list without
// branches. Returns true when the cap cut the list short (a further particle within
// radius was found).
bool gather_neighbors(const NeighborGrid& g, const float* sx, const float* sy, const float* sz, uint32_t self,
                      float radius, uint32_t cap, std::vector<uint32_t>& list, size_t& size) {
  constexpr uint32_t kChunk = 64;
  const Vec3f x{sx[self], sy[self], sz[self]};
  const float r2 = radius * radius;
  const float pad = radius * 1.0001f;
  const Vec3i lo = g.cell_coord(x - Vec3f(pad)), hi = g.cell_coord(x + Vec3f(pad));
  const uint32_t* start = g.cell_start().data();
  const size_t first = size;
  for (int k = lo.z; k <= hi.z; ++k) {
    for (int j = lo.y; j <= hi.y; ++j) {
      const uint32_t row = g.cell_index({0, j, k});
      const uint32_t begin = start[row + uint32_t(lo.x)], end = start[row + uint32_t(hi.x) + 1];
      for (uint32_t base = begin; base < end; base += kChunk) {
        const uint32_t len = std::min(end - base, kChunk);
        if (list.size() < size + len + 4) list.resize(std::max(2 * list.size(), size + len + 1024));
        uint32_t* dst = list.data() + size;
        uint32_t nh = 0;
        // Four candidates at a time: distances (the same float operations, in the same
        // order, as dot(r_vec, r_vec)), a 4-bit hit mask, and a branch-free append of the
        // hits through a table of set-bit positions. Lanes past len are masked off (their
        // loads read the grid's padding or the next row's slots).
        const auto append4 = [&](uint32_t q, unsigned mask) {
          const uint32_t s0 = base + q;
          dst[nh + 0] = s0 + kBitPos[mask][0];
          dst[nh + 1] = s0 + kBitPos[mask][1];
          dst[nh + 2] = s0 + kBitPos[mask][2];
          dst[nh + 3] = s0 + kBitPos[mask][3];
          nh += kBitCount[mask];
        };
        uint32_t q = 0;
        for (; q + 4 <= len; q += 4) append4(q, hit_mask4(sx + base + q, sy + base + q, sz + base + q, x, r2));
        if (q < len)
          append4(q, hit_mask4(sx + base + q, sy + base + q, sz + base + q, x, r2) & ((1u << (len - q)) - 1u));
        size += nh;
        // More entries than cap: maybe more than cap others (self is one entry at most).
        if (size - first > size_t(cap)) {
          // Recount exactly and cut at the (cap+1)-th other.
          size_t others = 0;
          for (size_t e = first; e < size; ++e) {
            if (list[e] == self) continue;
            if (others == cap) {
              size = e;
              return true;
            }
            ++others;
          }
        }
      }
    }
  }
  return false;
}

}  // namespace

float sph_interaction_radius(const BubbleParticles& p, const SphForceParams& prm) {
  if (p.empty()) return 0.0f;
  const float r_max = float(parallel_max(int64_t(p.size()), [&](int64_t n) { return p.radius[size_t(n)]; }));
  return sph_interaction_radius_for(r_max, prm);
}

float sph_interaction_radius_for(float r_max, const SphForceParams& prm) {
  const float scale = prm.cohesion_on ? std::max(prm.support_scale, 2.0f) : prm.support_scale;
  return scale * r_max;
}

void compute_sph_density(BubbleParticles& p, const NeighborGrid& grid, const SphForceParams& prm) {
  BUBBLES_CHECK_EQ(grid.particle_count(), p.size());
  parallel_for(int64_t(p.size()), [&](int64_t n) {
    const size_t i = size_t(n);
    const float h_i = prm.support_scale * p.radius[i];
    // Density with adaptive radius (§3.2): sum over j, self term included.
    double rho = 0.0;
    grid.for_each_neighbor(p.position(i), h_i, [&](uint32_t j, Vec3f, float d2) {
      rho += double(p.mass[j]) * double(poly6_w_r2(d2, h_i));
    });
    p.density[i] = float(rho);
    // Equation of state, eq. (4): P = k rho.
    p.pressure[i] = prm.pressure_k * float(rho);
  });
}

void compute_sph_pair_forces(BubbleParticles& p, const NeighborGrid& grid, std::span<const Vec3f> omega,
                             const SphForceParams& prm, ForceWrite mode) {
  BUBBLES_CHECK_EQ(grid.particle_count(), p.size());
  if (prm.vorticity_on) BUBBLES_CHECK_EQ(omega.size(), p.size());
  const float radius = sph_interaction_radius(p, prm);
  const float s = prm.support_scale;
  parallel_for(int64_t(p.size()), [&](int64_t n) {
    const size_t i = size_t(n);
    const float r_i = p.radius[i], h_i = s * r_i, m_i = p.mass[i];
    const float rho_i = p.density[i], P_i = p.pressure[i];
    const float V_i = rho_i > 0.0f ? m_i / rho_i : 0.0f;
    double ax = 0.0, ay = 0.0, az = 0.0;
    grid.for_each_neighbor(p.position(i), radius, [&](uint32_t j, Vec3f r_vec, float d2) {
      if (j == i || !(d2 > 0.0f)) return;  // self, or coincident: no direction
      const float r = std::sqrt(d2);
      const Vec3f u = r_vec * (-1.0f / r);  // unit vector from i towards j
      const float r_j = p.radius[j], h_j = s * r_j, rho_j = p.density[j];
      // Central terms share u: f = u * (a_pressure + a_cohesion), bitwise antisymmetric.
      float a = 0.0f;
      // Eq. (4), Hong et al. 2008: pressure (spiky gradient, both supports).
      if (prm.pressure_on) {
        const float V_j = rho_j > 0.0f ? p.mass[j] / rho_j : 0.0f;
        a += pressure_pair_scalar(r, h_i, h_j, V_i, V_j, P_i, p.pressure[j]);
      }
      // Eq. (8): cohesive attraction, constant kernel of support r_i + r_j.
      if (prm.cohesion_on) a += cohesion_pair_scalar(d2, r_i, r_j, rho_i, rho_j, prm.cohesion_k);
      Vec3f f = u * a;
      // Eq. (7): vorticity confinement over the SPH pairs |x_ij| < max(h_i, h_j).
      if (prm.vorticity_on) {
        const float h = std::max(h_i, h_j);
        if (d2 < h * h)
          f += vorticity_pair_force_u(u, m_i, p.mass[j], omega[i], omega[j], rho_i, prm.vorticity_eps,
                                      prm.vorticity_omega_min);
      }
      ax += f.x;
      ay += f.y;
      az += f.z;
    });
    store_force(p, i, ax, ay, az, mode);
  });
}

void compute_sph_forces(BubbleParticles& p, const NeighborGrid& grid, std::span<const Vec3f> omega,
                        const SphForceParams& prm, ForceWrite mode) {
  compute_sph_density(p, grid, prm);
  compute_sph_pair_forces(p, grid, omega, prm, mode);
}

size_t compute_sph_forces_sorted(BubbleParticles& p, const NeighborGrid& grid, std::span<const Vec3f> omega,
                                 const SphForceParams& prm, ForceWrite mode, SphSortedWork& w, float radius,
                                 std::span<uint32_t> others) {
  const size_t n = p.size();
  BUBBLES_CHECK_EQ(grid.particle_count(), n);
  if (prm.vorticity_on) BUBBLES_CHECK_EQ(omega.size(), n);
  BUBBLES_CHECK(others.empty() || others.size() == n);
  if (n == 0) return 0;
  if (!(radius > 0.0f)) radius = sph_interaction_radius(p, prm);
  const int64_t ni = int64_t(n);
  const uint32_t* sorted = grid.sorted_indices().data();
  const float *sx = grid.sorted_x().data(), *sy = grid.sorted_y().data(), *sz = grid.sorted_z().data();
  const uint32_t cap = prm.max_neighbors > 0 ? uint32_t(prm.max_neighbors) : UINT32_MAX;
  const float s = prm.support_scale;

  // Gather the per-particle inputs into slot order (one random read per particle instead
  // of one per pair), with the per-particle kernel factors: h = s r, 1/h, and the spiky
  // gradient coefficient 45/(pi h^4) of spiky_grad_norm.
  w.r.resize(n), w.m.resize(n), w.h.resize(n), w.inv_h.resize(n), w.spiky.resize(n);
  w.rho.resize(n), w.pressure.resize(n), w.volume.resize(n);
  w.capped.assign(n, 0);
  if (prm.vorticity_on) w.omega.resize(n);
  parallel_for(ni, [&](int64_t ts) {
    const size_t t = size_t(ts);
    const uint32_t i = sorted[t];
    const float r = p.radius[i], h = s * r;
    w.r[t] = r;
    w.m[t] = p.mass[i];
    w.h[t] = h;
    w.inv_h[t] = 1.0f / h;
    w.spiky[t] = 45.0f / kPiF / (h * h * h * h);
    if (prm.vorticity_on) w.omega[t] = omega[i];
  });

  // Neighbour lists (one candidate scan per particle) and, over the entries within h_i,
  // the density and pressure (as compute_sph_density), self term always included.
  const uint32_t block = SphSortedWork::kBlock;
  const uint32_t n_blocks = uint32_t((n + block - 1) / block);
  w.list_begin.resize(n), w.list_end.resize(n);
  if (w.lists.size() < n_blocks) w.lists.resize(n_blocks);
  tbb::parallel_for(tbb::blocked_range<uint32_t>(0, n_blocks, 1), [&](const tbb::blocked_range<uint32_t>& br) {
    for (uint32_t bi = br.begin(); bi != br.end(); ++bi) {
      std::vector<uint32_t>& list = w.lists[bi];
      size_t size = 0;
      const uint32_t t_end = uint32_t(std::min<size_t>(n, size_t(bi + 1) * block));
      for (uint32_t t = bi * block; t < t_end; ++t) {
        const float h_i = w.h[t];
        w.list_begin[t] = uint32_t(size);
        const bool truncated = gather_neighbors(grid, sx, sy, sz, t, radius, cap, list, size);
        w.list_end[t] = uint32_t(size);
        // poly6_w_r2 with its two per-particle factors hoisted (same expression order;
        // max(q, 0) gives its same 0 outside the support, without a branch).
        const float h2 = h_i * h_i;
        const float inv_h2 = 1.0f / h2;
        const float c6 = 315.0f / (64.0f * kPiF) / (h_i * h_i * h_i);
        const auto poly6 = [&](float d2) {
          const float q = max0f(1.0f - d2 * inv_h2);
          return c6 * q * q * q;
        };
        const Vec3f x{sx[t], sy[t], sz[t]};
        double rho = 0.0;
        bool self_seen = false;
        for (uint32_t e = w.list_begin[t]; e < w.list_end[t]; ++e) {
          const uint32_t u = list[e];
          const float dx = x.x - sx[u], dy = x.y - sy[u], dz = x.z - sz[u];
          const float d2 = dx * dx + dy * dy + dz * dz;
          self_seen |= u == t;
          // Entries with d2 >= h2 add an exact +0 (the query of radius h_i would skip them).
          const float wgt = keep_if_less(d2, h2, poly6(d2));
          rho += double(w.m[u]) * double(wgt);
        }
        if (!self_seen) rho += double(w.m[t]) * double(poly6(0.0f));  // only when capped
        const float rho_f = float(rho);
        w.rho[t] = rho_f;
        w.pressure[t] = prm.pressure_k * rho_f;
        w.volume[t] = rho_f > 0.0f ? w.m[t] / rho_f : 0.0f;
        w.capped[t] = truncated ? 1 : 0;
        const uint32_t i = sorted[t];
        p.density[i] = rho_f;
        p.pressure[i] = w.pressure[t];
      }
    }
  });

  // Pair forces (as compute_sph_pair_forces, with the per-pair divisions hoisted or
  // shared, see the comments) and the count of others within radius. Everything a
  // neighbour contributes is packed into one 64-byte record per slot (one cache line).
  w.pair.resize(n);
  parallel_for(ni, [&](int64_t ts) {
    const size_t t = size_t(ts);
    const Vec3f om = prm.vorticity_on ? w.omega[t] : Vec3f{};
    w.pair[t] = SphSortedWork::PairSlot{sx[t],       sy[t],          sz[t],      w.r[t],   w.h[t],   w.inv_h[t], w.spiky[t],
                                        w.volume[t], w.pressure[t], w.rho[t],   w.m[t],   om.x,     om.y,       om.z};
  });
  const bool pressure_on = prm.pressure_on, cohesion_on = prm.cohesion_on, vorticity_on = prm.vorticity_on;
  const float k_coh = prm.cohesion_k * (3.0f / (4.0f * kPiF)), eps = prm.vorticity_eps, w_min = prm.vorticity_omega_min;
  const SphSortedWork::PairSlot* ps = w.pair.data();
  const uint32_t* lb = w.list_begin.data();
  const uint32_t* le = w.list_end.data();
  parallel_for(ni, [&](int64_t ts) {
    const uint32_t t = uint32_t(ts);
    const SphSortedWork::PairSlot me = ps[t];
    const float r_i = me.r, h_i = me.h, inv_h_i = me.inv_h, c_i = me.spiky, m_i = me.m;
    const float rho_i = me.rho, P_i = me.pressure, V_i = me.volume;
    const Vec3f om_i{me.wx, me.wy, me.wz};
    const Vec3f x{me.x, me.y, me.z};
    double ax = 0.0, ay = 0.0, az = 0.0;
    uint32_t count = 0;
    const uint32_t* list = w.lists[t / block].data();
    const uint32_t e_end = le[t];
    for (uint32_t e = lb[t]; e < e_end; ++e) {
      const uint32_t u = list[e];
      if (u == t) continue;  // self
      ++count;
      const SphSortedWork::PairSlot& o = ps[u];
      const float ddx = x.x - o.x, ddy = x.y - o.y, ddz = x.z - o.z;
      const float d2 = ddx * ddx + ddy * ddy + ddz * ddz;
      if (!(d2 > 0.0f)) continue;  // coincident: no direction
      const float r = std::sqrt(d2);
      const float inv_r = 1.0f / r;
      const Vec3f uv{(o.x - x.x) * inv_r, (o.y - x.y) * inv_r, (o.z - x.z) * inv_r};  // i -> j
      // The terms below are written without branches (selects): which pairs fall inside
      // which support is data-dependent and would be mispredicted about half the time.
      // Adding 0.0f instead of skipping a term leaves the sums' bits unchanged (a and f
      // are never -0 by then; a zero vector added to f changes no nonzero bit).
      float a = 0.0f;
      // Eq. (4), Hong et al. 2008: pressure, spiky gradient of both supports
      // (pressure_pair_scalar with spiky_grad_norm's 1/h and 45/(pi h^4) precomputed;
      // max(t, 0) gives the same 0 outside the support).
      if (pressure_on) {
        const float t_i = max0f(1.0f - r * inv_h_i), t_j = max0f(1.0f - r * o.inv_h);
        const float g_i = c_i * t_i * t_i, g_j = o.spiky * t_j * t_j;
        a += -0.5f * ((V_i * o.volume) * (P_i + o.pressure)) * (g_i + g_j);
      }
      // Eq. (8): cohesive attraction, constant kernel 3/(4 pi hc^3) of support hc = r_i + r_j.
      if (cohesion_on) {
        const float hc = r_i + o.r;
        const float coh = k_coh / (hc * hc * hc) * (0.5f * (rho_i + o.rho));
        a += keep_if_less(d2, hc * hc, coh);
      }
      Vec3f f = uv * a;
      // Eq. (7): vorticity confinement over the SPH pairs |x_ij| < max(h_i, h_j), with
      // omega_hat = W/|W|, W = m_i omega_i + m_j omega_j (the mass-weighted mean times
      // m_i + m_j: same direction; |mean| > omega_min <=> |W| > omega_min (m_i + m_j)).
      if (vorticity_on) {
        const float h = std::max(h_i, o.h);
        const Vec3f W = om_i * m_i + Vec3f{o.wx, o.wy, o.wz} * o.m;
        const float len = length(W);
        // (The len > 0 guard only keeps discarded values finite: where the term is kept,
        // len > omega_min (m_i + m_j) >= 0.)
        const float k_all = eps * rho_i / (len > 0.0f ? len : std::numeric_limits<float>::min());
        const float k = keep_if_less(d2, h * h, keep_if_less(w_min * (m_i + o.m), len, k_all));
        f += cross(uv, W) * k;
      }
      ax += f.x;
      ay += f.y;
      az += f.z;
    }
    const uint32_t i = sorted[t];
    store_force(p, i, ax, ay, az, mode);
    if (!others.empty()) others[i] = count;
  });
  return size_t(parallel_sum(ni, [&](int64_t t) { return double(w.capped[size_t(t)]); }));
}

double cohesion_k_for_balance(double r, double m, double d, const SphForceParams& prm) {
  const double pi = 3.14159265358979323846;
  const double h = double(prm.support_scale) * r;
  const auto poly6 = [&](double x) { const double t = 1.0 - (x * x) / (h * h); return t > 0 ? 315.0 / (64.0 * pi * h * h * h) * t * t * t : 0.0; };
  const double rho = m * (poly6(0.0) + poly6(d));
  const double t = 1.0 - d / h;
  const double grad = t > 0 ? 45.0 / (pi * h * h * h * h) * t * t : 0.0;  // |grad W_spiky(d, h)|
  const double f_pressure = 2.0 * double(prm.pressure_k) * m * m / rho * grad;
  const double w_const = 3.0 / (4.0 * pi * (2.0 * r) * (2.0 * r) * (2.0 * r));
  return f_pressure / (w_const * rho);
}

}  // namespace bubbles
