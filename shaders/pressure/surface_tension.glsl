// Surface-tension terms of the pressure kernels (PressureProjection::surface_value and
// ::jump in sim/grid/pressure_projection.cpp; Kang, Fedkiw & Liu 2000): the scaled jump
// sigma_scale * kappa at the interface, kappa interpolated linearly between the two cell
// centres. Needs GL_ARB_gpu_shader_fp64 and common/pressure.glsl before it.
#ifndef BUBBLES_SURFACE_TENSION_GLSL
#define BUBBLES_SURFACE_TENSION_GLSL

/// sigma dt / (rho_water dx) of a GpuProjectionSetup (0 = surface tension off).
double sigma_scale_of(GpuProjectionSetup s) { return packDouble2x32(uvec2(s.sigma_lo, s.sigma_hi)); }

/// surface_value: scaled free-surface Dirichlet value sigma kappa (m/s) at the ghost-fluid
/// interface between water cell phi_w (curvature kappa_w, 1/m) and air cell phi_a (kappa_a).
double surface_value(double sigma, float phi_w, float phi_a, float kappa_w, float kappa_a) {
  const float t = ghost_fluid_theta(phi_w, phi_a);
  precise double dk = double(kappa_a) - double(kappa_w);
  precise double tk = double(t) * dk;
  precise double k = double(kappa_w) + tk;
  precise double v = sigma * k;
  return v;
}

/// jump: scaled pressure jump J met going from cell value phi0 to phi1 (two-phase, eq. P3):
/// -sigma kappa from water to air, +sigma kappa from air to water, 0 within one phase.
double pressure_jump(double sigma, float phi0, float phi1, float kappa0, float kappa1) {
  if (sigma == 0.0 || (phi0 < 0.0) == (phi1 < 0.0)) return 0.0;
  precise float t = phi0 / (phi0 - phi1);
  precise double dk = double(kappa1) - double(kappa0);
  precise double tk = double(t) * dk;
  precise double k = double(kappa0) + tk;
  precise double sg = (phi0 < 0.0 ? -1.0 : 1.0) * sigma;
  precise double v = sg * k;
  return v;
}
#endif
