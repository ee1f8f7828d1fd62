#include "sim/vulkan/pressure/pressure_bench.h"

#include <memory>
#include <string>

#include "sim/grid/curvature.h"
#include "sim/grid/multigrid.h"
#include "sim/grid/pressure_projection.h"
#include "sim/vulkan/device_grid.h"
#include "sim/vulkan/pressure/device_projection.h"
#include "sim/vulkan/pressure/device_surface_tension.h"
#include "sim/vulkan/pressure/pressure_scene.h"

namespace bubbles::gpu {
namespace {

std::string size_name(Vec3i r) { return std::to_string(r.x) + "x" + std::to_string(r.y) + "x" + std::to_string(r.z); }

/// Fine level of the free-surface projection for a tank without obstacles (all walls as
/// given): PressureProjection::classify and assemble's diagonal (eq. P1).
void fill_fine_level(const SloshTank& t, MultigridPreconditioner& mg) {
  PoissonLevel& F = mg.fine();
  const PaddedLayout& l = F.layout;
  const Vec3i r = t.g.res;
  auto water = [&](int i, int j, int k) { return t.phi(i, j, k) < 0.0f && !t.solids.cell_solid(i, j, k); };
  for (int k = -1; k <= r.z; ++k)
    for (int j = -1; j <= r.y; ++j)
      for (int i = -1; i <= r.x; ++i) {
        const int64_t c = l.index(i, j, k);
        const int n[3] = {i, j, k};
        int ghost = -1;
        for (int a = 0; a < 3 && ghost < 0; ++a)
          if (n[a] < 0 || n[a] >= r[a]) ghost = 2 * a + (n[a] < 0 ? 0 : 1);
        if (ghost >= 0) {
          const bool open = t.solids.walls[size_t(ghost)] == WallType::Open;
          F.type[size_t(c)] = uint8_t(open ? PoissonCell::Dirichlet : PoissonCell::Neumann);
          F.diag[size_t(c)] = 0.0f;
          continue;
        }
        const bool solid = t.solids.cell_solid(i, j, k);
        F.type[size_t(c)] = uint8_t(solid ? PoissonCell::Neumann : (water(i, j, k) ? PoissonCell::Fluid : PoissonCell::Dirichlet));
      }
  for (int k = 0; k < r.z; ++k)
    for (int j = 0; j < r.y; ++j)
      for (int i = 0; i < r.x; ++i) {
        const int64_t c = l.index(i, j, k);
        if (!water(i, j, k)) { F.diag[size_t(c)] = 0.0f; continue; }
        float d = 0.0f;
        const int idx[3] = {i, j, k};
        for (int a = 0; a < 3; ++a)
          for (int side = 0; side < 2; ++side) {
            int q[3] = {idx[0], idx[1], idx[2]};
            q[a] += side ? 1 : -1;
            if (q[a] < 0 || q[a] >= r[a]) {
              const bool open = t.solids.walls[size_t(2 * a + side)] == WallType::Open;
              d += open ? 1.0f / kOpenWallTheta : 0.0f;
            } else if (t.solids.cell_solid(q[0], q[1], q[2])) {
            } else if (water(q[0], q[1], q[2])) {
              d += 1.0f;
            } else {
              d += 1.0f / ghost_fluid_theta(t.phi(i, j, k), t.phi(q[0], q[1], q[2]));
            }
          }
        F.diag[size_t(c)] = d;
      }
}

/// Bytes of one project() under PressureProjection's traffic model (free surface).
double project_bytes(double cells, double apply_bytes, int iterations) {
  const double setup = 111.0 * cells + 8.0 * cells;  // kSetupBytesPerCell + ||b||_inf
  const double first = apply_bytes + 20.0 * cells;
  const double it = double(iterations);
  return setup + first + it * 68.0 * cells + std::max(0.0, it - 1.0) * (apply_bytes + 32.0 * cells);
}

/// Water/air surface tension at 20 C (N/m) for the project_surface_tension row.
constexpr float kSigmaWater = 0.0728f;
/// Bytes of the curvature pass (level_set_curvature and its kernel): phi read, kappa
/// written, 4 bytes each per cell (the 3^3 stencil's reuse left to the caches).
constexpr double kCurvatureBytesPerCell = 8.0;

/// The projection rows: free surface without and with surface tension (kSigmaWater; its
/// curvature pass added to the traffic model, which leaves it out). `row(name,
/// settings, extra_bytes)` times one row.
template <class Row>
void add_projection_rows(double cells, Row&& row) {
  row("project", ProjectionSettings{}, 0.0);
  ProjectionSettings st;
  st.surface_tension = kSigmaWater;
  row("project_surface_tension", st, kCurvatureBytesPerCell * cells);
}

void bench_cpu(Vec3i res, const KernelBenchOptions& o, std::vector<KernelTiming>& out) {
  const SloshTank t = make_slosh_tank(res, false, false);
  const std::string sz = size_name(res);
  const double n = double(res.volume());
  auto add = [&](const char* k, double sec, double bytes) { out.push_back({"pressure", k, sz, sec, bytes, o.repeats}); };
  MultigridPreconditioner mg;
  mg.resize(res, {});
  fill_fine_level(t, mg);
  mg.build();
  const PaddedLayout& l = mg.fine().layout;
  const double nc = double(mg.level(1).layout.cells());
  std::vector<double> r(size_t(l.count), 0.0), q(size_t(l.count), 0.0), rows;
  for (int64_t c = 0; c < l.count; ++c) r[size_t(c)] = mg.fine().diag[size_t(c)] != 0.0f ? 1e-3 * double(c % 17) : 0.0;
  const float* z = mg.apply(r.data());
  add("mg_smooth_colour", median_seconds(o.repeats, [&] { mg.stage_smooth(0, 0); }), 16.0 * n);
  add("mg_residual", median_seconds(o.repeats, [&] { mg.stage_residual(0); }), 16.0 * n);
  add("mg_restrict", median_seconds(o.repeats, [&] { mg.stage_restrict(0); }), 8.0 * n + 8.0 * nc);
  add("mg_prolong", median_seconds(o.repeats, [&] { mg.stage_prolong(0); }), 16.0 * n + 4.0 * nc);
  const float* diag = mg.fine().diag.data();
  const int nx = l.res.x;
  add("cg_matvec", median_seconds(o.repeats, [&] {
        // The CG product of PressureProjection::project with <p, q> (free surface).
        row_sum(l, rows, [&](int64_t row) {
          const int64_t base = l.row_start(row);
          double acc = 0;
          for (int i = 0; i < nx; ++i) {
            const int64_t c = base + i;
            const double s6 = r[size_t(c - 1)] + r[size_t(c + 1)] + r[size_t(c - l.sy)] + r[size_t(c + l.sy)] +
                              r[size_t(c - l.sz)] + r[size_t(c + l.sz)];
            const double qc = diag[c] != 0.0f ? double(diag[c]) * r[size_t(c)] - s6 : 0.0;
            q[size_t(c)] = qc;
            acc += r[size_t(c)] * qc;
          }
          return acc;
        });
      }),
      20.0 * n);
  add("cg_dot", median_seconds(o.repeats, [&] {
        row_sum(l, rows, [&](int64_t row) {
          const int64_t base = l.row_start(row);
          double acc = 0;
          for (int i = 0; i < nx; ++i) acc += double(z[base + i]) * r[size_t(base + i)];
          return acc;
        });
      }),
      12.0 * n);
  add("mg_vcycle", median_seconds(o.repeats, [&] { mg.apply(r.data()); }), mg.bytes_per_apply());
  Array3f kappa;
  add("curvature", median_seconds(o.repeats, [&] { level_set_curvature(t.g, t.phi, kappa); }),
      kCurvatureBytesPerCell * n);
  add_projection_rows(n, [&](const char* k, const ProjectionSettings& ps, double extra) {
    PressureProjection pp;
    MacVelocity u = t.u;
    double bytes = 0;
    add(k, median_seconds(o.repeats, [&] {
          u = t.u;  // a fresh divergent velocity every call (copy included in the time)
          pp.project(t.g, t.solids, t.phi, 0.01f, u, ps);
          bytes = pp.last_bytes_moved();
        }),
        0.0);
    out.back().bytes = bytes + extra;
  });
}

void bench_device(Context& ctx, Vec3i res, const KernelBenchOptions& o, std::vector<KernelTiming>& out) {
  const SloshTank t = make_slosh_tank(res, false, false);
  const std::string sz = size_name(res);
  const double n = double(res.volume());
  auto add = [&](const char* k, double sec, double bytes) { out.push_back({"pressure", k, sz, sec, bytes, o.repeats}); };
  DeviceSolids solids(ctx, t.g, t.solids);
  DeviceField phi(ctx, t.g.res);
  phi.upload(t.phi);
  DeviceMac u0(ctx, t.g), u(ctx, t.g);
  u0.upload(t.u);
  DeviceProjection dp(ctx, t.g);
  Stream s(ctx);
  // One projection builds the hierarchy the stage timings run on.
  for (int a = 0; a < 3; ++a) s.copy(u0[a].buf, u[a].buf);
  ProjectionResult res0 = dp.project(s, solids, phi, 0.01f, u, ProjectionSettings{});
  s.submit();
  DeviceMultigrid& mg = dp.multigrid();
  const double nc = double(mg.level(1).layout.cells());
  const size_t padded = size_t(mg.level(0).layout.count);
  Buffer pb(ctx, padded * 8), qb(ctx, padded * 8);
  s.fill(pb, 0u);
  s.submit();
  auto timed = [&](auto&& record) {
    return median_seconds(o.repeats, [&] {
      record();
      s.submit();
    });
  };
  add("mg_smooth_colour", timed([&] { mg.smooth(s, 0, 0); }), 16.0 * n);
  add("mg_residual", timed([&] { mg.residual(s, 0); }), 16.0 * n);
  add("mg_restrict", timed([&] { mg.restrict_residual(s, 0); }), 8.0 * n + 8.0 * nc);
  add("mg_prolong", timed([&] { mg.prolong_add(s, 0); }), 16.0 * n + 4.0 * nc);
  add("cg_matvec", timed([&] { dp.apply_matrix(s, pb, qb); }), 20.0 * n);
  add("cg_dot", median_seconds(o.repeats, [&] { dp.dot_zr_now(s); }), 12.0 * n);
  add("mg_vcycle", timed([&] { mg.apply(s); }), mg.bytes_per_apply());
  DeviceCurvature curvature(ctx);
  DeviceField kappa(ctx, t.g.res);
  add("curvature", timed([&] { curvature.record(s, t.g, phi, kappa); }), kCurvatureBytesPerCell * n);
  add_projection_rows(n, [&](const char* k, const ProjectionSettings& ps, double extra) {
    int iterations = res0.iterations;
    add(k, median_seconds(o.repeats, [&] {
          for (int a = 0; a < 3; ++a) s.copy(u0[a].buf, u[a].buf);
          iterations = dp.project(s, solids, phi, 0.01f, u, ps).iterations;
          s.submit();
        }),
        0.0);
    out.back().bytes = project_bytes(n, mg.bytes_per_apply(), iterations) + extra;
  });
}

}  // namespace

std::vector<KernelTiming> bench_pressure_kernels(Context* ctx, const KernelBenchOptions& opts) {
  std::vector<KernelTiming> out;
  std::vector<Vec3i> sizes{{128, 128, 128}};
  if (opts.large) sizes.push_back({256, 128, 128});
  for (const Vec3i& r : sizes) {
    if (ctx) bench_device(*ctx, r, opts, out);
    else bench_cpu(r, opts, out);
  }
  return out;
}

}  // namespace bubbles::gpu
