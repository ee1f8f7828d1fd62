// AVX2 kernels of sph_sweeps.inc (included there when BUBBLES_SPH_AVX2 is defined, inside
// sph_forces.cpp's AVX2 region). Each is the baseline SSE2 kernel eight lanes wide: the
// same float operations per lane, in the same order, and the lane sums added to the same
// double accumulators in the same order (lanes 0-3 hold entries e..e+3, which the SSE2
// loop adds first, lanes 4-7 entries e+4..e+7, added next), so results are bitwise those
// of the baseline path. No include guard (on purpose).

// The four 128-bit rows r0..r3 of slots s[0..3] (low halves) and s[4..7] (high halves) at
// float offset `off` of their records, transposed in each half: field q of slots 0..3 in
// lanes 0-3 of out[q], of slots 4..7 in lanes 4-7.
inline void load_transpose8(const float* const s[8], size_t off, __m256 out[4]) {
  __m256 r[4];
  for (int k = 0; k < 4; ++k)
    r[k] = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_load_ps(s[k] + off)), _mm_load_ps(s[k + 4] + off), 1);
  const __m256 t0 = _mm256_unpacklo_ps(r[0], r[1]), t1 = _mm256_unpackhi_ps(r[0], r[1]);
  const __m256 t2 = _mm256_unpacklo_ps(r[2], r[3]), t3 = _mm256_unpackhi_ps(r[2], r[3]);
  out[0] = _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(1, 0, 1, 0));
  out[1] = _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(3, 2, 3, 2));
  out[2] = _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(1, 0, 1, 0));
  out[3] = _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(3, 2, 3, 2));
}

// Adds the eight float lanes of v to the four double lanes of acc: lanes 0-3, then 4-7.
inline __m256d add_lanes8(__m256d acc, __m256 v) {
  acc = _mm256_add_pd(acc, _mm256_cvtps_pd(_mm256_castps256_ps128(v)));
  return _mm256_add_pd(acc, _mm256_cvtps_pd(_mm256_extractf128_ps(v, 1)));
}

// (l0 + l1) + (l2 + l3): the baseline's final sum of its two two-lane accumulators.
inline double hsum4(__m256d acc) {
  alignas(32) double l[4];
  _mm256_store_pd(l, acc);
  return (l[0] + l[1]) + (l[2] + l[3]);
}

inline __m256 rsqrt_nr8(__m256 v) {
  const __m256 y = _mm256_rsqrt_ps(v);
  return _mm256_mul_ps(y, _mm256_sub_ps(_mm256_set1_ps(1.5f),
                                        _mm256_mul_ps(_mm256_mul_ps(_mm256_set1_ps(0.5f), v), _mm256_mul_ps(y, y))));
}
inline __m256 rcp_nr8(__m256 v) {
  const __m256 y = _mm256_rcp_ps(v);
  return _mm256_mul_ps(y, _mm256_sub_ps(_mm256_set1_ps(2.0f), _mm256_mul_ps(v, y)));
}

// hit_mask4 for the eight candidates at (px, py, pz) in one step.
inline unsigned hit_mask8(const float* px, const float* py, const float* pz, Vec3f x, float r2) {
  const __m256 dx = _mm256_sub_ps(_mm256_set1_ps(x.x), _mm256_loadu_ps(px));
  const __m256 dy = _mm256_sub_ps(_mm256_set1_ps(x.y), _mm256_loadu_ps(py));
  const __m256 dz = _mm256_sub_ps(_mm256_set1_ps(x.z), _mm256_loadu_ps(pz));
  const __m256 d2 = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(dx, dx), _mm256_mul_ps(dy, dy)), _mm256_mul_ps(dz, dz));
  return unsigned(_mm256_movemask_ps(_mm256_cmp_ps(d2, _mm256_set1_ps(r2), _CMP_LT_OQ)));
}

// Slots of list entries e..e+7; entries past count read slot t (masked by the callers).
// One vector load (masked at the list's tail, so nothing past count is touched).
inline void lane_slots8(const uint32_t* list, uint32_t e, uint32_t count, uint32_t t, uint32_t u[8]) {
  const uint32_t left = count - e;
  __m256i v;
  if (left >= 8) {
    v = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(list + e));
  } else {
    const __m256i m = _mm256_cmpgt_epi32(_mm256_set1_epi32(int(left)), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
    v = _mm256_blendv_epi8(_mm256_set1_epi32(int(t)), _mm256_maskload_epi32(reinterpret_cast<const int*>(list + e), m),
                           m);
  }
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(u), v);
}

// density_sum (sph_sweeps.inc), eight entries at a time.
inline double density_sum(const float* xyzm, uint32_t t, const uint32_t* list, uint32_t count, float h2, float inv_h2,
                          float c6, bool& self_seen) {
  const __m256 xi = _mm256_set1_ps(xyzm[4 * t]), yi = _mm256_set1_ps(xyzm[4 * t + 1]),
               zi = _mm256_set1_ps(xyzm[4 * t + 2]);
  const __m256 vh2 = _mm256_set1_ps(h2), vinv = _mm256_set1_ps(inv_h2), vc6 = _mm256_set1_ps(c6);
  const __m256 one = _mm256_set1_ps(1.0f), zero = _mm256_setzero_ps();
  const __m256i self = _mm256_set1_epi32(int(t));
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  __m256i seen = _mm256_setzero_si256();
  __m256d acc = _mm256_setzero_pd();
  for (uint32_t e = 0; e < count; e += 8) {
    uint32_t u[8];
    lane_slots8(list, e, count, t, u);
    const __m256i valid = _mm256_cmpgt_epi32(_mm256_set1_epi32(int(std::min(count - e, 8u))), lane);
    const __m256i idx = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(u));
    seen = _mm256_or_si256(seen, _mm256_and_si256(valid, _mm256_cmpeq_epi32(idx, self)));
    const float* s[8];
    for (int q = 0; q < 8; ++q) s[q] = xyzm + 4 * size_t(u[q]);
    __m256 v[4];
    load_transpose8(s, 0, v);
    const __m256 dx = _mm256_sub_ps(xi, v[0]), dy = _mm256_sub_ps(yi, v[1]), dz = _mm256_sub_ps(zi, v[2]);
    const __m256 d2 = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(dx, dx), _mm256_mul_ps(dy, dy)), _mm256_mul_ps(dz, dz));
    const __m256 q = _mm256_max_ps(_mm256_sub_ps(one, _mm256_mul_ps(d2, vinv)), zero);
    const __m256 wgt = _mm256_mul_ps(_mm256_mul_ps(_mm256_mul_ps(vc6, q), q), q);
    const __m256 keep = _mm256_and_ps(_mm256_cmp_ps(d2, vh2, _CMP_LT_OQ), _mm256_castsi256_ps(valid));
    const __m256 wk = _mm256_and_ps(keep, wgt);
    const __m256 M = v[3];
    acc = _mm256_add_pd(acc, _mm256_mul_pd(_mm256_cvtps_pd(_mm256_castps256_ps128(M)),
                                           _mm256_cvtps_pd(_mm256_castps256_ps128(wk))));
    acc = _mm256_add_pd(acc, _mm256_mul_pd(_mm256_cvtps_pd(_mm256_extractf128_ps(M, 1)),
                                           _mm256_cvtps_pd(_mm256_extractf128_ps(wk, 1))));
  }
  self_seen = _mm256_movemask_epi8(seen) != 0;
  return hsum4(acc);
}

// pair_force_sum (sph_sweeps.inc), eight neighbours at a time.
inline void pair_force_sum(const SphSortedWork::PairSlot* ps, uint32_t t, const uint32_t* list, uint32_t count,
                           const PairParams& pp, double out[3]) {
  const SphSortedWork::PairSlot me = ps[t];
  const __m256 xi = _mm256_set1_ps(me.x), yi = _mm256_set1_ps(me.y), zi = _mm256_set1_ps(me.z);
  const __m256 r_i = _mm256_set1_ps(me.r), h_i = _mm256_set1_ps(me.h), inv_h_i = _mm256_set1_ps(me.inv_h);
  const __m256 c_i = _mm256_set1_ps(me.spiky), V_i = _mm256_set1_ps(me.volume), P_i = _mm256_set1_ps(me.pressure);
  const __m256 rho_i = _mm256_set1_ps(me.rho), m_i = _mm256_set1_ps(me.m);
  const __m256 wxi = _mm256_set1_ps(me.wx * me.m), wyi = _mm256_set1_ps(me.wy * me.m), wzi = _mm256_set1_ps(me.wz * me.m);
  const __m256 one = _mm256_set1_ps(1.0f), zero = _mm256_setzero_ps(), half = _mm256_set1_ps(0.5f),
               mhalf = _mm256_set1_ps(-0.5f);
  const __m256 k_coh = _mm256_set1_ps(pp.k_coh), eps_rho = _mm256_set1_ps(pp.eps * me.rho),
               w_min = _mm256_set1_ps(pp.w_min);
  const __m256 tiny = _mm256_set1_ps(std::numeric_limits<float>::min());
  __m256d ax = _mm256_setzero_pd(), ay = ax, az = ax;
  for (uint32_t e = 0; e < count; e += 8) {
    uint32_t u[8];
    lane_slots8(list, e, count, t, u);
    const float* s[8];
    for (int q = 0; q < 8; ++q) s[q] = &ps[u[q]].x;
    __m256 A[4], B[4], C[4];
    load_transpose8(s, 0, A);  // x y z r
    load_transpose8(s, 4, B);  // h inv_h spiky volume
    load_transpose8(s, 8, C);  // pressure rho m wx
    const __m256 X = A[0], Y = A[1], Z = A[2], R = A[3];
    const __m256 H = B[0], IH = B[1], SP = B[2], VO = B[3];
    const __m256 PR = C[0], RH = C[1], M = C[2], WX = C[3];
    const __m256 ddx = _mm256_sub_ps(xi, X), ddy = _mm256_sub_ps(yi, Y), ddz = _mm256_sub_ps(zi, Z);
    const __m256 d2 =
        _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(ddx, ddx), _mm256_mul_ps(ddy, ddy)), _mm256_mul_ps(ddz, ddz));
    const __m256 live = _mm256_cmp_ps(d2, tiny, _CMP_GT_OQ);
    const __m256 inv_r = rsqrt_nr8(d2);
    const __m256 r = _mm256_mul_ps(d2, inv_r);
    const __m256 ux = _mm256_mul_ps(_mm256_sub_ps(X, xi), inv_r), uy = _mm256_mul_ps(_mm256_sub_ps(Y, yi), inv_r),
                 uz = _mm256_mul_ps(_mm256_sub_ps(Z, zi), inv_r);  // i -> j
    __m256 a = zero;
    if (pp.pressure_on) {  // eq. (4)
      const __m256 t_i = _mm256_max_ps(_mm256_sub_ps(one, _mm256_mul_ps(r, inv_h_i)), zero);
      const __m256 t_j = _mm256_max_ps(_mm256_sub_ps(one, _mm256_mul_ps(r, IH)), zero);
      const __m256 g_i = _mm256_mul_ps(_mm256_mul_ps(c_i, t_i), t_i), g_j = _mm256_mul_ps(_mm256_mul_ps(SP, t_j), t_j);
      const __m256 vp = _mm256_mul_ps(_mm256_mul_ps(V_i, VO), _mm256_add_ps(P_i, PR));
      a = _mm256_add_ps(a, _mm256_mul_ps(_mm256_mul_ps(mhalf, vp), _mm256_add_ps(g_i, g_j)));
    }
    if (pp.cohesion_on) {  // eq. (8)
      const __m256 hc = _mm256_add_ps(r_i, R);
      const __m256 hc2 = _mm256_mul_ps(hc, hc);
      const __m256 coh = _mm256_mul_ps(_mm256_mul_ps(k_coh, rcp_nr8(_mm256_mul_ps(hc2, hc))),
                                       _mm256_mul_ps(half, _mm256_add_ps(rho_i, RH)));
      a = _mm256_add_ps(a, _mm256_and_ps(_mm256_cmp_ps(d2, hc2, _CMP_LT_OQ), coh));
    }
    __m256 fx = _mm256_mul_ps(ux, a), fy = _mm256_mul_ps(uy, a), fz = _mm256_mul_ps(uz, a);
    if (pp.vorticity_on) {  // eq. (7)
      __m256 D[4];
      load_transpose8(s, 12, D);  // wy wz pad pad
      const __m256 WY = D[0], WZ = D[1];
      const __m256 h = _mm256_max_ps(h_i, H);
      const __m256 Wx = _mm256_add_ps(wxi, _mm256_mul_ps(WX, M)), Wy = _mm256_add_ps(wyi, _mm256_mul_ps(WY, M)),
                   Wz = _mm256_add_ps(wzi, _mm256_mul_ps(WZ, M));
      const __m256 len2 =
          _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(Wx, Wx), _mm256_mul_ps(Wy, Wy)), _mm256_mul_ps(Wz, Wz));
      const __m256 k_all = _mm256_mul_ps(eps_rho, rsqrt_nr8(_mm256_max_ps(len2, tiny)));
      const __m256 wm = _mm256_mul_ps(w_min, _mm256_add_ps(m_i, M));
      const __m256 keep = _mm256_and_ps(_mm256_cmp_ps(d2, _mm256_mul_ps(h, h), _CMP_LT_OQ),
                                        _mm256_cmp_ps(_mm256_mul_ps(wm, wm), len2, _CMP_LT_OQ));
      const __m256 k = _mm256_and_ps(keep, k_all);
      fx = _mm256_add_ps(fx, _mm256_mul_ps(_mm256_sub_ps(_mm256_mul_ps(uy, Wz), _mm256_mul_ps(uz, Wy)), k));
      fy = _mm256_add_ps(fy, _mm256_mul_ps(_mm256_sub_ps(_mm256_mul_ps(uz, Wx), _mm256_mul_ps(ux, Wz)), k));
      fz = _mm256_add_ps(fz, _mm256_mul_ps(_mm256_sub_ps(_mm256_mul_ps(ux, Wy), _mm256_mul_ps(uy, Wx)), k));
    }
    fx = _mm256_and_ps(fx, live), fy = _mm256_and_ps(fy, live), fz = _mm256_and_ps(fz, live);
    ax = add_lanes8(ax, fx);
    ay = add_lanes8(ay, fy);
    az = add_lanes8(az, fz);
  }
  out[0] = hsum4(ax);
  out[1] = hsum4(ay);
  out[2] = hsum4(az);
}
