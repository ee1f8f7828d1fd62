#pragma once
/// The implicit variable viscosity solve on the device: a mirror of ViscositySolver
/// (sim/grid/viscosity.h, eqs. V1/V2: backward Euler in stress form, matrix-free operator,
/// Jacobi-preconditioned CG with the iterate in double, convergence confirmed on the true
/// residual, the same restart and stagnation rule), plus the inputs the simulation forms
/// for it: cell viscosity from phi (cell_viscosity) and face densities (TP1,
/// compute_face_densities). Shaders: shaders/grid/grid_visc_*.comp, layout:
/// shaders/layout/viscosity.h. Needs 64-bit floats in shaders (checked at construction).
///
/// Work vectors are the three face arrays stacked (x, y, z faces one after another);
/// reductions are two-pass with a fixed tree in double, so results reproduce run to run.
/// They differ from the CPU's row-partial sums only by rounding (a few ulp of double);
/// the operator repeats the CPU's arithmetic term for term (its interior fast path and
/// its general path), so on an IEEE device the results match the CPU's to a float ulp
/// (bit for bit on lavapipe in tests/vulkan/grid/device_viscosity_test.cpp, which asserts
/// 1 ulp for the operator and 16 ulp of ||u*|| for solves).
#include <array>
#include <cstdint>

#include "sim/grid/mac_grid.h"
#include "sim/grid/two_phase.h"
#include "sim/grid/viscosity.h"
#include "sim/vulkan/device_grid.h"
#include "sim/vulkan/vulkan_context.h"

namespace bubbles::gpu {

class DeviceViscositySolver {
 public:
  /// Pipelines and scratch for grid g (fixed resolution; every call checks it). Throws
  /// VulkanError (VK_ERROR_FEATURE_NOT_PRESENT) when the device lacks shaderFloat64.
  DeviceViscositySolver(Context& ctx, const GridDesc& g);

  /// Mirrors cell_viscosity: mu (Pa s, cells) = mu_gas + (mu_liquid - mu_gas)
  /// (1 - H_eps(phi)), eps = 1.5 dx; phi (m, cells). Recorded on s, not submitted.
  void cell_viscosity(Stream& s, const DeviceField& phi, float mu_liquid, float mu_gas, DeviceField& mu);
  /// Mirrors compute_face_densities: rho (kg/m^3, every face) by eq. (TP1) from phi (m,
  /// cells) and m's densities. Recorded on s, not submitted.
  void face_densities(Stream& s, const DeviceField& phi, const PhaseProperties& m, DeviceMac& rho);

  /// Mirrors ViscositySolver::solve: replaces u (m/s, faces; u* in, u out) by the solution
  /// of (V1) with cell viscosity mu (Pa s, cells, >= 0), face densities rho (kg/m^3, > 0 on
  /// unknown faces) and dt (s) > 0; blocked faces of u end 0. Submits s (what was recorded
  /// before runs first). Read-backs: one status block of BUBBLES_VISC_SLOTS doubles after
  /// set-up, one per CG iteration, one per true-residual check. The write-back into u is
  /// recorded after the last read-back and NOT submitted: submit s before reading u.
  /// Throws NumericalError for a non-finite right side, residual or <p, Ap> (found before
  /// u is changed).
  ViscosityResult solve(Stream& s, const DeviceSolids& solids, const DeviceField& mu, const DeviceMac& rho, float dt,
                        DeviceMac& u, const ViscositySettings& settings = {});
  /// Mirrors ViscositySolver::apply: out = (rho/dt) u + de/du (eq. V2) with blocked faces of
  /// u counted as 0 and blocked faces of out 0. Recorded on s, not submitted.
  void apply(Stream& s, const DeviceSolids& solids, const DeviceField& mu, const DeviceMac& rho, float dt,
             const DeviceMac& u, DeviceMac& out);

  /// Faces of the stacked face vector (x, y, z faces).
  uint32_t face_count() const { return total_; }

 private:
  GpuViscosity push(uint32_t total, float dt) const;
  void prepare(Stream& s, const DeviceSolids& solids, const DeviceField& mu, const DeviceMac& rho, float dt);
  void stack(Stream& s, const DeviceMac& v, Buffer& dst);
  void unstack(Stream& s, const Buffer& src, DeviceMac& v);
  void reduce(Stream& s, uint32_t flags, uint32_t slot);

  GridDesc g_;
  std::array<uint32_t, 3> off_{};   ///< first face of each axis in the stacked vector
  std::array<uint32_t, 3> eoff_{};  ///< first edge of each pair (xy, xz, yz) in the stacked edges
  uint32_t total_ = 0, edges_ = 0, groups_ = 0;
  Kernel cell_mu_, face_density_, edge_mu_k_, diag_, init_, apply_d_, apply_f_, residual_, update_, direction_,
      write_back_, final_;
  Buffer ust_, rho_st_, mask_, inv_diag_, edge_mu_, x_, r_, p_, ap_, partial_, status_;
};

}  // namespace bubbles::gpu
