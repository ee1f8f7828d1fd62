#include "sim/grid/advection.h"

#include <algorithm>
#include <memory>

#include "sim/core/parallel.h"

namespace bubbles {
namespace {

// Performance notes (issue 8). Every kernel below computes the same floating-point
// expressions, in the same order, as the reference samplers of sim/grid/mac_grid.h
// (TrilinearStencil, sample_cell_space, sample_velocity, GridDesc::to_cell_space), so the
// results are bitwise those of the straightforward formulation kept in the comments. What
// differs is structure only:
//  - TrilinearStencil clamps with std::fmin/std::fmax, which GCC compiles to libm calls
//    (six per sample); FieldView::clamp uses comparisons with the same results, NaN -> 0
//    and +0 for -0 included (as sim/sph/corner_stencil.h does).
//  - Per-array constants (sizes, strides, clamp limits) are computed once per call.
//  - MacCormack's second pass used to trace the departure point again, trace the forward
//    point, and rebuild the forward step's stencil for its clamp bounds. The first pass
//    now keeps what the second needs (bounds, the forward point in cell space, whether
//    the face is corrected at all), and the two traces share their first velocity
//    sample (v(p), the same in both directions).

/// Read-only view of a sampled array with the constants of TrilinearStencil's clamp.
struct FieldView {
  const float* v;
  int nx, ny, nz;
  size_t sy, sz;          ///< strides of j and k (x fastest)
  float topx, topy, topz;  ///< float(n - 1): the largest coordinate
  int basex, basey, basez; ///< max(n - 2, 0): the largest lower corner

  explicit FieldView(const Array3f& f)
      : v(f.data()), nx(f.nx()), ny(f.ny()), nz(f.nz()), sy(size_t(f.nx())), sz(size_t(f.nx()) * size_t(f.ny())),
        topx(float(f.nx() - 1)), topy(float(f.ny() - 1)), topz(float(f.nz() - 1)),
        basex(std::max(f.nx() - 2, 0)), basey(std::max(f.ny() - 2, 0)), basez(std::max(f.nz() - 2, 0)) {}

  /// std::fmin(std::fmax(c, 0), top) for top >= 0, bitwise (a NaN c gives 0).
  static float clamp(float c, float top) {
    const float f = c > 0.0f ? c : 0.0f;
    return f < top ? f : top;
  }
};

/// TrilinearStencil(f, c): the 8 corner values and the upper weights.
struct Corners {
  float v[8];
  float tx, ty, tz;

  [[gnu::always_inline]] Corners(const FieldView& f, const Vec3f& c) {
    const float fx = FieldView::clamp(c.x, f.topx), fy = FieldView::clamp(c.y, f.topy),
                fz = FieldView::clamp(c.z, f.topz);
    const int i = std::min(int(fx), f.basex), j = std::min(int(fy), f.basey), k = std::min(int(fz), f.basez);
    const int i1 = std::min(i + 1, f.nx - 1), j1 = std::min(j + 1, f.ny - 1), k1 = std::min(k + 1, f.nz - 1);
    tx = fx - float(i), ty = fy - float(j), tz = fz - float(k);
    const float* r00 = f.v + size_t(j) * f.sy + size_t(k) * f.sz;
    const float* r10 = f.v + size_t(j1) * f.sy + size_t(k) * f.sz;
    const float* r01 = f.v + size_t(j) * f.sy + size_t(k1) * f.sz;
    const float* r11 = f.v + size_t(j1) * f.sy + size_t(k1) * f.sz;
    v[0] = r00[i], v[1] = r00[i1], v[2] = r10[i], v[3] = r10[i1];
    v[4] = r01[i], v[5] = r01[i1], v[6] = r11[i], v[7] = r11[i1];
  }
  /// TrilinearStencil::value(): along x, then y, then z.
  [[gnu::always_inline]] float value() const {
    auto lerp = [](float a, float b, float t) { return a + (b - a) * t; };
    return lerp(lerp(lerp(v[0], v[1], tx), lerp(v[2], v[3], tx), ty),
                lerp(lerp(v[4], v[5], tx), lerp(v[6], v[7], tx), ty), tz);
  }
  /// *std::min_element / *std::max_element of v (the first extreme, as those return).
  [[gnu::always_inline]] void bounds(float& lo, float& hi) const {
    lo = v[0], hi = v[0];
    for (int m = 1; m < 8; ++m) {
      if (v[m] < lo) lo = v[m];
      if (hi < v[m]) hi = v[m];
    }
  }
};

/// sample_cell_space(f, c).
[[gnu::always_inline]] inline float sample(const FieldView& f, const Vec3f& c) { return Corners(f, c).value(); }

/// The grid's world -> cell-space map and the velocity sampler of trace_back.
struct GridView {
  Vec3f origin;
  float dx;
  FieldView u, v, w;

  GridView(const GridDesc& g, const MacVelocity& vel) : origin(g.origin), dx(g.dx), u(vel[0]), v(vel[1]), w(vel[2]) {}

  /// GridDesc::to_cell_space(p).
  Vec3f cell(const Vec3f& p) const {
    return {(p.x - origin.x) / dx - 0.5f, (p.y - origin.y) / dx - 0.5f, (p.z - origin.z) / dx - 0.5f};
  }
  /// sample_velocity(g, vel, p): each component at its faces (half a cell lower along it).
  [[gnu::always_inline]] Vec3f velocity(const Vec3f& p) const {
    const Vec3f c = cell(p);
    return {sample(u, Vec3f(c.x + 0.5f, c.y, c.z)), sample(v, Vec3f(c.x, c.y + 0.5f, c.z)),
            sample(w, Vec3f(c.x, c.y, c.z + 0.5f))};
  }
  /// trace_back(g, vel, p, dt) given v1 = velocity(p): the explicit midpoint rule.
  Vec3f trace(const Vec3f& p, const Vec3f& v1, float dt) const {
    const Vec3f mid = p - v1 * (0.5f * dt);
    const Vec3f v2 = velocity(mid);
    return p - v2 * dt;
  }
};

/// beyond_open_wall() with the domain box and the open sides resolved once.
struct OpenWalls {
  bool any = false;
  Vec3f lo, hi;  ///< domain box (world m): g.origin, g.origin + g.extent()
  bool open_lo[3] = {false, false, false}, open_hi[3] = {false, false, false};

  OpenWalls(const GridDesc& g, const OpenBoundaryValue* outside) : lo(g.origin), hi(g.origin + g.extent()) {
    if (!outside) return;
    any = true;
    for (int a = 0; a < 3; ++a) {
      open_lo[a] = outside->walls[wall_index(a, 0)] == WallType::Open;
      open_hi[a] = outside->walls[wall_index(a, 1)] == WallType::Open;
    }
  }
  /// True when world point p lies beyond one of the open walls.
  bool beyond(const Vec3f& p) const {
    if (!any) return false;
    for (int a = 0; a < 3; ++a) {
      if (p[a] < lo[a] && open_lo[a]) return true;
      if (p[a] > hi[a] && open_hi[a]) return true;
    }
    return false;
  }
};

/// World position of sample (i,j,k) of a field staggered along AXIS (-1 = centred):
/// GridDesc::cell_center / face_center.
template <int AXIS>
inline Vec3f sample_position(const GridDesc& g, int i, int j, int k) {
  Vec3f p = g.cell_center(i, j, k);
  if constexpr (AXIS >= 0) p[AXIS] -= 0.5f * g.dx;
  return p;
}

/// Cell-space point c of a world point moved to the sample space of a field staggered
/// along AXIS (to_cell_space(p) + stagger(axis)). The 0 added along the other axes in
/// the reference form only turns a -0 coordinate into +0, which the clamp does anyway.
template <int AXIS>
inline Vec3f staggered(Vec3f c) {
  if constexpr (AXIS >= 0) c[AXIS] += 0.5f;
  return c;
}

/// What MacCormack's correction pass needs of a sample, kept by the forward pass.
/// Plain floats (no initialisers) so that the buffer is allocated without being filled.
struct Correction {
  float lo, hi;        ///< extrema of the forward step's interpolation stencil
  float bx, by, bz;    ///< cell-space point (staggered) where the forward step's value lands
};

/// One field (centred or one face component) advected by either scheme.
template <int AXIS>
void advect_field(const GridDesc& g, const MacVelocity& vel, float dt, AdvectionScheme scheme, const Array3f& in,
                  Array3f& out, Array3f& scratch, const Array3f* liquid_phi, const OpenBoundaryValue* outside,
                  std::unique_ptr<Correction[]>& corr, std::unique_ptr<uint8_t[]>& corrected, size_t& capacity) {
  const Vec3i n = in.size();
  // Every sample of out (and of scratch) is written below: resize only when the size
  // changes (Array3::resize also fills).
  if (out.size() != n) out.resize(n);
  const GridView gv(g, vel);
  const FieldView f_in(in);
  const OpenWalls walls(g, outside);
  if (scheme == AdvectionScheme::SemiLagrangian) {
    // Semi-Lagrangian (Stam 1999): in at the departure point.
    float* o = out.data();
    parallel_for_3d(n, [&](int i, int j, int k) {
      const Vec3f p = sample_position<AXIS>(g, i, j, k);
      const Vec3f p0 = gv.trace(p, gv.velocity(p), dt);
      o[in.index(i, j, k)] = walls.beyond(p0) ? outside->value : sample(f_in, staggered<AXIS>(gv.cell(p0)));
    });
    return;
  }
  // MacCormack (Selle et al. 2008, eqs. 5-7): forward SL step, backward SL step of the
  // result, half the round-trip error added back; the result is clamped to the extrema
  // of the forward step's interpolation stencil, which keeps it unconditionally stable.
  // A sample fed from outside an open wall (departure or forward point beyond it), or
  // (with liquid_phi) near the free surface, keeps the semi-Lagrangian value.
  if (scratch.size() != n) scratch.resize(n);
  const size_t count = in.count();
  if (capacity < count) {
    corr.reset(new Correction[count]);
    corrected.reset(new uint8_t[count]);
    capacity = count;
  }
  Correction* cr = corr.get();
  uint8_t* use = corrected.get();
  float* s = scratch.data();
  const FieldView f_phi = liquid_phi ? FieldView(*liquid_phi) : FieldView(in);
  const float band = -kMacCormackSurfaceBand * g.dx;
  const float ndt = -dt;
  parallel_for_3d(n, [&](int i, int j, int k) {
    const size_t idx = in.index(i, j, k);
    const Vec3f p = sample_position<AXIS>(g, i, j, k);
    const Vec3f v1 = gv.velocity(p);  // first stage of both traces
    const Vec3f p0 = gv.trace(p, v1, dt);
    use[idx] = 0;
    if (walls.beyond(p0)) {
      s[idx] = outside->value;
      return;
    }
    const Corners st(f_in, staggered<AXIS>(gv.cell(p0)));
    s[idx] = st.value();
    if (liquid_phi && std::max(sample(f_phi, gv.cell(p0)), sample(f_phi, gv.cell(p))) > band) return;
    const Vec3f back = gv.trace(p, v1, ndt);  // trace_back(p, -dt)
    if (walls.beyond(back)) return;
    Correction& c = cr[idx];
    st.bounds(c.lo, c.hi);
    const Vec3f cb = staggered<AXIS>(gv.cell(back));
    c.bx = cb.x, c.by = cb.y, c.bz = cb.z;
    use[idx] = 1;
  });
  const FieldView f_scratch(scratch);
  const float* src = in.data();
  float* o = out.data();
  parallel_for(int64_t(count), [&](int64_t m) {
    const size_t idx = size_t(m);
    if (!use[idx]) {
      o[idx] = s[idx];
      return;
    }
    const Correction& c = cr[idx];
    const float phi_hat_n = sample(f_scratch, Vec3f(c.bx, c.by, c.bz));
    const float value = s[idx] + 0.5f * (src[idx] - phi_hat_n);
    o[idx] = clampv(value, c.lo, c.hi);
  });
}

/// Buffers of MacCormack's forward pass, shared by the fields of one call.
struct CorrectionBuffers {
  std::unique_ptr<Correction[]> corr;
  std::unique_ptr<uint8_t[]> corrected;
  size_t capacity = 0;
};

template <int AXIS>
void advect_one(const GridDesc& g, const MacVelocity& vel, float dt, AdvectionScheme scheme, const Array3f& in,
                Array3f& out, Array3f& scratch, const Array3f* liquid_phi, const OpenBoundaryValue* outside,
                CorrectionBuffers& b) {
  advect_field<AXIS>(g, vel, dt, scheme, in, out, scratch, liquid_phi, outside, b.corr, b.corrected, b.capacity);
}

}  // namespace

Vec3f trace_back(const GridDesc& g, const MacVelocity& vel, const Vec3f& p, float dt) {
  // Explicit midpoint rule (RK2) backwards in time.
  const Vec3f v1 = sample_velocity(g, vel, p);
  const Vec3f mid = p - v1 * (0.5f * dt);
  const Vec3f v2 = sample_velocity(g, vel, mid);
  return p - v2 * dt;
}

Vec3f sample_velocity_fast(const GridDesc& g, const MacVelocity& vel, const Vec3f& p) {
  return GridView(g, vel).velocity(p);
}

float sample_cell_fast(const GridDesc& g, const Array3f& f, const Vec3f& p) {
  return sample(FieldView(f), g.to_cell_space(p));
}

void advect_cell_field(const GridDesc& g, const MacVelocity& vel, float dt, AdvectionScheme scheme,
                       const Array3f& in, Array3f& out, Array3f& scratch, const OpenBoundaryValue* outside) {
  CorrectionBuffers b;
  advect_one<-1>(g, vel, dt, scheme, in, out, scratch, nullptr, outside, b);
}

void advect_velocity(const GridDesc& g, const MacVelocity& vel, float dt, AdvectionScheme scheme,
                     const MacVelocity& in, MacVelocity& out, MacVelocity& scratch, const Array3f* liquid_phi) {
  CorrectionBuffers b;
  advect_one<0>(g, vel, dt, scheme, in[0], out[0], scratch[0], liquid_phi, nullptr, b);
  advect_one<1>(g, vel, dt, scheme, in[1], out[1], scratch[1], liquid_phi, nullptr, b);
  advect_one<2>(g, vel, dt, scheme, in[2], out[2], scratch[2], liquid_phi, nullptr, b);
}

}  // namespace bubbles
