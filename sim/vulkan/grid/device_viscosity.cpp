#include "sim/vulkan/grid/device_viscosity.h"

#include <cmath>
#include <cstring>
#include <string>

#include "sim/core/error.h"
#include "sim/vulkan/double_words.h"
#include "sim/vulkan/scan.h"

namespace bubbles::gpu {
namespace {

/// Records k over p.total threads (2-D grid of BUBBLES_LOCAL_1D-wide groups).
void dispatch_n(Stream& s, const Kernel& k, std::initializer_list<const Buffer*> b, const GpuViscosity& p) {
  const Groups2d gr = groups_2d(groups_for(p.total, BUBBLES_LOCAL_1D));
  s.dispatch(k, b, p, gr.x, gr.y);
}

/// Records a reducing face kernel (shaders' BUBBLES_VISC_DEFINE_REDUCING_MAIN): one
/// workgroup per BUBBLES_VISC_CHUNK faces, the groups the partials are sized for.
void dispatch_reducing(Stream& s, const Kernel& k, std::initializer_list<const Buffer*> b, const GpuViscosity& p) {
  const Groups2d gr = groups_2d(groups_for(p.total, BUBBLES_VISC_CHUNK));
  BUBBLES_CHECK_EQ(gr.x * gr.y, p.groups);
  s.dispatch(k, b, p, gr.x, gr.y);
}

[[noreturn]] void non_finite(const char* what, double v) {
  throw NumericalError(std::string("device viscosity solve: non-finite ") + what + " (" + std::to_string(v) +
                       "): NaN or Inf in the velocity, viscosity or density");
}

}  // namespace

DeviceViscositySolver::DeviceViscositySolver(Context& ctx, const GridDesc& g)
    : g_(g),
      cell_mu_(ctx, "grid_visc_cell_mu", 2, sizeof(GpuViscosity)),
      face_density_(ctx, "grid_visc_face_density", 2, sizeof(GpuViscosity)),
      edge_mu_k_(ctx, "grid_visc_edge_mu", 2, sizeof(GpuViscosity)),
      diag_(ctx, "grid_visc_diag", 6, sizeof(GpuViscosity)),
      init_(ctx, "grid_visc_init", 5, sizeof(GpuViscosity)),
      apply_d_(ctx, "grid_visc_apply_d", 7, sizeof(GpuViscosity)),
      apply_f_(ctx, "grid_visc_apply_f", 7, sizeof(GpuViscosity)),
      residual_(ctx, "grid_visc_residual", 7, sizeof(GpuViscosity)),
      update_(ctx, "grid_visc_update", 7, sizeof(GpuViscosity)),
      direction_(ctx, "grid_visc_direction", 3, sizeof(GpuViscosity)),
      write_back_(ctx, "grid_visc_write_back", 2, sizeof(GpuViscosity)),
      final_(ctx, "grid_visc_reduce_final", 2, sizeof(GpuViscosity)) {
  if (!ctx.has_float64())
    throw VulkanError("DeviceViscositySolver needs 64-bit floats in shaders (shaderFloat64): the CG iterate is double",
                      VK_ERROR_FEATURE_NOT_PRESENT);
  uint64_t faces = 0;
  for (int a = 0; a < 3; ++a) {
    off_[size_t(a)] = uint32_t(faces);
    faces += DeviceField::count_of(g.face_res(a));
  }
  uint64_t edges = 0;
  int q = 0;
  for (Vec3i o : {Vec3i(1, 1, 0), Vec3i(1, 0, 1), Vec3i(0, 1, 1)}) {
    eoff_[size_t(q++)] = uint32_t(edges);
    edges += DeviceField::count_of(g.res + o);
  }
  BUBBLES_CHECK(faces < (uint64_t(1) << 32) && edges < (uint64_t(1) << 32));
  total_ = uint32_t(faces);
  edges_ = uint32_t(edges);
  const Groups2d gr = groups_2d(groups_for(total_, BUBBLES_VISC_CHUNK));
  groups_ = gr.x * gr.y;
  const size_t n = std::max<size_t>(1, total_);
  ust_ = Buffer(ctx, n * 4);
  rho_st_ = Buffer(ctx, n * 4);
  mask_ = Buffer(ctx, n * 4);
  inv_diag_ = Buffer(ctx, n * 4);
  edge_mu_ = Buffer(ctx, std::max<size_t>(1, edges_) * 4);
  x_ = Buffer(ctx, n * 8);
  r_ = Buffer(ctx, n * 4);
  p_ = Buffer(ctx, n * 4);
  ap_ = Buffer(ctx, n * 4);
  partial_ = Buffer(ctx, size_t(2) * groups_ * 8);
  status_ = Buffer(ctx, BUBBLES_VISC_SLOTS * 8);
  Stream s(ctx);
  for (Buffer* b : {&x_, &r_, &p_, &ap_, &mask_, &inv_diag_}) s.fill(*b, 0u);
  s.submit();
}

GpuViscosity DeviceViscositySolver::push(uint32_t total, float dt) const {
  GpuViscosity p{};
  p.nx = g_.res.x;
  p.ny = g_.res.y;
  p.nz = g_.res.z;
  p.dx = g_.dx;
  p.off1 = off_[1];
  p.off2 = off_[2];
  p.eoff1 = eoff_[1];
  p.eoff2 = eoff_[2];
  p.total = total;
  p.groups = groups_;
  split_double(dt > 0.0f ? 1.0 / double(dt) : 0.0, p.inv_dt_lo, p.inv_dt_hi);
  return p;
}

void DeviceViscositySolver::reduce(Stream& s, uint32_t flags, uint32_t slot) {
  GpuViscosity p = push(total_, 1.0f);
  p.flags = flags;
  p.slot = slot;
  s.dispatch(final_, {&partial_, &status_}, p, 1);
}

void DeviceViscositySolver::stack(Stream& s, const DeviceMac& v, Buffer& dst) {
  for (int a = 0; a < 3; ++a) {
    BUBBLES_CHECK(v[a].res == g_.face_res(a));
    if (v[a].count() != 0) s.copy(v[a].buf, dst, v[a].count() * 4, 0, size_t(off_[size_t(a)]) * 4);
  }
}

void DeviceViscositySolver::unstack(Stream& s, const Buffer& src, DeviceMac& v) {
  for (int a = 0; a < 3; ++a) {
    BUBBLES_CHECK(v[a].res == g_.face_res(a));
    if (v[a].count() != 0) s.copy(src, v[a].buf, v[a].count() * 4, size_t(off_[size_t(a)]) * 4, 0);
  }
}

void DeviceViscositySolver::cell_viscosity(Stream& s, const DeviceField& phi, float mu_liquid, float mu_gas,
                                           DeviceField& mu) {
  BUBBLES_CHECK(phi.res == g_.res && mu.res == g_.res);
  GpuViscosity p = push(phi.count_u32(), 1.0f);
  p.a = mu_liquid;
  p.b = mu_gas;
  dispatch_n(s, cell_mu_, {&phi.buf, &mu.buf}, p);
}

void DeviceViscositySolver::face_densities(Stream& s, const DeviceField& phi, const PhaseProperties& m,
                                           DeviceMac& rho) {
  BUBBLES_CHECK(phi.res == g_.res);
  GpuViscosity p = push(total_, 1.0f);
  p.a = m.liquid_density;
  p.b = m.gas_density;
  dispatch_n(s, face_density_, {&phi.buf, &rho_st_}, p);
  unstack(s, rho_st_, rho);
}

// Unknown-face mask, edge viscosities and the Jacobi diagonal (ViscositySolver::prepare).
void DeviceViscositySolver::prepare(Stream& s, const DeviceSolids& solids, const DeviceField& mu,
                                    const DeviceMac& rho, float dt) {
  BUBBLES_CHECK_GT(dt, 0.0f);
  BUBBLES_CHECK(mu.res == g_.res);
  BUBBLES_CHECK(solids.solid.res == g_.res);
  stack(s, rho, rho_st_);
  GpuViscosity p = push(edges_, dt);
  for (int w = 0; w < 6; ++w) p.walls.type[w] = solids.walls.type[w];
  dispatch_n(s, edge_mu_k_, {&mu.buf, &edge_mu_}, p);
  p.total = total_;
  dispatch_n(s, diag_, {&solids.solid.buf, &mu.buf, &edge_mu_, &rho_st_, &mask_, &inv_diag_}, p);
}

void DeviceViscositySolver::apply(Stream& s, const DeviceSolids& solids, const DeviceField& mu,
                                  const DeviceMac& rho, float dt, const DeviceMac& u, DeviceMac& out) {
  prepare(s, solids, mu, rho, dt);
  GpuViscosity p = push(total_, dt);
  for (int w = 0; w < 6; ++w) p.walls.type[w] = solids.walls.type[w];
  stack(s, u, ust_);
  // Blocked faces of the input count as 0 (x = masked u, exact in double).
  dispatch_reducing(s, init_, {&ust_, &rho_st_, &mask_, &x_, &partial_}, p);
  dispatch_reducing(s, apply_d_, {&x_, &mask_, &mu.buf, &edge_mu_, &rho_st_, &ap_, &partial_}, p);
  unstack(s, ap_, out);
}

ViscosityResult DeviceViscositySolver::solve(Stream& s, const DeviceSolids& solids, const DeviceField& mu,
                                             const DeviceMac& rho, float dt, DeviceMac& u,
                                             const ViscositySettings& settings) {
  prepare(s, solids, mu, rho, dt);
  GpuViscosity p = push(total_, dt);
  for (int w = 0; w < 6; ++w) p.walls.type[w] = solids.walls.type[w];
  stack(s, u, ust_);
  auto residual = [&] {
    dispatch_reducing(s, apply_d_, {&x_, &mask_, &mu.buf, &edge_mu_, &rho_st_, &ap_, &partial_}, p);
    dispatch_reducing(s, residual_, {&ust_, &rho_st_, &mask_, &ap_, &inv_diag_, &r_, &partial_}, p);
    reduce(s, BUBBLES_VISC_REDUCE_MAX, BUBBLES_VISC_RMAX);
    reduce(s, BUBBLES_VISC_REDUCE_SUM | BUBBLES_VISC_REDUCE_SLOT1, BUBBLES_VISC_RZ);
  };
  auto direction = [&](double beta) {
    GpuViscosity d = p;
    split_double(beta, d.s_lo, d.s_hi);
    dispatch_n(s, direction_, {&r_, &inv_diag_, &p_}, d);
  };
  double st[BUBBLES_VISC_SLOTS];
  auto read_status = [&] {
    s.submit();
    status_.download(st, sizeof st);
  };

  // x = u* (0 on blocked faces), ||b||_inf; r = b - A x.
  s.fill(status_, 0u);
  dispatch_reducing(s, init_, {&ust_, &rho_st_, &mask_, &x_, &partial_}, p);
  reduce(s, BUBBLES_VISC_REDUCE_MAX, BUBBLES_VISC_BMAX);
  residual();
  read_status();
  const double bnorm = st[BUBBLES_VISC_BMAX];
  double rnorm = st[BUBBLES_VISC_RMAX], rz = st[BUBBLES_VISC_RZ];
  if (!std::isfinite(bnorm)) non_finite("right-hand side", bnorm);
  if (!std::isfinite(rnorm)) non_finite("residual", rnorm);
  ViscosityResult result;
  auto write_back = [&] {
    dispatch_n(s, write_back_, {&x_, &r_}, p);  // r_ is free now: u = float(x)
    unstack(s, r_, u);
  };
  if (bnorm == 0.0) {  // u* = 0 on every unknown face: u = 0 solves the system exactly
    result.converged = rnorm == 0.0;
    write_back();
    return result;
  }
  const double target = double(settings.tolerance) * bnorm;
  double last_true = rnorm;  // true residual at the last (re)start
  result.residual = rnorm / bnorm;
  result.converged = rnorm <= target;

  direction(0.0);
  while (!result.converged && result.iterations < settings.max_iterations) {
    // Ap, <p, Ap>; alpha = rz / <p, Ap> on the device; x += alpha p, r -= alpha Ap.
    dispatch_reducing(s, apply_f_, {&p_, &mask_, &mu.buf, &edge_mu_, &rho_st_, &ap_, &partial_}, p);
    reduce(s, BUBBLES_VISC_REDUCE_SUM | BUBBLES_VISC_REDUCE_SLOT1, BUBBLES_VISC_PAP);
    GpuViscosity up = p;
    split_double(rz, up.s_lo, up.s_hi);
    dispatch_reducing(s, update_, {&p_, &ap_, &inv_diag_, &x_, &r_, &status_, &partial_}, up);
    reduce(s, BUBBLES_VISC_REDUCE_MAX, BUBBLES_VISC_RMAX);
    reduce(s, BUBBLES_VISC_REDUCE_SUM | BUBBLES_VISC_REDUCE_SLOT1, BUBBLES_VISC_RZ);
    read_status();  // the one read-back of this iteration
    const double pap = st[BUBBLES_VISC_PAP];
    if (!std::isfinite(pap)) non_finite("p.Ap", pap);
    if (pap <= 0.0) break;  // breakdown; the device used alpha = 0 (x, r unchanged)
    ++result.iterations;
    rnorm = st[BUBBLES_VISC_RMAX];
    const double rz_new = st[BUBBLES_VISC_RZ];
    if (!std::isfinite(rnorm)) non_finite("residual", rnorm);
    if (rnorm <= target) {
      // Confirm on the true residual, else restart from it (stop when restarts stagnate).
      residual();
      read_status();
      rnorm = st[BUBBLES_VISC_RMAX];
      rz = st[BUBBLES_VISC_RZ];
      if (!std::isfinite(rnorm)) non_finite("residual", rnorm);
      result.converged = rnorm <= target;
      if (result.converged || rnorm > 0.5 * last_true) break;
      last_true = rnorm;
      direction(0.0);
      continue;
    }
    const double beta = rz_new / rz;
    rz = rz_new;
    direction(beta);
  }
  result.residual = rnorm / bnorm;
  write_back();
  return result;
}

}  // namespace bubbles::gpu
