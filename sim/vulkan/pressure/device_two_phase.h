#pragma once
/// The two-phase pressure projection on the device: a mirror of PressureProjection::project
/// with ProjectionSettings::two_phase (sim/grid/pressure_projection.h, eqs. P3, TP1),
/// surface tension included: every non-solid cell an unknown, face coefficients
/// w_f = rho_water / rho_f from phi, the variable-coefficient multigrid (coarse face
/// coefficients as 1/4 of the mean of the open fine faces, their diagonals, red-black
/// Gauss-Seidel with per-face weights, the coarsest Cholesky with per-face off-diagonals)
/// preconditioning CG in double (DeviceCg; difference-form matrix product), the jumps J of
/// sigma kappa on faces that cross phi = 0, and u_f -= w_f (x_n - x_c - J).
/// Used by DeviceProjection::project when ps.two_phase; not meant to be called directly.
#include <array>
#include <vector>

#include "sim/grid/mac_grid.h"
#include "sim/grid/pressure_projection.h"
#include "sim/vulkan/device_grid.h"
#include "sim/vulkan/pressure/device_cg.h"
#include "sim/vulkan/pressure/device_multigrid.h"
#include "sim/vulkan/vulkan_context.h"

namespace bubbles::gpu {

class DeviceTwoPhaseProjection {
 public:
  /// Buffers for grid g (fixed resolution).
  DeviceTwoPhaseProjection(Context& ctx, const GridDesc& g);

  /// Mirrors PressureProjection::project with ps.two_phase (phi < 0 water, >= 0 air; dt in
  /// s; vel in m/s, updated in place). kappa: curvature of phi (1/m, cell array), read only
  /// when ps.surface_tension > 0 (DeviceProjection records it before the call). Writes the
  /// scaled pressure into x (padded doubles), the pressure (Pa) into `pressure` and the
  /// set faces into `valid` (DeviceProjection's buffers).
  /// Submits `s`. Read-backs: setup downloads kind and b once (the enclosed-region flood
  /// fill of the CPU, on the host: a closed tank is one region pinned at its first cell;
  /// r, the seed's kind, type and diag are uploaded back), then the 8-double status block
  /// (||b||_inf, coarsest pivot flag) and one status block per CG iteration. The velocity
  /// update and the pressure are recorded and NOT submitted.
  ProjectionResult project(Stream& s, const DeviceSolids& solids, const DeviceField& phi, const DeviceField& kappa,
                           float dt, DeviceMac& vel,
                           const ProjectionSettings& ps, const MultigridSettings& mgs, Buffer& x, DeviceField& pressure,
                           std::array<DeviceMask, 3>& valid);

  /// The hierarchy (types, diagonals, x/b) and the face coefficients of level l, axis a
  /// (padded floats; coef[a][c] couples c - stride_a and c), for tests.
  DeviceMultigrid& multigrid() { return mg_; }
  const Buffer& coef(int l, int a) const { return coef_[size_t(l)][size_t(a)]; }
  /// Records the variable-coefficient V-cycle stages on level l (tests): colour pass
  /// (0 red, 1 black, 2 first red from zero) and res = b - A x.
  void smooth(Stream& s, int l, int colour);
  void residual(Stream& s, int l);
  /// Records z = M^{-1} b on level 0 (one variable-coefficient V-cycle from zero).
  void apply(Stream& s);

 private:
  GpuTwoPhaseOp level_op(int l) const;
  void build(Stream& s);
  void solve_coarsest(Stream& s);

  Context& ctx_;
  GridDesc g_;
  PaddedLayout layout_;
  DeviceMultigrid mg_;
  std::vector<std::array<Buffer, 3>> coef_;  ///< per level, per axis
  DeviceCg cg_;
  Kernel classify_, zero_blocked_, coef_k_, assemble_, coarse_coef_, coarse_diag_, factor_, solve_, smooth_, residual_,
      apply_, velocity_, to_pa_;
  Buffer kind_, excess_, cells_, chol_, inv_, count_;
  uint32_t capacity_ = 0;
  int regions_ = 0;
};

}  // namespace bubbles::gpu
