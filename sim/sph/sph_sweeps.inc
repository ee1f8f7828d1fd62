// Included twice by sph_forces.cpp (see there): once for the baseline ISA (SSE2 or
// scalar), once in a region compiled for AVX2 with BUBBLES_SPH_AVX2 defined. Inside the
// file's anonymous namespace, in namespace sse or avx2; uses its helpers.
// No include guard (on purpose).

#if defined(BUBBLES_SPH_AVX2)
#include "sim/sph/sph_sweeps_avx2.inc"
#else
// Bit q of the result set when candidate q of the eight at (px, py, pz) is within
// sqrt(r2) of x: two 4-wide tests (hit_mask4).
inline unsigned hit_mask8(const float* px, const float* py, const float* pz, Vec3f x, float r2) {
  return hit_mask4(px, py, pz, x, r2) | (hit_mask4(px + 4, py + 4, pz + 4, x, r2) << 4);
}

/// Density sum (kg/m^3, double) of slot t over the count slots list[0..count) (self
/// included if listed): sum_j m_j W_poly6(d2_j, h), W as poly6_w_r2 with its factors
/// hoisted (inv_h2 = 1/h^2, c6 = 315/(64 pi h^3); same float expression order), entries
/// with d2 >= h2 adding an exact +0. xyzm holds (x, y, z, m) per slot. Each term
/// m_j W (double product of the floats) is the scalar one; four at a time, summed in two
/// double accumulators of two lanes (a fixed order). self_seen: whether t is in the list.
inline double density_sum(const float* xyzm, uint32_t t, const uint32_t* list, uint32_t count, float h2, float inv_h2,
                          float c6, bool& self_seen) {
#if defined(__SSE2__)
  const __m128 xi = _mm_set1_ps(xyzm[4 * t]), yi = _mm_set1_ps(xyzm[4 * t + 1]), zi = _mm_set1_ps(xyzm[4 * t + 2]);
  const __m128 vh2 = _mm_set1_ps(h2), vinv = _mm_set1_ps(inv_h2), vc6 = _mm_set1_ps(c6);
  const __m128 one = _mm_set1_ps(1.0f), zero = _mm_setzero_ps();
  const __m128i self = _mm_set1_epi32(int(t));
  __m128i seen = _mm_setzero_si128();
  __m128d acc0 = _mm_setzero_pd(), acc1 = _mm_setzero_pd();
  alignas(16) static constexpr int32_t kLane[4] = {0, 1, 2, 3};
  const __m128i lane = _mm_load_si128(reinterpret_cast<const __m128i*>(kLane));
  for (uint32_t e = 0; e < count; e += 4) {
    const uint32_t left = count - e;
    const uint32_t u0 = list[e], u1 = left > 1 ? list[e + 1] : t, u2 = left > 2 ? list[e + 2] : t,
                   u3 = left > 3 ? list[e + 3] : t;
    const __m128i valid = _mm_cmpgt_epi32(_mm_set1_epi32(int(std::min(left, 4u))), lane);
    const __m128i idx = _mm_set_epi32(int(u3), int(u2), int(u1), int(u0));
    seen = _mm_or_si128(seen, _mm_and_si128(valid, _mm_cmpeq_epi32(idx, self)));
    __m128 X = _mm_load_ps(xyzm + 4 * size_t(u0)), Y = _mm_load_ps(xyzm + 4 * size_t(u1));
    __m128 Z = _mm_load_ps(xyzm + 4 * size_t(u2)), M = _mm_load_ps(xyzm + 4 * size_t(u3));
    _MM_TRANSPOSE4_PS(X, Y, Z, M);
    const __m128 dx = _mm_sub_ps(xi, X), dy = _mm_sub_ps(yi, Y), dz = _mm_sub_ps(zi, Z);
    const __m128 d2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
    const __m128 q = _mm_max_ps(_mm_sub_ps(one, _mm_mul_ps(d2, vinv)), zero);
    const __m128 wgt = _mm_mul_ps(_mm_mul_ps(_mm_mul_ps(vc6, q), q), q);
    const __m128 keep = _mm_and_ps(_mm_cmplt_ps(d2, vh2), _mm_castsi128_ps(valid));
    const __m128 wk = _mm_and_ps(keep, wgt);
    acc0 = _mm_add_pd(acc0, _mm_mul_pd(_mm_cvtps_pd(M), _mm_cvtps_pd(wk)));
    acc1 = _mm_add_pd(acc1, _mm_mul_pd(_mm_cvtps_pd(_mm_movehl_ps(M, M)), _mm_cvtps_pd(_mm_movehl_ps(wk, wk))));
  }
  self_seen = _mm_movemask_epi8(seen) != 0;
  double a[2], b[2];
  _mm_storeu_pd(a, acc0);
  _mm_storeu_pd(b, acc1);
  return (a[0] + a[1]) + (b[0] + b[1]);
#else
  const float x = xyzm[4 * t], y = xyzm[4 * t + 1], z = xyzm[4 * t + 2];
  double rho = 0.0;
  self_seen = false;
  for (uint32_t e = 0; e < count; ++e) {
    const uint32_t u = list[e];
    const float dx = x - xyzm[4 * u], dy = y - xyzm[4 * u + 1], dz = z - xyzm[4 * u + 2];
    const float d2 = dx * dx + dy * dy + dz * dz;
    self_seen |= u == t;
    const float q = max0f(1.0f - d2 * inv_h2);
    rho += double(xyzm[4 * u + 3]) * double(keep_if_less(d2, h2, c6 * q * q * q));
  }
  return rho;
#endif
}

/// Sum (N, double) of the enabled pair forces on slot t over the count slots list[0..count)
/// (self and coincident entries give exactly 0): the terms of compute_sph_pair_forces with
/// the per-particle divisions hoisted. SSE2 path: four neighbours at a time (their
/// PairSlot records loaded and transposed), the scalar loop's expressions except that
/// 1/r, 1/|W| and 1/hc^3 come from rsqrt/rcp estimates refined by a Newton step (a few
/// float ulp per term) and |W| > omega_min (m_i + m_j) is compared squared; each lane
/// summed in its own double accumulator, the lane sums added at the end (a fixed order:
/// deterministic, not the scalar loop's order).
inline void pair_force_sum(const SphSortedWork::PairSlot* ps, uint32_t t, const uint32_t* list, uint32_t count,
                           const PairParams& pp, double out[3]) {
  const SphSortedWork::PairSlot me = ps[t];
#if defined(__SSE2__)
  const __m128 xi = _mm_set1_ps(me.x), yi = _mm_set1_ps(me.y), zi = _mm_set1_ps(me.z);
  const __m128 r_i = _mm_set1_ps(me.r), h_i = _mm_set1_ps(me.h), inv_h_i = _mm_set1_ps(me.inv_h);
  const __m128 c_i = _mm_set1_ps(me.spiky), V_i = _mm_set1_ps(me.volume), P_i = _mm_set1_ps(me.pressure);
  const __m128 rho_i = _mm_set1_ps(me.rho), m_i = _mm_set1_ps(me.m);
  const __m128 wxi = _mm_set1_ps(me.wx * me.m), wyi = _mm_set1_ps(me.wy * me.m), wzi = _mm_set1_ps(me.wz * me.m);
  const __m128 one = _mm_set1_ps(1.0f), zero = _mm_setzero_ps(), half = _mm_set1_ps(0.5f), mhalf = _mm_set1_ps(-0.5f);
  const __m128 k_coh = _mm_set1_ps(pp.k_coh), eps_rho = _mm_set1_ps(pp.eps * me.rho), w_min = _mm_set1_ps(pp.w_min);
  const __m128 tiny = _mm_set1_ps(std::numeric_limits<float>::min());
  __m128d ax0 = _mm_setzero_pd(), ax1 = ax0, ay0 = ax0, ay1 = ax0, az0 = ax0, az1 = ax0;
  for (uint32_t e = 0; e < count; e += 4) {
    const uint32_t left = count - e;
    // Lanes past the list end read slot t (self: d2 = 0) and are masked like self.
    const uint32_t u0 = list[e], u1 = left > 1 ? list[e + 1] : t, u2 = left > 2 ? list[e + 2] : t,
                   u3 = left > 3 ? list[e + 3] : t;
    const float* s0 = &ps[u0].x;
    const float* s1 = &ps[u1].x;
    const float* s2 = &ps[u2].x;
    const float* s3 = &ps[u3].x;
    __m128 X = _mm_load_ps(s0), Y = _mm_load_ps(s1), Z = _mm_load_ps(s2), R = _mm_load_ps(s3);
    _MM_TRANSPOSE4_PS(X, Y, Z, R);
    __m128 H = _mm_load_ps(s0 + 4), IH = _mm_load_ps(s1 + 4), SP = _mm_load_ps(s2 + 4), VO = _mm_load_ps(s3 + 4);
    _MM_TRANSPOSE4_PS(H, IH, SP, VO);
    __m128 PR = _mm_load_ps(s0 + 8), RH = _mm_load_ps(s1 + 8), M = _mm_load_ps(s2 + 8), WX = _mm_load_ps(s3 + 8);
    _MM_TRANSPOSE4_PS(PR, RH, M, WX);
    const __m128 ddx = _mm_sub_ps(xi, X), ddy = _mm_sub_ps(yi, Y), ddz = _mm_sub_ps(zi, Z);
    const __m128 d2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(ddx, ddx), _mm_mul_ps(ddy, ddy)), _mm_mul_ps(ddz, ddz));
    // Self, padding and coincident entries: no direction. (d2 below the smallest normal
    // float, |x_ij| < 1.1e-19 m, counts as coincident: rsqrt treats denormals as 0.)
    const __m128 live = _mm_cmpgt_ps(d2, tiny);
    // 1/r from rsqrt's 12-bit estimate and one Newton step (relative error ~2e-7, i.e. a
    // few float ulp), r = d2 / r; lanes with d2 = 0 give inf/NaN and are masked below.
    const __m128 inv_r = rsqrt_nr(d2);
    const __m128 r = _mm_mul_ps(d2, inv_r);
    const __m128 ux = _mm_mul_ps(_mm_sub_ps(X, xi), inv_r), uy = _mm_mul_ps(_mm_sub_ps(Y, yi), inv_r),
                 uz = _mm_mul_ps(_mm_sub_ps(Z, zi), inv_r);  // i -> j
    __m128 a = zero;
    if (pp.pressure_on) {
      // Eq. (4): pressure, spiky gradient of both supports.
      const __m128 t_i = _mm_max_ps(_mm_sub_ps(one, _mm_mul_ps(r, inv_h_i)), zero);
      const __m128 t_j = _mm_max_ps(_mm_sub_ps(one, _mm_mul_ps(r, IH)), zero);
      const __m128 g_i = _mm_mul_ps(_mm_mul_ps(c_i, t_i), t_i), g_j = _mm_mul_ps(_mm_mul_ps(SP, t_j), t_j);
      const __m128 vp = _mm_mul_ps(_mm_mul_ps(V_i, VO), _mm_add_ps(P_i, PR));
      a = _mm_add_ps(a, _mm_mul_ps(_mm_mul_ps(mhalf, vp), _mm_add_ps(g_i, g_j)));
    }
    if (pp.cohesion_on) {
      // Eq. (8): constant kernel 3/(4 pi hc^3) of support hc = r_i + r_j.
      const __m128 hc = _mm_add_ps(r_i, R);
      const __m128 hc2 = _mm_mul_ps(hc, hc);
      const __m128 coh = _mm_mul_ps(_mm_mul_ps(k_coh, rcp_nr(_mm_mul_ps(hc2, hc))), _mm_mul_ps(half, _mm_add_ps(rho_i, RH)));
      a = _mm_add_ps(a, _mm_and_ps(_mm_cmplt_ps(d2, hc2), coh));
    }
    __m128 fx = _mm_mul_ps(ux, a), fy = _mm_mul_ps(uy, a), fz = _mm_mul_ps(uz, a);
    if (pp.vorticity_on) {
      // Eq. (7) over |x_ij| < max(h_i, h_j), omega_hat = W/|W|, W = m_i omega_i + m_j omega_j.
      __m128 WY = _mm_load_ps(s0 + 12), WZ = _mm_load_ps(s1 + 12), Q2 = _mm_load_ps(s2 + 12), Q3 = _mm_load_ps(s3 + 12);
      _MM_TRANSPOSE4_PS(WY, WZ, Q2, Q3);
      const __m128 h = _mm_max_ps(h_i, H);
      const __m128 Wx = _mm_add_ps(wxi, _mm_mul_ps(WX, M)), Wy = _mm_add_ps(wyi, _mm_mul_ps(WY, M)),
                   Wz = _mm_add_ps(wzi, _mm_mul_ps(WZ, M));
      // |W| > omega_min (m_i + m_j) compared squared; 1/|W| as 1/r above (|W|^2 >= tiny
      // keeps discarded lanes finite).
      const __m128 len2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(Wx, Wx), _mm_mul_ps(Wy, Wy)), _mm_mul_ps(Wz, Wz));
      const __m128 k_all = _mm_mul_ps(eps_rho, rsqrt_nr(_mm_max_ps(len2, tiny)));
      const __m128 wm = _mm_mul_ps(w_min, _mm_add_ps(m_i, M));
      const __m128 keep = _mm_and_ps(_mm_cmplt_ps(d2, _mm_mul_ps(h, h)), _mm_cmplt_ps(_mm_mul_ps(wm, wm), len2));
      const __m128 k = _mm_and_ps(keep, k_all);
      fx = _mm_add_ps(fx, _mm_mul_ps(_mm_sub_ps(_mm_mul_ps(uy, Wz), _mm_mul_ps(uz, Wy)), k));
      fy = _mm_add_ps(fy, _mm_mul_ps(_mm_sub_ps(_mm_mul_ps(uz, Wx), _mm_mul_ps(ux, Wz)), k));
      fz = _mm_add_ps(fz, _mm_mul_ps(_mm_sub_ps(_mm_mul_ps(ux, Wy), _mm_mul_ps(uy, Wx)), k));
    }
    fx = _mm_and_ps(fx, live), fy = _mm_and_ps(fy, live), fz = _mm_and_ps(fz, live);
    ax0 = _mm_add_pd(ax0, _mm_cvtps_pd(fx)), ax1 = _mm_add_pd(ax1, _mm_cvtps_pd(_mm_movehl_ps(fx, fx)));
    ay0 = _mm_add_pd(ay0, _mm_cvtps_pd(fy)), ay1 = _mm_add_pd(ay1, _mm_cvtps_pd(_mm_movehl_ps(fy, fy)));
    az0 = _mm_add_pd(az0, _mm_cvtps_pd(fz)), az1 = _mm_add_pd(az1, _mm_cvtps_pd(_mm_movehl_ps(fz, fz)));
  }
  const auto hsum = [](__m128d lo, __m128d hi) {
    double l[2], h[2];
    _mm_storeu_pd(l, lo);
    _mm_storeu_pd(h, hi);
    return (l[0] + l[1]) + (h[0] + h[1]);
  };
  out[0] = hsum(ax0, ax1);
  out[1] = hsum(ay0, ay1);
  out[2] = hsum(az0, az1);
#else
  const float r_i = me.r, h_i = me.h, inv_h_i = me.inv_h, c_i = me.spiky, m_i = me.m;
  const float rho_i = me.rho, P_i = me.pressure, V_i = me.volume;
  const Vec3f om_i{me.wx, me.wy, me.wz};
  const Vec3f x{me.x, me.y, me.z};
  double ax = 0.0, ay = 0.0, az = 0.0;
  for (uint32_t e = 0; e < count; ++e) {
    const SphSortedWork::PairSlot& o = ps[list[e]];
    const float ddx = x.x - o.x, ddy = x.y - o.y, ddz = x.z - o.z;
    const float d2 = ddx * ddx + ddy * ddy + ddz * ddz;
    if (!(d2 > 0.0f)) continue;  // self or coincident: no direction
    const float r = std::sqrt(d2);
    const float inv_r = 1.0f / r;
    const Vec3f uv{(o.x - x.x) * inv_r, (o.y - x.y) * inv_r, (o.z - x.z) * inv_r};  // i -> j
    float a = 0.0f;
    if (pp.pressure_on) {  // eq. (4)
      const float t_i = max0f(1.0f - r * inv_h_i), t_j = max0f(1.0f - r * o.inv_h);
      const float g_i = c_i * t_i * t_i, g_j = o.spiky * t_j * t_j;
      a += -0.5f * ((V_i * o.volume) * (P_i + o.pressure)) * (g_i + g_j);
    }
    if (pp.cohesion_on) {  // eq. (8)
      const float hc = r_i + o.r;
      const float coh = pp.k_coh / (hc * hc * hc) * (0.5f * (rho_i + o.rho));
      a += keep_if_less(d2, hc * hc, coh);
    }
    Vec3f f = uv * a;
    if (pp.vorticity_on) {  // eq. (7)
      const float h = std::max(h_i, o.h);
      const Vec3f W = om_i * m_i + Vec3f{o.wx, o.wy, o.wz} * o.m;
      const float len = length(W);
      const float k_all = pp.eps * rho_i / (len > 0.0f ? len : std::numeric_limits<float>::min());
      const float k = keep_if_less(d2, h * h, keep_if_less(pp.w_min * (m_i + o.m), len, k_all));
      f += cross(uv, W) * k;
    }
    ax += f.x;
    ay += f.y;
    az += f.z;
  }
  out[0] = ax;
  out[1] = ay;
  out[2] = az;
#endif
}
#endif  // BUBBLES_SPH_AVX2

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
        if (list.size() < size + len + 8) list.resize(std::max(2 * list.size(), size + len + 1024));
        uint32_t* dst = list.data() + size;
        uint32_t nh = 0;
        // Eight candidates at a time: distances (the same float operations, in the same
        // order, as dot(r_vec, r_vec)) four- or eight-wide, an 8-bit hit mask, and a branch-free
        // append of the hits through a table of set-bit positions. Lanes past len are
        // masked off (their loads read the grid's padding or the next row's slots).
        for (uint32_t q = 0; q < len; q += 8) {
          const uint32_t at = base + q;
          unsigned mask = hit_mask8(sx + at, sy + at, sz + at, x, r2);
          if (len - q < 8) mask &= (1u << (len - q)) - 1u;
          append8(dst + nh, at, mask);
          nh += kBitTable.count[mask];
        }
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


/// Neighbour lists and densities of the slot blocks [b_begin, b_end) (see
/// compute_sph_forces_sorted).
void lists_density_blocks(const SweepContext& c, uint32_t b_begin, uint32_t b_end) {
  SphSortedWork& w = *c.w;
  BubbleParticles& p = *c.p;
  const uint32_t block = SphSortedWork::kBlock;
  const size_t n = c.n;
  for (uint32_t bi = b_begin; bi != b_end; ++bi) {
    std::vector<uint32_t>& list = w.lists[bi];
    size_t size = 0;
    const uint32_t t_end = uint32_t(std::min<size_t>(n, size_t(bi + 1) * block));
    for (uint32_t t = bi * block; t < t_end; ++t) {
      const float h_i = w.h[t];
      w.list_begin[t] = uint32_t(size);
      const bool truncated = gather_neighbors(*c.grid, c.sx, c.sy, c.sz, t, c.radius, c.cap, list, size);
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
      bool self_seen = false;
      const uint32_t count = w.list_end[t] - w.list_begin[t];
      double rho = density_sum(w.xyzm.data(), t, list.data() + w.list_begin[t], count, h2, inv_h2, c6, self_seen);
      if (!self_seen) rho += double(w.m[t]) * double(poly6(0.0f));  // only when capped
      const float rho_f = float(rho);
      w.rho[t] = rho_f;
      w.pressure[t] = c.pressure_k * rho_f;
      w.volume[t] = rho_f > 0.0f ? w.m[t] / rho_f : 0.0f;
      w.capped[t] = truncated ? 1 : 0;
      w.others[t] = count - (self_seen ? 1u : 0u);
      const uint32_t i = c.sorted[t];
      p.density[i] = rho_f;
      p.pressure[i] = w.pressure[t];
    }
  }
}

/// Pair forces of the slots [t_begin, t_end) over their lists (see
/// compute_sph_forces_sorted), and the others' counts.
void pair_forces_slots(const SweepContext& c, uint32_t t_begin, uint32_t t_end) {
  const SphSortedWork& w = *c.w;
  const SphSortedWork::PairSlot* ps = w.pair.data();
  for (uint32_t t = t_begin; t < t_end; ++t) {
    const uint32_t* list = w.lists[t / SphSortedWork::kBlock].data();
    double f[3];
    pair_force_sum(ps, t, list + w.list_begin[t], w.list_end[t] - w.list_begin[t], c.pp, f);
    const uint32_t i = c.sorted[t];
    store_force(*c.p, i, f[0], f[1], f[2], c.mode);
    if (c.others != nullptr) c.others[i] = w.others[t];
  }
}
