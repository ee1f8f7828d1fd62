#version 450
// Water velocity at every bubble (interpolate_velocity / sample_velocity_with_feedback,
// sim/sph/reaction_feedback.h): u from the MAC faces and, with pass.flags & 1, the
// feedback du = sum_f w_f J_f / (rho dx^3) and 1/M_a = inv_mass sum_f w_f^2 from the face
// impulses accumulated so far (double). Writes the scratch record's u, du, inv_m.
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_fp64 : require
#include "layout.h"
#include "layout/sph_bubble.h"
#include "common/grid.glsl"
#include "sph/sph_bubble_common.glsl"
#include "sph/sph_bubble_fp64.glsl"
layout(local_size_x = BUBBLES_LOCAL_1D) in;
layout(push_constant) uniform Push { GpuBubblePass pass; };
BUBBLES_BUFFER_RO(0, float, px);
BUBBLES_BUFFER_RO(1, float, py);
BUBBLES_BUFFER_RO(2, float, pz);
BUBBLES_BUFFER_RO(3, float, u0);
BUBBLES_BUFFER_RO(4, float, u1);
BUBBLES_BUFFER_RO(5, float, u2);
BUBBLES_BUFFER_RO(6, double, j0);
BUBBLES_BUFFER_RO(7, double, j1);
BUBBLES_BUFFER_RO(8, double, j2);
BUBBLES_BUFFER(9, float, scratch);

float face_value(int a, uint i) { return a == 0 ? u0[i] : (a == 1 ? u1[i] : u2[i]); }
double face_impulse(int a, uint i) { return a == 0 ? j0[i] : (a == 1 ? j1[i] : j2[i]); }

void main() {
  const uint n = gl_GlobalInvocationID.x;
  if (n >= pass.n) return;
  const vec3 c0 = to_cell_space(pass.grid, vec3(px[n], py[n], pz[n]));
  const double inv_mass = unpack_double(pass.d_lo, pass.d_hi);
  const uint base = n * BUBBLES_SCRATCH_FLOATS;
  for (int a = 0; a < 3; ++a) {
    vec3 c = c0;
    precise float q = c[a] + 0.5;
    c[a] = q;
    const ivec3 nr = face_res(pass.grid, a);
    ivec3 lo, hi;
    vec3 f;
    corner_stencil(nr, c, lo, hi, f);
    float v[8];
    for (int k = 0; k < 8; ++k) v[k] = face_value(a, corner_index(nr, lo, hi, k));
    scratch[base + BUBBLES_SCRATCH_U + a] =
        lerp_exact(lerp_exact(lerp_exact(v[0], v[1], f.x), lerp_exact(v[2], v[3], f.x), f.y),
                   lerp_exact(lerp_exact(v[4], v[5], f.x), lerp_exact(v[6], v[7], f.x), f.y), f.z);
    if ((pass.flags & 1u) == 0u) continue;
    precise float mx = 1.0 - f.x, my = 1.0 - f.y, mz = 1.0 - f.z;
    const double wx[2] = double[2](double(mx), double(f.x)), wy[2] = double[2](double(my), double(f.y)),
                 wz[2] = double[2](double(mz), double(f.z));
    precise double s = 0.0LF, w2 = 0.0LF;
    for (int k = 0; k < 8; ++k) {
      precise double w = wx[k & 1] * wy[(k >> 1) & 1] * wz[k >> 2];
      s += w * face_impulse(a, corner_index(nr, lo, hi, k));
      w2 += w * w;
    }
    precise double du = s * inv_mass;
    precise double im = inv_mass * max(w2, 1e-12LF);
    scratch[base + BUBBLES_SCRATCH_DU + a] = float(du);
    scratch[base + BUBBLES_SCRATCH_INV_M + a] = float(im);
  }
}
