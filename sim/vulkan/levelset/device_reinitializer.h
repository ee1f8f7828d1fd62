#pragma once
/// Level set reinitialisation on the device, mirroring bubbles::reinitialize
/// (sim/levelset/reinitialize.h): frozen interface layer, first-order Godunov fast
/// sweeping (at most 4 rounds of the 2^D orderings, a sign's round running only after one
/// that changed something), one round of second-order sweeps within min(band, 4 dx), band
/// clamp. Each Gauss-Seidel sweep runs hyperplane by hyperplane (Detrixhe, Gibou & Min
/// 2013, "A parallel fast sweeping method for the Eikonal equation", JCP 237:46-55): cells
/// with i'+j'+k' = P depend only on planes P-1 (and P-2 for the second-order stencil),
/// so one dispatch per plane reproduces the sequential sweep's result exactly.
#include "sim/grid/mac_grid.h"
#include "sim/vulkan/device_grid.h"
#include "sim/vulkan/vulkan_context.h"

namespace bubbles::gpu {

/// How the sweeps are dispatched; both give the same result, bit for bit. Measured on
/// lavapipe (2 busy cores) at 32^3: 0.97 s per plane vs 0.94 s one workgroup; at 64^3
/// 4.8 s vs 5.4 s; no GPU timing yet, so PerPlane (which scales) is the default.
enum class SweepDispatch {
  PerPlane,        ///< one dispatch per hyperplane and sweep (any grid size)
  OneWorkgroup,    ///< one dispatch per sweep: a single workgroup loops the planes with
                   ///< barriers (for small grids: few dispatches, one compute unit)
};

/// reinitialize() on the device for one grid size (kernels levelset_reinit_*).
class DeviceReinitializer {
 public:
  /// Kernels and scratch (distance, frozen flags) for grids of g.res.
  DeviceReinitializer(Context& ctx, const GridDesc& g, SweepDispatch mode = SweepDispatch::PerPlane);

  /// Records the reinitialisation of phi (m, cell-centred, size g.res) to the signed
  /// distance to its zero crossing, clamped to +-band_cells * dx. Does not submit.
  /// Records 2 + 5 * 2^D * (nx + ny + nz - 2) dispatches with PerPlane (one per plane
  /// and sweep), 2 + 5 * 2^D with OneWorkgroup.
  void reinitialize(Stream& s, DeviceField& phi, int band_cells);

  /// The dispatch mode in use.
  SweepDispatch mode() const { return mode_; }
  /// Dispatches one reinitialize() records on this grid.
  size_t dispatches_per_call() const;

 private:
  Context& ctx_;
  GridDesc g_;
  SweepDispatch mode_;
  Kernel interface_, sweep_, sweep_group_, finish_;
  Buffer d_, frozen_, flags_;
};

}  // namespace bubbles::gpu
