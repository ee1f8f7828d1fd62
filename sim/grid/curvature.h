#pragma once
/// Mean curvature of a level set, for the surface-tension pressure jump [p] = sigma kappa
/// (Kang, Fedkiw & Liu 2000, J. Sci. Comput. 15:323, eq. 9).
#include "sim/core/array3.h"
#include "sim/grid/mac_grid.h"

namespace bubbles {

/// kappa = div(grad phi / |grad phi|) (1/m) at every cell centre, by second-order central
/// differences (index-clamped at the grid border; inactive axes of a slab contribute
/// nothing):
///   kappa = (phi_x^2 (phi_yy + phi_zz) + phi_y^2 (phi_xx + phi_zz) + phi_z^2 (phi_xx + phi_yy)
///            - 2 phi_x phi_y phi_xy - 2 phi_x phi_z phi_xz - 2 phi_y phi_z phi_yz) / |grad phi|^3
/// Positive where the phi < 0 region is convex (a water drop: kappa = 2/R in 3D, 1/R in a
/// slab); clamped to +-(d-1)/dx, the largest curvature d active axes can resolve.
void level_set_curvature(const GridDesc& g, const Array3f& phi, Array3f& kappa);

}  // namespace bubbles
