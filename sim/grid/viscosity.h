#pragma once
/// Implicit variable viscosity on the MAC grid (backward Euler), in the stress form
/// that stays correct where the viscosity jumps across the interface:
///   rho_f (u - u*) / dt = [div (2 mu D(u))]_f,   D = (grad u + grad u^T) / 2        (V1)
/// discretised as the gradient of the discrete dissipation (Batty & Bridson 2008,
/// "Accurate viscous free surfaces..."; Goktekin, Bargteil & O'Brien 2004):
///   e(u) = sum_cells mu_c sum_a D_aa^2 + sum_edges 2 mu_e D_ab^2                     (V2)
///   D_aa at cell centres = (u_a(i+1) - u_a(i)) / dx,
///   D_ab at the edge shared by faces of axes a and b = (du_a/db + du_b/da) / 2,
/// so the system (rho_f/dt) u + de/du = (rho_f/dt) u* is symmetric positive definite
/// and is solved by conjugate gradients with a Jacobi preconditioner (exact diagonal).
/// Matrix-free: strains are formed on the fly in double; the CG iterate is kept in double
/// so the true residual has no float floor (a float iterate stalls near
/// 1e-7 (1 + 12 nu dt / dx^2) relative); convergence is confirmed on the true residual,
/// and a solve whose restarts stop reducing it returns converged = false.
///
/// Boundaries: blocked faces (closed/no-slip walls, next to obstacles) keep velocity 0
/// and are not unknowns. Closed and Open walls are free slip (zero shear stress): edges
/// lying on them carry no stress; on a Closed wall this is the same as mirroring the
/// tangential ghost (u_ghost = +u_inside), and on an Open wall it is the symmetric
/// (variational) form of zero shear, which the mirrored ghost is not. On a NoSlip wall the
/// tangential ghost is -u_inside (zero velocity on the wall) and an edge on the wall
/// counts with weight 1/2 in (V2) (half of it lies outside), so the wall adds
/// 2 mu_e / dx^2 to the diagonal of the tangential face, as the flux form gives.
/// Velocities inside obstacles are 0 (no-slip obstacles). An axis with one cell (a slab,
/// res.z == 1) has no unknown faces and no shear along it.
#include <array>
#include <cstdint>
#include <vector>
#include "sim/core/array3.h"
#include "sim/grid/mac_grid.h"

namespace bubbles {

/// Solver settings of one viscosity solve.
struct ViscositySettings {
  float tolerance = 1e-6f;    ///< relative residual ||r||_inf / ||b||_inf to reach
  int max_iterations = 1000;  ///< CG iterations before giving up (converged = false)
};

/// What one viscosity solve did.
struct ViscosityResult {
  int iterations = 0;
  double residual = 0;      ///< relative residual reached
  bool converged = false;
};

/// The viscosity solve: owns its scratch so repeated calls allocate nothing after the
/// first at the same resolution.
class ViscositySolver {
 public:
  /// Replaces u (m/s, face velocities, input u* and output u) by the solution of (V1).
  ///  - mu: cell-centred dynamic viscosity (Pa s), size g.res, >= 0. Edge viscosities are
  ///    the mean of the in-domain cells around the edge (2 to 4 of them).
  ///  - rho: face densities (kg/m^3, > 0 on every unblocked face), e.g. from
  ///    compute_face_densities (two_phase.h).
  ///  - dt (s) > 0.
  /// Faces where every stress term vanishes (mu = 0 around them) come out unchanged.
  /// Blocked faces of u are set to 0. Throws NumericalError when u, mu or rho holds a
  /// NaN or Inf that reaches the system (found before u is changed on unknown faces).
  ViscosityResult solve(const GridDesc& g, const SolidBoundary& solids, const Array3f& mu, const MacVelocity& rho,
                        float dt, MacVelocity& u, const ViscositySettings& s = {});
  /// Applies the operator out = (rho/dt) u + de/du (eq. V2) to u; exposed for tests of
  /// symmetry and positivity. Blocked faces of out are 0.
  void apply(const GridDesc& g, const SolidBoundary& solids, const Array3f& mu, const MacVelocity& rho, float dt,
             const MacVelocity& u, MacVelocity& out);

 private:
  template <class T>
  using Faces = std::array<Array3<T>, 3>;  ///< face vector, one array per axis

  void prepare(const GridDesc& g, const SolidBoundary& solids, const Array3f& mu, const MacVelocity& rho, float dt);
  template <class T>
  double edge_strain(int a, int b, Vec3i e, const Faces<T>& x) const;
  template <class T>
  void apply_masked(const Array3f& mu, const MacVelocity& rho, const Faces<T>& x, MacVelocity& out, int dot_slot);
  template <class F>
  void for_face_rows(F&& f) const;
  double sum_partials(int slot) const;
  double max_partials(int slot) const;

  Vec3i res_{};
  double dx_ = 1, inv_dt_ = 1;
  std::array<bool, 3> active_{};             ///< axes with more than one cell
  std::array<Vec3i, 3> face_res_{};
  std::array<int, 3> row_count_{};           ///< x-rows of each face array
  int64_t face_rows_ = 0;                    ///< x-rows of all three face arrays
  double wall_weight_[3][2] = {};            ///< edge weight on a wall: 1/2 no-slip, 0 free slip
  double ghost_sign_[3][2] = {};             ///< tangential ghost = sign * inside value
  std::array<Array3u8, 3> mask_;             ///< 1 on unknown faces
  std::array<Array3f, 3> inv_diag_;          ///< 1 / Jacobi diagonal, 0 off the unknowns
  std::array<Array3f, 3> edge_mu_;           ///< w_e mu_e on the xy, xz, yz edges
  Faces<double> x_;                          ///< CG iterate: double, so the true residual has no float floor
  MacVelocity r_, p_, ap_;                   ///< CG residual, direction, A p (float; reductions in double)
  std::vector<double> partial_;              ///< two row partials per face row
};

/// Cell viscosity (Pa s) across the interface: mu_g + (mu_l - mu_g) (1 - H_eps(phi)),
/// smeared Heaviside of level_set.h with eps = 1.5 dx (Sussman, Smereka & Osher 1994).
/// The liquid is phi < 0.
void cell_viscosity(const GridDesc& g, const Array3f& phi, float mu_liquid, float mu_gas, Array3f& mu);

}  // namespace bubbles
