#include "sim/vulkan/pressure/device_cg.h"

#include <cmath>
#include <string>

#include "sim/core/error.h"
#include "sim/vulkan/pressure/device_multigrid.h"

namespace bubbles::gpu {

DeviceCg::DeviceCg(Context& ctx, Vec3i res)
    : res_(res),
      groups_(groups_3d(res.x, res.y, res.z)),
      bmax_(ctx, "pressure_bmax", 2, sizeof(GpuCgOp)),
      copy_rhs_(ctx, "pressure_mg_copy_rhs", 2, sizeof(GpuCgOp)),
      update_(ctx, "pressure_cg_update", 6, sizeof(GpuCgOp)),
      zr_(ctx, "pressure_cg_zr", 4, sizeof(GpuCgOp)),
      direction_(ctx, "pressure_cg_direction", 3, sizeof(GpuCgOp)),
      final_(ctx, "pressure_reduce_final", 2, sizeof(GpuCgOp)),
      region_sum_(ctx, "pressure_region_sum", 3, sizeof(GpuCgOp)) {
  const PaddedLayout l(res);
  const size_t n = size_t(l.count);
  r_ = Buffer(ctx, n * 8);
  p_ = Buffer(ctx, n * 8);
  q_ = Buffer(ctx, n * 8);
  label_ = Buffer(ctx, n * 4);
  partial_ = Buffer(ctx, size_t(groups_[0]) * groups_[1] * groups_[2] * 8);
  status_ = Buffer(ctx, BUBBLES_CG_SLOTS * 8);
  Stream s(ctx);
  for (Buffer* b : {&r_, &p_, &q_}) s.fill(*b, 0u);
  s.submit();
}

GpuCgOp DeviceCg::op(int mode) const { return GpuCgOp{res_.x, res_.y, res_.z, mode, 0u, 0.0f, 0, 0}; }

void DeviceCg::record_pinned_residual(Stream& s, int regions) {
  const auto& gr = groups_;
  const uint32_t groups = gr[0] * gr[1] * gr[2];
  for (int reg = 0; reg < regions; ++reg) {
    GpuCgOp o = op(0);
    o.slot = reg;
    s.dispatch(region_sum_, {&r_, &label_, &partial_}, o, gr[0], gr[1], gr[2]);
    GpuCgOp f = op(5);
    f.count = groups;
    s.dispatch(final_, {&partial_, &status_}, f, 1);
  }
}

double DeviceCg::dot_zr_now(Stream& s, Buffer& z) {
  const auto& gi = groups_;
  s.dispatch(zr_, {&z, &r_, &p_, &partial_}, op(0), gi[0], gi[1], gi[2]);
  GpuCgOp f = op(0);
  f.count = gi[0] * gi[1] * gi[2];
  f.slot = BUBBLES_CG_BETA;  // scratch slot
  s.dispatch(final_, {&partial_, &status_}, f, 1);
  s.submit();
  double v = 0;
  status_.download(&v, sizeof v, BUBBLES_CG_BETA * sizeof(double));
  return v;
}

ProjectionResult DeviceCg::solve(Stream& s, const ProjectionSettings& ps, int regions, Buffer& x, Buffer& rhs,
                                 Buffer& z, const MatrixProduct& matrix, const Preconditioner& precondition) {
  const auto& gi = groups_;
  const uint32_t groups = gi[0] * gi[1] * gi[2];
  // ||b||_inf, and the pivot flag of the caller's build.
  s.dispatch(bmax_, {&r_, &partial_}, op(0), gi[0], gi[1], gi[2]);
  {
    GpuCgOp f = op(1);
    f.count = groups;
    f.slot = BUBBLES_CG_BMAX;
    s.dispatch(final_, {&partial_, &status_}, f, 1);
  }
  s.submit();
  double st[BUBBLES_CG_SLOTS];
  status_.download(st, sizeof st);
  const double bmax = st[BUBBLES_CG_BMAX];
  if (!std::isfinite(bmax)) throw NumericalError("pressure projection: non-finite velocity divergence");
  if (st[BUBBLES_CG_FLAGS] != 0.0)
    throw InvariantError("device pressure projection: coarsest multigrid level is not positive definite");

  GpuCgOp sum = op(0);
  sum.count = groups;
  ProjectionResult result;
  if (!(bmax > 0)) {
    s.fill(x, 0u);
    result.converged = true;
    return result;
  }
  const double target = double(ps.tolerance) * bmax;
  double rmax = bmax;
  // z = M^{-1} r, p = z, rz = <z, r>.
  s.dispatch(copy_rhs_, {&r_, &rhs}, op(0), gi[0], gi[1], gi[2]);
  precondition(s);
  s.dispatch(zr_, {&z, &r_, &p_, &partial_}, op(1), gi[0], gi[1], gi[2]);
  sum.mode = 3;
  s.dispatch(final_, {&partial_, &status_}, sum, 1);
  int it = 0;
  bool x_set = false;
  while (it < ps.max_iterations) {
    ++it;
    // q = A p, <p, q>, alpha; x += alpha p, r -= alpha q, ||r||_inf (+ pinned).
    matrix(s);
    sum.mode = 2;
    s.dispatch(final_, {&partial_, &status_}, sum, 1);
    s.dispatch(update_, {&p_, &q_, &x, &r_, &status_, &partial_}, op(x_set ? 1 : 0), gi[0], gi[1], gi[2]);
    GpuCgOp mx = op(1);
    mx.count = groups;
    mx.slot = BUBBLES_CG_RMAX;
    s.dispatch(final_, {&partial_, &status_}, mx, 1);
    record_pinned_residual(s, regions);
    s.submit();
    status_.download(st, sizeof st);  // the one read-back of this iteration
    const double pq = st[BUBBLES_CG_PQ], rz = st[BUBBLES_CG_RZ];
    if (!std::isfinite(pq) || !std::isfinite(rz))
      throw NumericalError("pressure projection: non-finite value in the CG iteration " + std::to_string(it));
    // The device used alpha = 0 when pq <= 0: x = (x_set ? x : 0), r unchanged.
    x_set = true;
    if (pq <= 0) break;
    rmax = st[BUBBLES_CG_RMAX];
    if (rmax <= target) break;
    // z = M^{-1} r, beta = <z, r>_new / <z, r>, p = z + beta p.
    s.dispatch(copy_rhs_, {&r_, &rhs}, op(0), gi[0], gi[1], gi[2]);
    precondition(s);
    s.dispatch(zr_, {&z, &r_, &p_, &partial_}, op(0), gi[0], gi[1], gi[2]);
    sum.mode = 4;
    s.dispatch(final_, {&partial_, &status_}, sum, 1);
    s.dispatch(direction_, {&z, &p_, &status_}, op(0), gi[0], gi[1], gi[2]);
  }
  if (!x_set) s.fill(x, 0u);
  result.iterations = it;
  result.residual = rmax / bmax;
  result.converged = rmax <= target;
  return result;
}

}  // namespace bubbles::gpu
