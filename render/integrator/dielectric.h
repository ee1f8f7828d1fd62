#pragma once
/// Scattering at a water/air interface of the CSG solid (water surface or bubble wall):
/// exact Fresnel choice between reflection and refraction, total internal reflection, and
/// optional GGX roughness (Walter et al. 2007). One pure function of the incident
/// direction, the normal and three uniforms, shared by the path tracer and its tests.
#include "sim/core/vec.h"

namespace bubbles::render {

/// Outcome of one interface scattering event.
struct InterfaceSample {
  Vec3f d{};             ///< new unit direction (world space)
  float weight = 0.0f;   ///< throughput multiplier (1 for a smooth interface before the
                         ///< radiance scaling; 0 when the sample is rejected)
  bool transmitted = false;  ///< crossed the interface (the medium flips)
  bool valid = false;        ///< false: the path ends (a rough sample below the surface)
};

/// Samples reflection or refraction at an interface with unit normal `n_out` pointing OUT
/// OF THE WATER, for unit incident direction `d` (travelling towards the surface).
/// `ior` = n_water / n_air at this interface; `alpha` = GGX roughness (0 = smooth, exact
/// Fresnel, mirror/Snell directions). Reflection is chosen with probability F (exact
/// unpolarised Fresnel at the (micro)normal; 1 under total internal reflection), so the
/// smooth weight is 1. Rough: microfacet normal m ~ D(m)|m.n| (Walter 2007 eqs. 35-36),
/// weight |i.m| G(i,o,m) / (|i.n| |m.n|) (eq. 41). Transmitted radiance is scaled by
/// (n_i / n_t)^2 (radiance, not importance, is carried). u0 picks R/T; u1, u2 pick m.
InterfaceSample sample_water_interface(const Vec3f& d, const Vec3f& n_out, float ior, float alpha, float u0,
                                       float u1, float u2);

/// GGX (Trowbridge-Reitz) normal distribution D(m) for cos_m = m.n (Walter 2007 eq. 33), 1/sr.
float ggx_d(float cos_m, float alpha);

/// Smith shadowing G1 for GGX of a direction with cos_v = v.n (Walter 2007 eq. 34);
/// the caller applies the chi+(v.m / v.n) sign test.
float ggx_g1(float cos_v, float alpha);

}  // namespace bubbles::render
