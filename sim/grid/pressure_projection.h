#pragma once
/// Free-surface pressure projection on the MAC grid: ghost-fluid Dirichlet p = 0 at the
/// level set (Gibou, Fedkiw, Cheng & Kang 2002; Enright, Nguyen, Gibou & Fedkiw 2003),
/// Neumann (no flux) at solid faces, solved by multigrid-preconditioned CG
/// (McAdams, Sifakis & Teran 2010; multigrid.h).
///
/// Two-phase model (every non-solid cell an unknown; Liu, Fedkiw & Kang 2000):
///   sum_f w_f (x_c - x_n) = -sum_f (+-) u*_f - sum_f w_f J_{c->n}                    (P3)
///   w_f = rho_water / rho_f with rho_f of eq. (TP1), J_{c->n} = the pressure jump met
///   going from c to n (scaled like x; 0 without surface tension), and the update
///   u_f -= w_f (x_n - x_c - J_{c->n}) along +axis. The matrix stays SPD with
///   coefficients varying by rho_water / rho_air (1000 for water/air), and the
///   multigrid preconditioner runs in its variable-coefficient mode.
///
/// Discrete system (cells c in water, faces f of c, neighbour n across f):
///   sum_f  w_f (x_c - x_n) = -sum_f (+-) u*_f                                  (P1)
///   w_f = 1 for a water neighbour, 1/theta for an air neighbour (x_n = 0 at the
///   interface, a distance theta*dx from c), 0 across a blocked face,
///   theta = phi_c / (phi_c - phi_n)   (linear interface location, Gibou et al. 2002)
/// with the scaled pressure x = p dt / (rho dx) (m/s); the right side is minus the net
/// outflow of c. The face update is u_f -= w_f (x_n - x_c) along +axis     (P2)
/// i.e. u -= dt/rho * grad p with the same theta on ghost-fluid faces. The matrix is
/// symmetric positive definite; the pressure is second-order accurate in the max norm,
/// its gradient first order at the interface (Gibou et al. 2002; Ng, Chen, Min & Gibou
/// 2009).
#include <array>
#include <cstdint>
#include <utility>
#include <vector>
#include "sim/core/array3.h"
#include "sim/grid/mac_grid.h"
#include "sim/grid/multigrid.h"

namespace bubbles {

/// Solver settings of one projection.
struct ProjectionSettings {
  float density = 1000;        ///< water density rho (kg/m^3)
  /// Two-phase model: air (phi >= 0) is solved too, with the density jump treated by the
  /// ghost-fluid method for the discontinuous coefficient (two_phase.h, eq. TP1).
  bool two_phase = false;
  float air_density = 1.2f;    ///< kg/m^3, two-phase only
  /// Surface tension sigma (N/m), 0 = off: pressure jump p_water - p_air = sigma kappa at
  /// phi = 0 (kappa from curvature.h), sharp through the ghost-fluid method (Kang, Fedkiw &
  /// Liu 2000): a jump condition in the two-phase model, the Dirichlet value in the free
  /// surface model.
  float surface_tension = 0.0f;
  float tolerance = 1e-5f;     ///< relative residual ||r||_inf / ||b||_inf to reach
  int max_iterations = 200;    ///< CG iterations before giving up (converged = false)
};

/// What one projection did.
struct ProjectionResult {
  int iterations = 0;     ///< CG iterations taken
  double residual = 0;    ///< relative residual reached, ||b - A x||_inf / ||b||_inf
  bool converged = false; ///< residual <= tolerance
};

/// Smallest ghost-fluid fraction theta: an interface closer than theta_min*dx to a cell
/// centre is moved to theta_min*dx. Hydrostatic states stay exact (the ghost-fluid stencil
/// is exact for linear pressure wherever the interface is); the moved interface perturbs
/// the Dirichlet data by at most theta_min*dx*|grad p|, 10-100x below the O(dx^2)
/// discretisation error at 16..128 cells, while 1/theta_min = 1000 keeps the diagonal
/// within float range and Gauss-Seidel handles the large entries exactly.
inline constexpr float kGhostFluidThetaMin = 1e-3f;

/// Ghost-fluid fraction theta in [kGhostFluidThetaMin, 1] between water cell value
/// phi_water < 0 and air value phi_air >= 0 (Gibou et al. 2002): the zero of the linear
/// interpolant of phi along the face normal, in cell widths from the water centre.
inline float ghost_fluid_theta(float phi_water, float phi_air) {
  const float t = phi_water / (phi_water - phi_air);
  return t < kGhostFluidThetaMin ? kGhostFluidThetaMin : (t > 1.0f ? 1.0f : t);
}

/// theta outside an open wall: the wall plane itself is the pressure-release surface
/// (p = 0 half a cell from the centre of the last water cell).
inline constexpr float kOpenWallTheta = 0.5f;

/// The projection: owns its scratch so repeated calls allocate nothing after the first.
class PressureProjection {
 public:
  /// Makes u divergence-free in water cells (phi<0, not solid): solves the pressure Poisson
  /// equation with ghost-fluid Dirichlet p=0 at the free surface, Neumann at blocked faces,
  /// and subtracts dt/rho grad p from the face velocities.
  ///  - g: grid; phi: level set (m, cell-centred, negative in water); dt (s) > 0;
  ///    u: face velocities (m/s), updated in place.
  ///  - Blocked faces (SolidBoundary::face_blocked) are set to 0. For a slab
  ///    (g.res.z == 1) the z walls are treated as closed whatever `solids` says.
  ///  - Outside an open wall is air with theta = kOpenWallTheta.
  ///  - A water region that touches no air and no open wall (a closed, full tank) has a
  ///    singular system: the mean of its right side is removed (the part of the inflow
  ///    that no pressure can cancel) and its pressure gauge is 0 at its first cell.
  ///  - Faces that neither touch water nor are blocked are left unchanged.
  ProjectionResult project(const GridDesc& g, const SolidBoundary& solids, const Array3f& phi,
                           float dt, MacVelocity& u, const ProjectionSettings& s);
  /// Pressure (Pa) of the last projection, cell-centred; 0 in air and solid cells.
  const Array3f& pressure() const { return pressure_; }
  /// Per axis, face-sized: 1 on faces the last projection set (touching water, not
  /// blocked); other faces need extrapolation (blocked ones were set to 0).
  const std::array<Array3u8, 3>& face_valid() const { return face_valid_; }
  /// Bytes the last project() moved under the traffic model of docs/performance.md
  /// (each array a kernel touches counted once per pass, stencil reuse assumed cached).
  double last_bytes_moved() const { return bytes_; }
  /// Levels of the multigrid hierarchy used by the last projection.
  int multigrid_levels() const { return mg_.level_count(); }
  /// Multigrid settings for later projections (default: 2 sweeps, coarsest <= 4 cells).
  void set_multigrid_settings(const MultigridSettings& m) { mg_settings_ = m; }

 private:
  void classify(const GridDesc& g, const SolidBoundary& solids, const Array3f& phi, bool slab);
  void zero_blocked_faces(const GridDesc& g, MacVelocity& u);
  void assemble(const GridDesc& g, const Array3f& phi, MacVelocity& u);
  void assemble_two_phase(const GridDesc& g, const Array3f& phi, MacVelocity& u);
  /// Scaled pressure jump J met going from cell value phi0 to phi1 (kappa0, kappa1 their
  /// curvatures): the two-phase jump of eq. (P3), 0 between cells of one phase.
  double jump(float phi0, float phi1, float kappa0, float kappa1) const;
  /// Scaled free-surface Dirichlet value sigma kappa at the interface between water cell
  /// value phi_w (curvature kappa_w) and air cell phi_a (kappa_a).
  double surface_value(float phi_w, float phi_a, float kappa_w, float kappa_a) const;
  void pin_enclosed_regions();
  double pinned_residual() const;
  void update_velocity(const GridDesc& g, const Array3f& phi, MacVelocity& u);
  void update_velocity_two_phase(const GridDesc& g, const Array3f& phi, MacVelocity& u);

  bool two_phase_ = false;
  float rho_water_ = 1000, rho_air_ = 1.2f;
  double sigma_scale_ = 0;          ///< sigma dt / (rho_water dx): kappa (1/m) -> scaled jump
  Array3f kappa_;                   ///< curvature (1/m) when surface tension is on
  std::vector<float> excess_;       ///< two-phase: diagonal beyond sum of coefficients (open walls)

  PaddedLayout layout_;
  std::vector<uint8_t> kind_;       ///< CellKind per padded cell (pressure_projection.cpp)
  std::vector<double> x_, r_, p_, q_;  ///< CG vectors (padded, scaled pressure in m/s)
  std::vector<double> rows_;        ///< per-row partials of the deterministic reductions
  std::vector<int64_t> queue_;      ///< flood-fill scratch
  std::vector<uint8_t> reached_;
  std::vector<std::pair<size_t, size_t>> enclosed_;  ///< [first, end) in queue_ of each pinned region
  MultigridPreconditioner mg_;
  MultigridSettings mg_settings_;
  Array3f pressure_;
  std::array<Array3u8, 3> face_valid_;
  double bytes_ = 0;
};

}  // namespace bubbles
