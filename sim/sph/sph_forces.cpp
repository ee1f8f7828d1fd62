#include "sim/sph/sph_forces.h"

#include <algorithm>
#include <atomic>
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

// Set-bit positions (ascending; unused entries 0) and counts of every 8-bit mask.
struct BitTable {
  uint8_t pos[256][8];
  uint8_t count[256];
};
constexpr BitTable make_bit_table() {
  BitTable t{};
  for (unsigned m = 0; m < 256; ++m) {
    uint8_t c = 0;
    for (uint8_t b = 0; b < 8; ++b)
      if (m & (1u << b)) t.pos[m][c++] = b;
    t.count[m] = c;
  }
  return t;
}
alignas(64) constexpr BitTable kBitTable = make_bit_table();

// Writes base + (the positions of mask's set bits, ascending) to dst[0..8) (entries past
// the set-bit count are garbage that the caller's next append overwrites).
inline void append8(uint32_t* dst, uint32_t base, unsigned mask) {
#if defined(__SSE2__)
  const __m128i zero = _mm_setzero_si128();
  const __m128i b8 = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(kBitTable.pos[mask]));
  const __m128i b16 = _mm_unpacklo_epi8(b8, zero);
  const __m128i vb = _mm_set1_epi32(int(base));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(dst), _mm_add_epi32(vb, _mm_unpacklo_epi16(b16, zero)));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + 4), _mm_add_epi32(vb, _mm_unpackhi_epi16(b16, zero)));
#else
  for (int q = 0; q < 8; ++q) dst[q] = base + kBitTable.pos[mask][q];
#endif
}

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



#if defined(__SSE2__)
// 1/sqrt(v) and 1/v, 4-wide: the hardware's 12-bit estimates refined by one Newton step
// (relative error below 3e-7 for normal positive v; what they return for 0 or inf is
// masked by the callers).
inline __m128 rsqrt_nr(__m128 v) {
  const __m128 y = _mm_rsqrt_ps(v);
  // y (1.5 - 0.5 v y^2)
  return _mm_mul_ps(y, _mm_sub_ps(_mm_set1_ps(1.5f), _mm_mul_ps(_mm_mul_ps(_mm_set1_ps(0.5f), v), _mm_mul_ps(y, y))));
}
inline __m128 rcp_nr(__m128 v) {
  const __m128 y = _mm_rcp_ps(v);
  // y (2 - v y)
  return _mm_mul_ps(y, _mm_sub_ps(_mm_set1_ps(2.0f), _mm_mul_ps(v, y)));
}
#endif

/// Switches and constants of the pair terms (see compute_sph_forces_sorted).
struct PairParams {
  bool pressure_on, cohesion_on, vorticity_on;
  float k_coh;    // cohesion_k * 3/(4 pi): W_const's constant folded in
  float eps, w_min;
};

/// Everything the sweeps of compute_sph_forces_sorted read and write (sph_sweeps.inc).
struct SweepContext {
  BubbleParticles* p;
  const NeighborGrid* grid;
  SphSortedWork* w;
  const float *sx, *sy, *sz;  ///< positions in slot order
  const uint32_t* sorted;     ///< slot -> particle index
  float radius;               ///< interaction radius (m)
  uint32_t cap;               ///< max others per list
  float pressure_k;
  PairParams pp;
  ForceWrite mode;
  uint32_t* others;  ///< per particle; null: not wanted
  size_t n;          ///< particles
};

namespace sse {
#include "sim/sph/sph_sweeps.inc"
}  // namespace sse

// The same sweeps compiled for AVX2 (eight neighbours at a time; sph_sweeps_avx2.inc),
// chosen at run time where the CPU has AVX2. GCC only: its target pragma compiles every
// function defined here for AVX2 while the headers' inline functions, already defined
// above, stay baseline (no AVX2 code can leak into the rest of the program through a
// shared inline definition). No FMA: every product and sum is rounded as in the
// baseline path, which the AVX2 path equals bitwise (test_sph_forces.cpp).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define BUBBLES_SPH_HAVE_AVX2 1
#pragma GCC push_options
#pragma GCC target("avx2")
#define BUBBLES_SPH_AVX2 1
namespace avx2 {
#include "sim/sph/sph_sweeps.inc"
}  // namespace avx2
#undef BUBBLES_SPH_AVX2
#pragma GCC pop_options
#define BUBBLES_SPH_DISPATCH(wide, call) \
  do {                                   \
    if (wide)                            \
      avx2::call;                        \
    else                                 \
      sse::call;                         \
  } while (0)
#else
#define BUBBLES_SPH_HAVE_AVX2 0
#define BUBBLES_SPH_DISPATCH(wide, call) \
  do {                                   \
    (void)(wide);                        \
    sse::call;                           \
  } while (0)
#endif

std::atomic<int> g_simd_forced{-1};  // -1: the available path

}  // namespace

SphSimd sph_simd_available() {
#if BUBBLES_SPH_HAVE_AVX2
  static const bool has = __builtin_cpu_supports("avx2");
  return has ? SphSimd::kAvx2 : SphSimd::kBaseline;
#else
  return SphSimd::kBaseline;
#endif
}

SphSimd sph_simd_in_use() {
  const int f = g_simd_forced.load(std::memory_order_relaxed);
  const SphSimd avail = sph_simd_available();
  if (f < 0) return avail;
  return SphSimd(std::min(f, int(avail)));
}

void set_sph_simd(std::optional<SphSimd> s) { g_simd_forced.store(s ? int(*s) : -1, std::memory_order_relaxed); }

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
  w.others.resize(n);
  w.xyzm.resize(4 * n);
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
    w.xyzm[4 * t + 0] = sx[t], w.xyzm[4 * t + 1] = sy[t], w.xyzm[4 * t + 2] = sz[t], w.xyzm[4 * t + 3] = p.mass[i];
  });

  // Neighbour lists (one candidate scan per particle) and, over the entries within h_i,
  // the density and pressure (as compute_sph_density), self term always included.
  const uint32_t block = SphSortedWork::kBlock;
  const uint32_t n_blocks = uint32_t((n + block - 1) / block);
  w.list_begin.resize(n), w.list_end.resize(n);
  if (w.lists.size() < n_blocks) w.lists.resize(n_blocks);
  const SweepContext ctx{&p, &grid, &w, sx, sy, sz, sorted, radius, cap, prm.pressure_k,
                         PairParams{prm.pressure_on, prm.cohesion_on, prm.vorticity_on,
                                    prm.cohesion_k * (3.0f / (4.0f * kPiF)), prm.vorticity_eps, prm.vorticity_omega_min},
                         mode, others.empty() ? nullptr : others.data(), n};
  const bool wide = sph_simd_in_use() == SphSimd::kAvx2;
  tbb::parallel_for(tbb::blocked_range<uint32_t>(0, n_blocks, 1), [&](const tbb::blocked_range<uint32_t>& br) {
    BUBBLES_SPH_DISPATCH(wide, lists_density_blocks(ctx, br.begin(), br.end()));
  });

  // Pair forces (as compute_sph_pair_forces, with the per-pair divisions hoisted or
  // shared, see the comments) and the count of others within radius. Everything a
  // neighbour contributes is packed into one 64-byte record per slot (one cache line).
  w.pair.resize(n);
  parallel_for(ni, [&](int64_t ts) {
    const size_t t = size_t(ts);
    const Vec3f om = prm.vorticity_on ? w.omega[t] : Vec3f{};
    w.pair[t] = SphSortedWork::PairSlot{sx[t],       sy[t],          sz[t],      w.r[t],   w.h[t],   w.inv_h[t], w.spiky[t],
                                        w.volume[t], w.pressure[t], w.rho[t],   w.m[t],   om.x,     om.y,       om.z,
                                        0.0f,        0.0f};
  });
  tbb::parallel_for(tbb::blocked_range<uint32_t>(0, uint32_t(n), 1024), [&](const tbb::blocked_range<uint32_t>& br) {
    BUBBLES_SPH_DISPATCH(wide, pair_forces_slots(ctx, br.begin(), br.end()));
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
