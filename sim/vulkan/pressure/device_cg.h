#pragma once
/// The preconditioned conjugate-gradient driver of both device pressure projections (free
/// surface, device_projection.h; two-phase, device_two_phase.h): a mirror of the CG loop of
/// PressureProjection::project (Saad 2003, Alg. 9.1, in double, M^{-1} a multigrid V-cycle)
/// with the same recurrences, the stopping rule ||r||_inf <= tolerance ||b||_inf (pinned
/// residuals of enclosed regions included) and exactly one 8-double status read-back per
/// iteration. The caller records its own matrix product and V-cycle; this class owns the CG
/// vectors (padded doubles) and the reduction scratch.
#include <array>
#include <functional>

#include "shaders/layout.h"
#include "sim/grid/mac_grid.h"
#include "sim/grid/multigrid.h"
#include "sim/grid/pressure_projection.h"
#include "sim/vulkan/vulkan_context.h"

namespace bubbles::gpu {

class DeviceCg {
 public:
  /// Vectors and partials for the padded layout of interior resolution res (cells);
  /// r, p and q are zero-filled.
  DeviceCg(Context& ctx, Vec3i res);

  /// Records q = A p (padded doubles, 0 outside the unknowns) and writes one partial of
  /// <p, q> per interior workgroup into partial() (the layout of pressure_cg_apply.comp).
  using MatrixProduct = std::function<void(Stream&)>;
  /// Records z = M^{-1} rhs (the caller's V-cycle from its level-0 right side into z).
  using Preconditioner = std::function<void(Stream&)>;

  /// Runs CG on A x = r (r() holds b on entry, in m/s; the residual on return).
  ///  - Records ||b||_inf, submits `s` and reads the status block: throws NumericalError
  ///    when b is not finite, InvariantError when status()[BUBBLES_CG_FLAGS] != 0 (the
  ///    coarsest-factor pivot flag the caller's multigrid build recorded there).
  ///  - Per iteration: q = A p, alpha, x += alpha p, r -= alpha q, ||r||_inf, the pinned
  ///    residual of each of `regions` enclosed regions (label(): region index per cell),
  ///    one submit and one read-back; then z = M^{-1} r (r copied into rhs first), beta,
  ///    p = z + beta p. Throws NumericalError on a non-finite <p,Ap> or <z,r>.
  ///  - x: scaled pressure (padded doubles); when no iteration updated it (b = 0 or
  ///    max_iterations = 0) its zero fill is recorded on `s` and left unsubmitted.
  ProjectionResult solve(Stream& s, const ProjectionSettings& ps, int regions, Buffer& x, Buffer& rhs, Buffer& z,
                         const MatrixProduct& matrix, const Preconditioner& precondition);

  /// <z, r> with the current buffers, recorded, submitted and read back (bench).
  double dot_zr_now(Stream& s, Buffer& z);

  /// CG residual (b on entry to solve), direction, matrix product (padded doubles).
  Buffer& r() { return r_; }
  Buffer& p() { return p_; }
  Buffer& q() { return q_; }
  /// Per-workgroup partials of the reductions (doubles, one per interior workgroup).
  Buffer& partial() { return partial_; }
  /// The BUBBLES_CG_* status block (8 doubles).
  Buffer& status() { return status_; }
  /// Enclosed-region index per padded cell (int32, -1 outside; enclosed_regions.h).
  Buffer& label() { return label_; }
  /// Workgroups over the interior cells (groups_3d of the resolution).
  std::array<uint32_t, 3> groups() const { return groups_; }
  /// The push block of the CG kernels with `mode`.
  GpuCgOp op(int mode) const;

 private:
  void record_pinned_residual(Stream& s, int regions);

  Vec3i res_;
  std::array<uint32_t, 3> groups_{};
  Kernel bmax_, copy_rhs_, update_, zr_, direction_, final_, region_sum_;
  Buffer r_, p_, q_, partial_, status_, label_;
};

}  // namespace bubbles::gpu
