// GLSL twins of the SPH pair kernels of sim/sph/sph_forces.h and sim/sph/kernels.h
// (Hong et al. 2008 eqs. (4), (7), (8); Müller et al. 2003 eqs. (20)-(21)), written with
// the CPU's operation order and `precise` so that no multiply-add is fused. The constants
// 45/pi and 3/(4 pi) come rounded from the host (GpuSphPair::c_spiky, c_coh).
#ifndef BUBBLES_SPH_PAIR_KERNELS_GLSL
#define BUBBLES_SPH_PAIR_KERNELS_GLSL

/// spiky_grad_norm: |grad W_spiky| (1/m^4) at distance r (m), support h (m); c = 45/pi.
float sph_spiky_grad_norm(float r, float h, float c) {
  precise float t = 1.0 - r / h;
  if (!(t > 0.0) || !(r > 0.0)) return 0.0;
  precise float v = c / (h * h * h * h) * t * t;
  return v;
}

/// pressure_pair_scalar, eq. (4): signed size (N) of the pressure pair force along u (i -> j).
float sph_pressure_pair_scalar(float r, float h_i, float h_j, float V_i, float V_j, float P_i, float P_j, float c) {
  precise float g = sph_spiky_grad_norm(r, h_i, c) + sph_spiky_grad_norm(r, h_j, c);
  precise float v = -0.5 * ((V_i * V_j) * (P_i + P_j)) * g;
  return v;
}

/// cohesion_pair_scalar, eq. (8): k W_const(r, r_i + r_j) (rho_i + rho_j)/2 (N); c = 3/(4 pi).
float sph_cohesion_pair_scalar(float r2, float r_i, float r_j, float rho_i, float rho_j, float k, float c) {
  precise float hc = r_i + r_j;
  precise float hc2 = hc * hc;
  if (!(r2 < hc2)) return 0.0;
  precise float w = c / (hc * hc * hc);
  precise float v = k * w * (0.5 * (rho_i + rho_j));
  return v;
}

/// vorticity_pair_force_u, eq. (7): eps (N x omega_hat) rho_i (N) for the unit vector u
/// (i -> j), omega at the pair's mass centre (mass-weighted mean), normalised.
vec3 sph_vorticity_pair_force_u(vec3 u, float m_i, float m_j, vec3 om_i, vec3 om_j, float rho_i, float eps,
                                float omega_min) {
  precise float msum = m_i + m_j;
  precise vec3 om;
  if (msum > 0.0) om = (om_i * m_i + om_j * m_j) / msum;
  else om = (om_i + om_j) * 0.5;
  precise float len = sqrt(om.x * om.x + om.y * om.y + om.z * om.z);
  if (!(len > omega_min)) return vec3(0.0);
  precise float s = eps * rho_i / len;
  precise vec3 c = vec3(u.y * om.z - u.z * om.y, u.z * om.x - u.x * om.z, u.x * om.y - u.y * om.x);
  precise vec3 f = c * s;
  return f;
}

#endif
