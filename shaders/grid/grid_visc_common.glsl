// Helpers of the viscosity kernels (include after layout.h, common/grid.glsl and
// common/dispatch.glsl). They mirror sim/grid/viscosity.cpp (ViscositySolver::prepare,
// edge_strain, apply_masked's general path) term by term, in double like the CPU.
// Stacked face and edge vectors: shaders/layout/viscosity.h.
#ifndef BUBBLES_SHADERS_GRID_VISC_COMMON_GLSL
#define BUBBLES_SHADERS_GRID_VISC_COMMON_GLSL

ivec3 visc_res(GpuViscosity p) { return ivec3(p.nx, p.ny, p.nz); }
ivec3 visc_offset(int a) { ivec3 o = ivec3(0); o[a] = 1; return o; }
/// Face array size of axis a (GridDesc::face_res).
ivec3 visc_face_res(GpuViscosity p, int a) { return visc_res(p) + visc_offset(a); }
/// First element of axis a's faces in the stacked face vector.
uint visc_face_base(GpuViscosity p, int a) { return a == 0 ? 0u : (a == 1 ? p.off1 : p.off2); }
/// Stacked index of face c of axis a.
uint visc_face(GpuViscosity p, int a, ivec3 c) { return visc_face_base(p, a) + array_index(visc_face_res(p, a), c); }
/// Axis and coordinates of stacked face f.
void visc_face_coord(GpuViscosity p, uint f, out int a, out ivec3 c) {
  a = f < p.off1 ? 0 : (f < p.off2 ? 1 : 2);
  c = array_coord(visc_face_res(p, a), f - visc_face_base(p, a));
}
/// Edge pairs: 0 = xy, 1 = xz, 2 = yz (kPairA/kPairB of viscosity.cpp).
int visc_pair_a(int q) { return q == 2 ? 1 : 0; }
int visc_pair_b(int q) { return q == 0 ? 1 : 2; }
int visc_pair_of(int a, int b) { return a + b - 1; }
ivec3 visc_edge_res(GpuViscosity p, int q) { return visc_res(p) + visc_offset(visc_pair_a(q)) + visc_offset(visc_pair_b(q)); }
uint visc_edge_count(GpuViscosity p, int q) { ivec3 n = visc_edge_res(p, q); return uint(n.x * n.y * n.z); }
uint visc_edge_base(GpuViscosity p, int q) { return q == 0 ? 0u : (q == 1 ? p.eoff1 : p.eoff2); }
/// Stacked index of edge e of pair q.
uint visc_edge(GpuViscosity p, int q, ivec3 e) { return visc_edge_base(p, q) + array_index(visc_edge_res(p, q), e); }
/// An axis with more than one cell (viscosity.cpp active_).
bool visc_active(GpuViscosity p, int a) { return visc_res(p)[a] > 1; }
bool visc_no_slip(GpuViscosity p, int a, int side) { return p.walls.type[2 * a + side] == BUBBLES_WALL_NOSLIP; }
/// Tangential ghost = sign * inside value: -1 across a no-slip wall, else +1.
double visc_ghost_sign(GpuViscosity p, int a, int side) { return visc_no_slip(p, a, side) ? -1.0LF : 1.0LF; }
/// Edge weight on a wall: 1/2 no-slip, 0 free slip.
double visc_wall_weight(GpuViscosity p, int a, int side) { return visc_no_slip(p, a, side) ? 0.5LF : 0.0LF; }
double visc_inv_dt(GpuViscosity p) { return packDouble2x32(uvec2(p.inv_dt_lo, p.inv_dt_hi)); }
double visc_scalar(GpuViscosity p) { return packDouble2x32(uvec2(p.s_lo, p.s_hi)); }
/// The right side b = rho u* / dt of stacked face f, rounded to float as the CPU does.
double visc_rhs(GpuViscosity p, float rho, float u) { return double(float(double(rho) * visc_inv_dt(p) * double(u))); }

/// NaN-sticky max of |values| (viscosity.cpp nan_max).
double visc_nan_max(double m, double v) {
  if (isnan(m)) return m;
  if (isnan(v)) return v;
  return v > m ? v : m;
}

/// Defines the workgroup reduction of two doubles per thread: `visc_reduce2(p, mx, sm)` writes
/// the NaN-sticky max of mx to partial[group] and the sum of sm (fixed tree) to
/// partial[groups + group] (the two slots of the group's partials). PART is the buffer.
#define BUBBLES_VISC_DEFINE_REDUCE2(PART)                                   \
  shared double visc_s_max[BUBBLES_LOCAL_1D];                               \
  shared double visc_s_sum[BUBBLES_LOCAL_1D];                               \
  void visc_reduce2(GpuViscosity p, double mx, double sm) {                 \
    const uint t = gl_LocalInvocationID.x;                                  \
    visc_s_max[t] = mx;                                                     \
    visc_s_sum[t] = sm;                                                     \
    barrier();                                                              \
    for (uint w = BUBBLES_LOCAL_1D / 2; w > 0; w >>= 1) {                   \
      if (t < w) {                                                          \
        visc_s_max[t] = visc_nan_max(visc_s_max[t], visc_s_max[t + w]);     \
        visc_s_sum[t] += visc_s_sum[t + w];                                 \
      }                                                                     \
      barrier();                                                            \
    }                                                                       \
    if (t == 0) {                                                           \
      const uint g = dispatch_group_index();                                \
      PART[g] = visc_s_max[0];                                              \
      PART[p.groups + g] = visc_s_sum[0];                                   \
    }                                                                       \
  }

/// Defines main() of a reducing face kernel: each thread calls FACE(n, mx, sm) (a
/// `void FACE(uint n, inout double mx, inout double sm)` defined before) on its faces of
/// the workgroup's chunk of BUBBLES_VISC_CHUNK faces, in a fixed order, then the group
/// reduces (visc_reduce2; BUBBLES_VISC_DEFINE_REDUCE2 must come first).
#define BUBBLES_VISC_DEFINE_REDUCING_MAIN(FACE)                                       \
  void main() {                                                                      \
    const uint base = dispatch_group_index() * BUBBLES_VISC_CHUNK + gl_LocalInvocationID.x; \
    double mx = 0.0LF, sm = 0.0LF;                                                   \
    for (uint k = 0u; k < BUBBLES_VISC_CHUNK; k += BUBBLES_LOCAL_1D)                 \
      if (base + k < p.total) FACE(base + k, mx, sm);                                \
    visc_reduce2(p, mx, sm);                                                         \
  }

#endif
