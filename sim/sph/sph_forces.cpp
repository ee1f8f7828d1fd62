#include "sim/sph/sph_forces.h"

#include <algorithm>
#include <cmath>
#include "sim/core/error.h"
#include "sim/core/parallel.h"

namespace bubbles {

float sph_interaction_radius(const BubbleParticles& p, const SphForceParams& prm) {
  if (p.empty()) return 0.0f;
  const float r_max = float(parallel_max(int64_t(p.size()), [&](int64_t n) { return p.radius[size_t(n)]; }));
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
    if (mode == ForceWrite::kOverwrite) {
      p.fx[i] = float(ax);
      p.fy[i] = float(ay);
      p.fz[i] = float(az);
    } else {
      p.fx[i] = float(double(p.fx[i]) + ax);
      p.fy[i] = float(double(p.fy[i]) + ay);
      p.fz[i] = float(double(p.fz[i]) + az);
    }
  });
}

void compute_sph_forces(BubbleParticles& p, const NeighborGrid& grid, std::span<const Vec3f> omega,
                        const SphForceParams& prm, ForceWrite mode) {
  compute_sph_density(p, grid, prm);
  compute_sph_pair_forces(p, grid, omega, prm, mode);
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
