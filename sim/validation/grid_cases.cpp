// Validation cases of the grid solver: dam break, hydrostatic tank, advection order.
#include <cmath>
#include <vector>

#include "sim/core/error.h"
#include "sim/core/parallel.h"
#include "sim/core/timer.h"
#include "sim/grid/advection.h"
#include "sim/solver/simulation.h"
#include "sim/validation/cases.h"

namespace bubbles {
namespace {

/// Surge front (m from x = 0): the zero crossing of phi along the bottom cell row,
/// linearly interpolated between the last water cell and its neighbour.
double bottom_front(const Simulation& sim) {
  const GridDesc& g = sim.grid();
  const Array3f& phi = sim.phi();
  int last = -1;
  for (int i = 0; i < g.res.x; ++i)
    if (phi(i, 0, 0) < 0.0f) last = i;
  if (last < 0) return 0.0;
  const double x0 = g.cell_center(last, 0, 0).x;
  if (last + 1 >= g.res.x) return x0 + 0.5 * g.dx;
  const double p0 = phi(last, 0, 0), p1 = phi(last + 1, 0, 0);
  return x0 + g.dx * p0 / (p0 - p1);
}

}  // namespace

nlohmann::json run_dambreak(const ValidateOptions& o) {
  Stopwatch watch;
  // Martin & Moyce 1952 (validation-data.md §4): column a wide, 2a high, against x = 0.
  constexpr double kA = 0.05715;
  static const double kT[] = {0.41, 0.84, 1.19, 1.43, 1.63, 1.83, 1.98, 2.20, 2.32, 2.51, 2.65, 2.83, 2.98, 3.11, 3.33};
  static const double kZ[] = {1.11, 1.22, 1.44, 1.67, 1.89, 2.11, 2.33, 2.56, 2.78, 3.00, 3.22, 3.44, 3.67, 3.89, 4.11};
  constexpr int kSamples = 15;
  const int res = o.get_int("res", 96, 12, 2048);
  const std::string shift_opt = o.get_string("time-shift", "auto");
  Scene s = validation_slab_scene(float(6.0 * kA), float(3.0 * kA), res);
  s.solver.advection = scheme_option(o);
  s.solver.cfl = 0.5f;
  s.water = {Shape::box(Vec3f(-1.0f, -1.0f, -1.0f), Vec3f(float(kA), float(2.0 * kA), 1.0f))};
  Simulation sim(s);

  // Front history (T, Z) at every step up to T = 3.6.
  const double g = 9.81, t_scale = std::sqrt(2.0 * g / kA);
  std::vector<double> hist_t{0.0}, hist_z{bottom_front(sim) / kA};
  const double v0 = sim.water_volume();
  double drift = 0;
  while (sim.time() * t_scale < 3.6) {
    sim.step(std::min(sim.stable_dt(), 0.02 / t_scale));
    hist_t.push_back(sim.time() * t_scale);
    hist_z.push_back(bottom_front(sim) / kA);
    drift = std::max(drift, std::fabs(sim.water_volume() / v0 - 1.0));
  }
  auto z_at = [&](double T) {
    if (T <= hist_t.front()) return hist_z.front();
    for (size_t n = 1; n < hist_t.size(); ++n)
      if (hist_t[n] >= T) {
        const double w = (T - hist_t[n - 1]) / (hist_t[n] - hist_t[n - 1]);
        return hist_z[n - 1] + w * (hist_z[n] - hist_z[n - 1]);
      }
    return hist_z.back();
  };
  // Error over T <= 3 against the experiment, with the simulation shifted later by `shift`.
  auto max_err = [&](double shift) {
    double e = 0;
    for (int n = 0; n < kSamples; ++n)
      if (kT[n] <= 3.0) e = std::max(e, std::fabs(z_at(kT[n] - shift) - kZ[n]) / kZ[n]);
    return e;
  };
  double shift = 0.0;
  if (shift_opt == "auto") {
    // The experiment's gate is not removed instantly, so it lags; search shifts in [0, 0.5].
    double best = max_err(0.0);
    for (double d = 0.01; d <= 0.5 + 1e-9; d += 0.01)
      if (max_err(d) < best) best = max_err(d), shift = d;
  } else if (shift_opt != "none") {
    ValidateOptions one;
    one.values["time-shift"] = shift_opt;
    shift = one.get_double("time-shift", 0.0, 0.0, 2.0);
  }
  nlohmann::json front = nlohmann::json::array();
  for (int n = 0; n < kSamples; ++n) front.push_back({kT[n], z_at(kT[n] - shift)});
  return {{"case", "dambreak"},
          {"res", res},
          {"scheme", scheme_name(s.solver.advection)},
          {"front", front},
          {"reference", "Martin & Moyce 1952"},
          {"max_rel_error", max_err(shift)},
          {"max_rel_error_unshifted", max_err(0.0)},
          {"time_shift", shift},
          {"volume_drift_percent", 100.0 * drift},
          {"steps", sim.steps_taken()},
          {"seconds", watch.seconds()}};
}

nlohmann::json run_hydrostatic(const ValidateOptions& o) {
  Stopwatch watch;
  const int res = o.get_int("res", 32, 4, 1024);
  // A 1 m x 1 m tank half full, open top, at rest; run for 1 s (validation-data.md §9).
  Scene s = validation_slab_scene(1.0f, 1.0f, res);
  s.solver.advection = scheme_option(o);
  s.solver.pressure_tolerance = 1e-6f;
  constexpr float kDepth = 0.5f;
  s.water = {Shape::box(Vec3f(-1.0f, -1.0f, -1.0f), Vec3f(2.0f, kDepth, 2.0f))};
  s.output.fps = 1.0f;
  Simulation sim(s);
  const FrameStats fs = sim.advance_frame();

  // Pressure against p = rho g (H - y) over water cells (p = 0 at the surface).
  const GridDesc& g = sim.grid();
  const double rho = s.solver.density, gy = 9.81;
  double max_err = 0, max_p = rho * gy * kDepth;
  for (int j = 0; j < g.res.y; ++j)
    for (int i = 0; i < g.res.x; ++i) {
      if (sim.phi()(i, j, 0) >= 0.0f) continue;
      const double y = g.cell_center(i, j, 0).y;
      max_err = std::max(max_err, std::fabs(sim.pressure()(i, j, 0) - rho * gy * (kDepth - y)));
    }
  const double v0 = 0.5 * double(g.res.x) * g.dx;  // initial volume per unit depth x dz
  return {{"case", "hydrostatic"},
          {"res", res},
          {"scheme", scheme_name(s.solver.advection)},
          {"max_velocity", fs.max_speed},
          {"pressure_rel_error", max_err / max_p},
          {"volume_drift_percent", 100.0 * (fs.water_volume / (v0 * g.dx) - 1.0)},
          {"steps", fs.steps},
          {"pressure_iterations_max", fs.pressure_iterations_max},
          {"seconds", watch.seconds()}};
}

namespace {

/// L1 error (per unit area) of a quarter revolution of a Gaussian bump in rigid rotation
/// on an n x n slab over [0,1]^2 (short enough that the coarsest grid is already in the
/// asymptotic range, where the order is measured).
double rotation_error(int n, AdvectionScheme scheme) {
  GridDesc g{Vec3i(n, n, 1), 1.0f / float(n), Vec3f(0.0f)};
  constexpr double kOmega = 2.0 * M_PI;  // one revolution per second about (0.5, 0.5)
  MacVelocity vel(g);
  for (int a = 0; a < 2; ++a)
    parallel_for_3d(vel[a].size(), [&](int i, int j, int k) {
      const Vec3f p = g.face_center(a, i, j, k);
      vel[a](i, j, k) = float(a == 0 ? -kOmega * (p.y - 0.5) : kOmega * (p.x - 0.5));
    });
  auto bump = [](const Vec3f& p) {
    const double r2 = sqr(p.x - 0.5) + sqr(p.y - 0.7);
    return std::exp(-r2 / (2.0 * 0.1 * 0.1));
  };
  Array3f f(g.res), next, scratch;
  parallel_for_3d(g.res, [&](int i, int j, int k) { f(i, j, k) = float(bump(g.cell_center(i, j, k))); });
  // Fixed CFL 0.5 at the fastest point of the bump's path (radius 0.35 incl. its tail).
  constexpr double kDuration = 0.25;  // s: a quarter turn
  const int steps = int(std::ceil(kDuration / (0.5 * g.dx / (kOmega * 0.5))));
  const float dt = float(kDuration / steps);
  for (int s = 0; s < steps; ++s) {
    advect_cell_field(g, vel, dt, scheme, f, next, scratch);
    std::swap(f, next);
  }
  // The exact solution: the bump rotated by omega * duration about (0.5, 0.5).
  auto exact = [&](const Vec3f& p) {
    const double c = std::cos(kOmega * kDuration), s = std::sin(kOmega * kDuration);
    const double x = p.x - 0.5, y = p.y - 0.5;
    return bump(Vec3f(float(0.5 + c * x + s * y), float(0.5 - s * x + c * y), p.z));
  };
  double err = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) err += std::fabs(f(i, j, 0) - exact(g.cell_center(i, j, 0)));
  return err * g.dx * g.dx;
}

}  // namespace

nlohmann::json run_advection_order(const ValidateOptions& o) {
  Stopwatch watch;
  const AdvectionScheme scheme = scheme_option(o);
  const int n0 = o.get_int("res", 32, 8, 512);
  std::vector<int> resolutions{n0, 2 * n0, 4 * n0};
  std::vector<double> errors;
  for (int n : resolutions) errors.push_back(rotation_error(n, scheme));
  const double order_fine = std::log2(errors[1] / errors[2]);
  const double order_coarse = std::log2(errors[0] / errors[1]);
  return {{"case", "advection-order"},
          {"scheme", scheme_name(scheme)},
          {"res", resolutions},
          {"l1_error", errors},
          {"order", order_fine},
          {"order_coarse", order_coarse},
          {"seconds", watch.seconds()}};
}

}  // namespace bubbles
