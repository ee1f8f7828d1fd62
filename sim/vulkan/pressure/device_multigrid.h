#pragma once
/// The multigrid V-cycle preconditioner of the pressure CG on the device: a mirror of
/// MultigridPreconditioner (sim/grid/multigrid.h) for constant coefficients (the free-
/// surface projection): same hierarchy sizes, coarsened types, Galerkin scaling 4^-level,
/// Neumann fold, red-black Gauss-Seidel with fixed sweeps, symmetric V-cycle, and an
/// exact coarsest solve (dense Cholesky built on the device in double, applied as its
/// explicit inverse). Every level array is a padded cell array (PaddedLayout).
#include <array>
#include <vector>

#include "shaders/layout.h"
#include "sim/grid/multigrid.h"
#include "sim/vulkan/vulkan_context.h"

namespace bubbles::gpu {

/// One device level (PoissonLevel without the variable coefficients).
struct DeviceLevel {
  PaddedLayout layout;
  float off = 1.0f;                           ///< 4^-level
  std::array<float, 3> axis_coef{1, 1, 1};    ///< (dx/H_a)^2
  std::array<bool, 3> coarsened{};            ///< axes halved towards the next level
  Buffer type;  ///< uint32 PoissonCell per padded cell
  Buffer diag;  ///< float; 0 on non-fluid cells
  Buffer x, b;  ///< float solution and right side (ghosts 0)
  Buffer res;   ///< float residual scratch (all but the coarsest level)
  Buffer fold;  ///< float Neumann fold weights (all but the coarsest level)
};

class DeviceMultigrid {
 public:
  explicit DeviceMultigrid(Context& ctx);
  /// Sizes the hierarchy like MultigridPreconditioner::resize (reallocates on change;
  /// new buffers are zero-filled through `s`). open: -x,+x,-y,+y,-z,+z open walls.
  void resize(Stream& s, Vec3i res, const std::array<bool, 6>& open, const MultigridSettings& m = {});
  /// Records MultigridPreconditioner::build: coarse types, diagonals and folds from the
  /// fine level's type and diag (which the caller has recorded), then the coarsest
  /// factor; status[BUBBLES_CG_FLAGS] is set to 1 on a non-positive pivot.
  void build(Stream& s, Buffer& status);
  /// Records z = M^{-1} b: one V-cycle from zero on level 0's b into level 0's x.
  void apply(Stream& s);

  /// V-cycle stages on level l (tests and bench): one colour pass (0 red, 1 black, 2 the
  /// first red pass from x = 0), res = b - A x, coarse b = R res (l -> l+1), x += P x_{l+1},
  /// and the coarsest solve (zeroes the coarsest x, then x = A^{-1} b).
  void smooth(Stream& s, int l, int colour);
  void residual(Stream& s, int l);
  void restrict_residual(Stream& s, int l);
  void prolong_add(Stream& s, int l);
  void solve_coarsest(Stream& s);

  int level_count() const { return int(levels_.size()); }
  DeviceLevel& level(int l) { return levels_[size_t(l)]; }
  const DeviceLevel& level(int l) const { return levels_[size_t(l)]; }
  int sweeps() const { return settings_.sweeps; }
  /// Bytes one apply() moves under multigrid.cpp's traffic model (constant coefficients).
  double bytes_per_apply() const { return bytes_per_apply_; }

 private:
  GpuPoissonLevel level_push(int l, int colour) const;
  GpuPoissonTransfer transfer_push(int l) const;
  Context& ctx_;
  std::vector<DeviceLevel> levels_;
  std::array<bool, 6> open_{};
  MultigridSettings settings_;
  Kernel coarse_type_, coarse_diag_, fold_, factor_, solve_, smooth_, residual_, restrict_, prolong_;
  Buffer cells_, chol_, inv_, count_;
  uint32_t capacity_ = 0;
  double bytes_per_apply_ = 0;
};

/// Workgroups covering an (nx, ny, nz) box with the 3-D workgroup shape of layout.h.
inline std::array<uint32_t, 3> groups_3d(int nx, int ny, int nz) {
  return {groups_for(uint64_t(nx), BUBBLES_LOCAL_3D_X), groups_for(uint64_t(ny), BUBBLES_LOCAL_3D_Y),
          groups_for(uint64_t(nz), BUBBLES_LOCAL_3D_Z)};
}

}  // namespace bubbles::gpu
