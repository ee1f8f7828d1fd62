#pragma once
/// Material properties of the two phases across the level set, shared by the pressure
/// projection and the viscosity solve so both see the same density on every face.
///
/// Convention: phi < 0 is the liquid (water), phi >= 0 the gas (air).
/// Ghost-fluid treatment of the density jump (Liu, Fedkiw & Kang 2000, JCP 160:151;
/// Kang, Fedkiw & Liu 2000, J. Sci. Comput. 15:323): on the segment between two cell
/// centres the interface sits where the linear interpolant of phi vanishes; the face's
/// effective density is the length-weighted mean of the two phases on that segment,
///   rho_f = theta rho_l + (1 - theta) rho_g,   theta = liquid fraction of the segment  (TP1)
/// which makes the discrete pressure of a fluid at rest exactly piecewise hydrostatic
/// (p drops by rho_l g theta dx + rho_g g (1 - theta) dx across the face).
#include <array>
#include "sim/core/parallel.h"
#include "sim/grid/mac_grid.h"

namespace bubbles {

/// Densities (kg/m^3) and dynamic viscosities (Pa s) of liquid (phi < 0) and gas.
struct PhaseProperties {
  float liquid_density = 1000.0f;
  float gas_density = 1.2f;
  float liquid_viscosity = 0.0f;
  float gas_viscosity = 0.0f;
};

/// Fraction in [0, 1] of the segment between two cell centres with level set values
/// phi0, phi1 that lies in the liquid (phi < 0), from the linear interpolant.
inline float liquid_fraction(float phi0, float phi1) {
  const bool l0 = phi0 < 0.0f, l1 = phi1 < 0.0f;
  if (l0 && l1) return 1.0f;
  if (!l0 && !l1) return 0.0f;
  const float t = phi0 / (phi0 - phi1);  // zero crossing, in segment lengths from phi0
  return l0 ? t : 1.0f - t;
}

/// Eq. (TP1): effective density (kg/m^3) of the face between cells with phi0 and phi1.
inline float face_density(float phi0, float phi1, const PhaseProperties& m) {
  const float th = liquid_fraction(phi0, phi1);
  return th * m.liquid_density + (1.0f - th) * m.gas_density;
}

/// The cell values (p0 below, p1 above along a) on either side of face (i,j,k) of axis a;
/// a boundary face (index 0 or res along a) has its one cell on both sides.
inline void face_cell_values(const GridDesc& g, const Array3f& phi, int a, int i, int j, int k, float& p0,
                             float& p1) {
  const Vec3i o = axis_offset(a);
  const int n = a == 0 ? i : (a == 1 ? j : k);
  const int lo = n == 0 ? 0 : -1, hi = n == g.res[a] ? -1 : 0;  // clamp to the grid
  p0 = phi(i + lo * o.x, j + lo * o.y, k + lo * o.z);
  p1 = phi(i + hi * o.x, j + hi * o.y, k + hi * o.z);
}

/// Face densities (kg/m^3) for every face of the grid: eq. (TP1) between the two cells;
/// a boundary face takes the density of its one cell.
inline void compute_face_densities(const GridDesc& g, const Array3f& phi, const PhaseProperties& m,
                                   MacVelocity& rho) {
  rho.resize(g);
  for (int a = 0; a < 3; ++a)
    parallel_for_3d(g.face_res(a), [&](int i, int j, int k) {
      float p0, p1;
      face_cell_values(g, phi, a, i, j, k, p0, p1);
      rho[a](i, j, k) = face_density(p0, p1, m);
    });
}

/// Marks the faces that belong to the liquid: 1 where the mean of the two cells' phi is
/// negative (boundary faces: their one cell), 0 in the gas.
inline void mark_liquid_faces(const GridDesc& g, const Array3f& phi, std::array<Array3u8, 3>& liquid) {
  for (int a = 0; a < 3; ++a) {
    liquid[size_t(a)].resize(g.face_res(a), 0);
    parallel_for_3d(g.face_res(a), [&](int i, int j, int k) {
      float p0, p1;
      face_cell_values(g, phi, a, i, j, k, p0, p1);
      liquid[size_t(a)](i, j, k) = p0 + p1 < 0.0f ? 1 : 0;
    });
  }
}

}  // namespace bubbles
