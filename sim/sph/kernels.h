#pragma once
/// SPH smoothing kernels of Müller, Charypar & Gross 2003 ("Particle-based fluid simulation
/// for interactive applications", SCA 2003, §3.5 eqs. (20)-(22)), in 3D, with support
/// radius h (m): W(r, h) = 0 for r >= h. Plus the constant (box) kernel that Hong et al.
/// 2008 use for the cohesive attraction, eq. (8).
///
/// Every W integrates to 1 over the ball |r| < h, so W has units 1/m^3, a gradient 1/m^4
/// and a Laplacian 1/m^5. The coefficients are written in q = r/h (W = C/h^3 * f(q)) so
/// no power of h above the fifth is formed: h^9 underflows float for h < 6e-5 m.
///
/// Vector convention: r_vec = x_i - x_j (world m), the vector FROM the neighbour j TO the
/// particle i, so gradients are d/dx_i of W(|x_i - x_j|). Hong et al. 2008 write
/// x_ij = x_j - x_i; where their formulas use x_ij, flip the sign (done at the call site).
///
/// These are small pure functions (STYLE 4): no allocation, branches only on the support.
/// Each has a GLSL twin in the compute backend.
#include "sim/core/vec.h"

namespace bubbles {

/// pi in float.
inline constexpr float kPiF = 3.14159265358979323846f;

// ---- poly6 ---------------------------------------------------------------------------

/// poly6 kernel from the squared distance r2 = |r|^2 (m^2), support h (m), in 1/m^3:
/// W = 315/(64 pi h^9) (h^2 - r^2)^3 (Müller et al. 2003, eq. 20), = 315/(64 pi h^3)(1-q^2)^3.
/// Needs no square root: the kernel of choice for density.
inline float poly6_w_r2(float r2, float h) {
  const float inv_h2 = 1.0f / (h * h);
  const float t = 1.0f - r2 * inv_h2;  // 1 - q^2
  if (!(t > 0.0f)) return 0.0f;        // outside support (also r2 NaN)
  const float c = 315.0f / (64.0f * kPiF) / (h * h * h);
  return c * t * t * t;
}

/// poly6 kernel from the distance r (m), support h (m), in 1/m^3 (Müller et al. 2003, eq. 20).
inline float poly6_w(float r, float h) { return poly6_w_r2(r * r, h); }

/// Gradient d/dx_i of poly6 W(|r_vec|, h), r_vec = x_i - x_j (m), in 1/m^4:
/// grad W = -945/(32 pi h^9) (h^2 - r^2)^2 r_vec (derivative of eq. 20).
inline Vec3f poly6_grad(Vec3f r_vec, float h) {
  const float inv_h2 = 1.0f / (h * h);
  const float t = 1.0f - dot(r_vec, r_vec) * inv_h2;
  if (!(t > 0.0f)) return Vec3f{};
  const float c = -945.0f / (32.0f * kPiF) / (h * h * h * h * h);
  return r_vec * (c * t * t);
}

// ---- spiky ---------------------------------------------------------------------------

/// Spiky kernel of the distance r (m), support h (m), in 1/m^3:
/// W = 15/(pi h^6) (h - r)^3 (Müller et al. 2003, eq. 21), = 15/(pi h^3)(1-q)^3.
/// Its gradient does not vanish at r -> 0: the kernel for pressure forces.
inline float spiky_w(float r, float h) {
  const float t = 1.0f - r / h;  // 1 - q
  if (!(t > 0.0f) || r < 0.0f) return 0.0f;
  const float c = 15.0f / kPiF / (h * h * h);
  return c * t * t * t;
}

/// Gradient d/dx_i of spiky W(|r_vec|, h), r_vec = x_i - x_j (m), in 1/m^4:
/// grad W = -45/(pi h^6) (h - r)^2 r_vec/r (derivative of eq. 21). Points from i towards j
/// (W falls with distance). At r = 0 the direction is undefined and the zero vector is
/// returned, which keeps pair forces antisymmetric (f_ij = -f_ji).
inline Vec3f spiky_grad(Vec3f r_vec, float h) {
  const float r2 = dot(r_vec, r_vec);
  if (!(r2 > 0.0f)) return Vec3f{};
  const float r = std::sqrt(r2);
  const float t = 1.0f - r / h;
  if (!(t > 0.0f)) return Vec3f{};
  const float c = -45.0f / kPiF / (h * h * h * h);  // -45/(pi h^4) (1-q)^2 / r
  return r_vec * (c * t * t / r);
}

// ---- viscosity -----------------------------------------------------------------------

/// Viscosity kernel of the distance r > 0 (m), support h (m), in 1/m^3 (Müller et al.
/// 2003, eq. 22): W = 15/(2 pi h^3) (-r^3/(2h^3) + r^2/h^2 + h/(2r) - 1). Diverges like
/// h/(2r) as r -> 0 (integrably: r^2 W -> 0); returns +inf at r = 0.
inline float viscosity_w(float r, float h) {
  const float q = r / h;
  if (!(q < 1.0f) || r < 0.0f) return 0.0f;
  const float c = 15.0f / (2.0f * kPiF) / (h * h * h);
  // -q^3/2 + q^2 + 1/(2q) - 1 = (1 - q)^3 (1 + q) / (2q): the same polynomial, factored
  // so that it has no cancellation near q = 1 (where it vanishes like (1 - q)^3).
  const float t = 1.0f - q;
  return c * t * t * t * (1.0f + q) / (2.0f * q);
}

/// Laplacian of the viscosity kernel, distance r (m), support h (m), in 1/m^5:
/// lap W = 45/(pi h^6) (h - r) (Müller et al. 2003, eq. 22), = 45/(pi h^5)(1-q).
inline float viscosity_laplacian(float r, float h) {
  const float t = 1.0f - r / h;
  if (!(t > 0.0f) || r < 0.0f) return 0.0f;
  const float c = 45.0f / kPiF / (h * h * h * h * h);
  return c * t;
}

// ---- constant (box) kernel for cohesion -----------------------------------------------

/// Constant kernel from the squared distance r2 (m^2), support h (m), in 1/m^3:
/// W = 3/(4 pi h^3) for r < h, else 0: normalised to 1 over the ball. Hong et al. 2008,
/// eq. (8), use "a constant-valued function" for W_attraction with support r_i + r_j.
inline float cohesion_w_r2(float r2, float h) {
  if (!(r2 < h * h)) return 0.0f;
  return 3.0f / (4.0f * kPiF) / (h * h * h);
}

/// Constant kernel of the distance r (m), support h (m), in 1/m^3 (see cohesion_w_r2).
inline float cohesion_w(float r, float h) { return r < 0.0f ? 0.0f : cohesion_w_r2(r * r, h); }

}  // namespace bubbles
