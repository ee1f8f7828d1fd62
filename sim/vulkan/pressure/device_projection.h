#pragma once
/// The free-surface pressure projection on the device: a mirror of
/// PressureProjection::project (sim/grid/pressure_projection.h), surface tension included;
/// two_phase is handed to DeviceTwoPhaseProjection (device_two_phase.h). The free-surface
/// path: ghost-fluid Dirichlet p = 0 (sigma kappa with surface tension, Kang, Fedkiw & Liu
/// 2000) at the level set (eq. P1, Gibou et al. 2002), Neumann at blocked faces,
/// multigrid-preconditioned CG in double (DeviceMultigrid, DeviceCg), the velocity update
/// of eq. (P2), face_valid and the pressure in Pa. Same cell kinds, diagonal, right side,
/// curvature, enclosed-region pinning, CG recurrences and stopping rule
/// ||r||_inf <= tolerance ||b||_inf.
#include <array>
#include <memory>
#include <utility>
#include <vector>

#include "sim/grid/mac_grid.h"
#include "sim/grid/pressure_projection.h"
#include "sim/vulkan/device_grid.h"
#include "sim/vulkan/pressure/device_cg.h"
#include "sim/vulkan/pressure/device_multigrid.h"
#include "sim/vulkan/pressure/device_surface_tension.h"
#include "sim/vulkan/pressure/device_two_phase.h"
#include "sim/vulkan/vulkan_context.h"

namespace bubbles::gpu {

class DeviceProjection {
 public:
  /// Buffers for grid g (fixed resolution; project() checks it).
  DeviceProjection(Context& ctx, const GridDesc& g);

  /// Mirrors PressureProjection::project (free surface): makes vel divergence-free in
  /// water cells (phi < 0, not solid), zeroes blocked faces, subtracts dt/rho grad p.
  ///  - solids: walls and obstacle mask; phi: level set (m, cell array); dt (s) > 0;
  ///    vel: face velocities (m/s), updated in place.
  ///  - ps.two_phase: delegates to DeviceTwoPhaseProjection (device_two_phase.h, its own
  ///    hierarchy and read-backs; writes this object's pressure(), face_valid() and
  ///    scaled_pressure(); multigrid() and apply_matrix() stay the free-surface ones).
  ///  - ps.surface_tension > 0 (N/m): the curvature of phi is computed on the device first
  ///    (curvature(); as level_set_curvature) and the jump sigma kappa enters the right
  ///    side and the face update as on the CPU (both models); <= 0 is off, as on the CPU.
  ///  - Throws NumericalError for a non-finite divergence or CG value, InvariantError
  ///    when the coarsest factor meets a non-positive pivot.
  /// Submits `s` (what was recorded before runs first). Read-backs of one call:
  ///  - setup: one uint32 pair {changed, unreached} per batch of three flood-fill line
  ///    sweeps (one batch when every water cell reaches air along x, y, z lines), then
  ///    the 8-double status block (||b||_inf and the coarsest-factor pivot flag);
  ///  - per CG iteration: exactly one read-back, the 8-double status block (BUBBLES_CG_*
  ///    of shaders/layout/pressure.h; the host uses <p,Ap>, <z,r> and ||r||_inf);
  ///  - only when a water region touches no air (a closed full tank): kind and r are
  ///    downloaded once to pin it on the host (the CPU's serial flood fill), r and the
  ///    seed's kind, type and diag uploaded back.
  /// The velocity update, face_valid and pressure are recorded on `s` after the last
  /// read-back and NOT submitted: submit `s` before reading vel, pressure() or face_valid().
  ProjectionResult project(Stream& s, const DeviceSolids& solids, const DeviceField& phi, float dt, DeviceMac& vel,
                           const ProjectionSettings& ps);
  /// Pressure (Pa) of the last projection, cell-centred; 0 in air and solid cells.
  const DeviceField& pressure() const { return pressure_; }
  /// Per axis, face-sized uint32: 1 on faces the last projection set (touching water,
  /// not blocked), 0 elsewhere.
  const std::array<DeviceMask, 3>& face_valid() const { return face_valid_; }
  /// Multigrid settings for later projections (default as PressureProjection's).
  void set_multigrid_settings(const MultigridSettings& m) { mg_settings_ = m; }
  /// The preconditioner (tests and bench).
  DeviceMultigrid& multigrid() { return mg_; }
  /// Scaled pressure x = p dt / (rho dx) of the last projection (m/s, padded doubles).
  const Buffer& scaled_pressure() const { return x_; }
  /// Records q = A p (padded doubles) with the last projection's fine diagonal: the CG
  /// matrix product of eq. (P1), 0 outside water (tests and bench).
  void apply_matrix(Stream& s, const Buffer& p, Buffer& q);
  /// <z, r> of the CG with the current buffers (z: the fine level's V-cycle output, r:
  /// the CG residual), recorded, submitted and read back (bench).
  double dot_zr_now(Stream& s);
  /// Levels of the hierarchy of the last projection.
  int multigrid_levels() const { return mg_.level_count(); }
  /// Curvature (1/m, cell-centred) of the last projection with surface tension (tests).
  const DeviceField& curvature() const { return kappa_; }

 private:
  GpuCgOp cg_op(int mode) const;
  std::array<uint32_t, 3> interior_groups() const;

  Context& ctx_;
  GridDesc g_;
  PaddedLayout layout_;
  DeviceMultigrid mg_;
  MultigridSettings mg_settings_;
  DeviceCg cg_;
  DeviceCurvature curvature_;
  Kernel classify_, zero_blocked_, assemble_, reach_, sweep_, apply_, velocity_, to_pa_;
  Buffer kind_, reached_, flags_, x_;
  DeviceField pressure_, kappa_;
  std::array<DeviceMask, 3> face_valid_;
  int regions_ = 0;  ///< enclosed (pinned) regions of the current projection
  std::unique_ptr<DeviceTwoPhaseProjection> two_phase_;  ///< created on the first two-phase call
};

}  // namespace bubbles::gpu
