#pragma once
/// Cell-centred level set helpers: construction from a signed distance, volume by a
/// smeared Heaviside, gradients and |grad phi| diagnostics.
///
/// Convention everywhere in sim/levelset: phi (m) is sampled at cell centres
/// (GridDesc::cell_center), negative inside water (the "-" side), positive in air.
/// Axes with res[a] == 1 (a 2D slab) are inactive: no derivative is taken along them.
#include <cstdint>
#include "sim/core/parallel.h"
#include "sim/grid/mac_grid.h"

namespace bubbles {

/// Half width of the smeared Heaviside used for volumes, in cells: eps = 1.5 dx.
inline constexpr float kHeavisideHalfWidthCells = 1.5f;

/// Smeared Heaviside H_eps(phi) (Sussman, Smereka & Osher 1994, JCP 114:146):
/// 0 for phi < -eps, 1 for phi > eps, 1/2 (1 + phi/eps + sin(pi phi/eps)/pi) between.
/// phi and eps in the same unit (m).
float smeared_heaviside(float phi, float eps);

/// The derivative of H_eps: (1 + cos(pi phi/eps)) / (2 eps) for |phi| < eps, else 0
/// (1/m). Summed times dx^3 over cells it measures the interface area (m^2).
double smeared_delta(double phi, double eps);

/// Volume (m^3) of the region phi < 0: sum over cells of (1 - H_eps(phi)) dx^3 with
/// eps = 1.5 dx. For a slab (res.z == 1) divide by dx to get the area (m^2). Cells with
/// exclude != 0 (e.g. obstacle cells, whose phi is only an extension) count nothing.
double level_set_volume(const GridDesc& g, const Array3f& phi, const Array3u8* exclude = nullptr);

/// True when axis a carries derivatives (more than one cell along it).
inline bool axis_active(const Vec3i& res, int a) { return res[a] > 1; }

/// Resizes phi to g.res and sets phi(i,j,k) = sdf(cell centre), sdf: float(Vec3f world m).
template <class F>
void level_set_from_sdf(const GridDesc& g, Array3f& phi, F&& sdf) {
  phi.resize(g.res);
  parallel_for_3d(g.res, [&](int i, int j, int k) { phi(i, j, k) = float(sdf(g.cell_center(i, j, k))); });
}

/// Gradient of phi (1, i.e. m/m) at cell (i,j,k): central differences, one-sided at the
/// grid border, 0 along inactive axes.
Vec3f level_set_gradient(const GridDesc& g, const Array3f& phi, int i, int j, int k);

/// Gradient of phi at world point p (m): trilinear blend of the 8 surrounding cell
/// gradients (clamped to the grid). Used for particle attraction normals.
Vec3f sample_level_set_gradient(const GridDesc& g, const Array3f& phi, const Vec3f& p);

/// Eikonal error of phi over cells with |phi| < band_m whose whole central-difference
/// stencil also has |phi| < band_m: statistics of | |grad phi| - 1 |.
struct GradientError {
  double mean = 0;     ///< mean of | |grad phi| - 1 | over the counted cells
  double max = 0;      ///< max of the same
  double rms = 0;      ///< root mean square of the same
  int64_t cells = 0;   ///< cells counted
};
/// Computes GradientError for phi (m) within band_m (m) of the interface.
GradientError gradient_error(const GridDesc& g, const Array3f& phi, float band_m);

}  // namespace bubbles
