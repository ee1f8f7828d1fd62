// Validation cases of the SPH bubbles coupled two-way to the grid (Hong et al. 2008,
// "Bubbles Alive", §3.2-§4; issue 4): terminal rise velocity of a single bubble against
// Clift, Grace & Weber 1978, the path of a bubble pair with SPH vorticity confinement on
// and off (§4.1, §4.3), and the momentum balance of the particle <-> grid exchange (§3.3).
// Every case runs the real Simulation (grid + SPH bubbles, reactions into the grid's
// right-hand side once per grid step). Units SI; y up, gravity -9.81 m/s^2 along y.
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <memory>
#include <string>
#include <limits>
#include <vector>

#include "sim/core/error.h"
#include "sim/core/parallel.h"
#include "sim/core/timer.h"
#include "sim/grid/mac_grid.h"
#include "sim/solver/simulation.h"
#include "sim/sph/bubble_forces.h"
#include "sim/sph/bubble_particles.h"
#include "sim/sph/bubble_system.h"
#include "sim/sph/kernels.h"
#include "sim/sph/sph_forces.h"
#include "sim/validation/cases.h"

namespace bubbles {

double grace_contaminated_rise_velocity(double d, const FluidProps& f) {
  // Clift, Grace & Weber 1978, eqs. (7-4)-(7-6) (Grace, Wairegi & Nguyen 1976), the
  // ellipsoidal regime of drops and bubbles in contaminated systems, valid for
  // M < 1e-3, Eo < 40, Re > 0.1:
  //   M = g mu^4 drho / (rho^2 sigma^3),  Eo = g drho d^2 / sigma,
  //   H = 4/3 Eo M^-0.149 (mu/mu_ref)^-0.14,  mu_ref = 0.0009 kg/(m s),
  //   J = 0.94 H^0.757 (2 < H <= 59.3),  J = 3.42 H^0.441 (H > 59.3),
  //   U = mu/(rho d) M^-0.149 (J - 0.857).
  // Below H = 2 (d < ~0.55 mm in water) the bubble is spherical; a contaminated
  // (rigid-surface) sphere follows the solid-sphere drag curve, taken here as
  // Schiller-Naumann C_D = 24/Re (1 + 0.15 Re^0.687) (within ~5 % of Clift's standard
  // curve for Re < 800), solved for drag = buoyancy by bisection.
  const double g = std::fabs(double(length(f.gravity)));
  const double drho = f.rho_w - f.rho_a;
  const double M = g * std::pow(f.mu_w, 4) * drho / (f.rho_w * f.rho_w * std::pow(f.sigma, 3));
  const double eo = g * drho * d * d / f.sigma;
  const double m149 = std::pow(M, -0.149);
  const double H = 4.0 / 3.0 * eo * m149 * std::pow(f.mu_w / 0.0009, -0.14);
  if (H > 2.0) {
    const double J = H <= 59.3 ? 0.94 * std::pow(H, 0.757) : 3.42 * std::pow(H, 0.441);
    return f.mu_w / (f.rho_w * d) * m149 * (J - 0.857);
  }
  // Spherical regime: 24/Re (1 + 0.15 Re^0.687) (rho_w/2) U^2 pi d^2/4 = drho g pi d^3/6.
  double lo = 0.0, hi = 10.0;
  for (int it = 0; it < 200; ++it) {
    const double U = 0.5 * (lo + hi);
    const double re = f.rho_w * U * d / f.mu_w;
    const double cd = 24.0 / re * (1.0 + 0.15 * std::pow(re, 0.687));
    const double drag = cd * 0.5 * f.rho_w * U * U * M_PI * d * d / 4.0;
    (drag > drho * g * M_PI * d * d * d / 6.0 ? hi : lo) = U;
  }
  return 0.5 * (lo + hi);
}

BubbleRiseReference bubble_rise_reference(double d, WaterKind water, const FluidProps& f) {
  // validation-data.md §5: Clift, Grace & Weber values at 2, 3, 5 mm (20 C water).
  struct Row { double d_mm, contaminated, clean; };
  static constexpr Row kTable[] = {{2.0, 0.198, 0.374}, {3.0, 0.253, 0.305}, {5.0, 0.242, 0.249}};
  BubbleRiseReference r;
  for (const Row& row : kTable)
    if (std::fabs(d * 1e3 - row.d_mm) < 1e-9) {
      r.velocity = water == WaterKind::kClean ? row.clean : row.contaminated;
      r.source = "validation-data.md §5 (Clift, Grace & Weber 1978)";
      return r;
    }
  if (water == WaterKind::kContaminated) {
    r.velocity = grace_contaminated_rise_velocity(d, f);
    r.source = "Clift, Grace & Weber 1978 eqs. 7-4..7-6 (Grace 1976), contaminated";
    return r;
  }
  r.velocity = std::numeric_limits<double>::quiet_NaN();
  r.source = "none: clean-water values are tabulated only at 2, 3, 5 mm";
  return r;
}

namespace {

constexpr double kRhoWater = 998.0;  // kg/m^3, validation-data.md §5

/// A closed 3D tank of res cells of size dx (origin 0), closed walls, open top, water up
/// to water_top (m), gravity g along y, solver density 998, PLS off (a flat, still surface;
/// no escaped air is wanted), SPH bubbles on with the physical preset of `water`.
Scene bubble_tank_scene(Vec3i res, float dx, float water_top, WaterKind water, float gravity_y) {
  Scene s;
  s.name = "validation";
  s.source_file = "<validation>";
  s.domain.dx = dx;
  s.domain.res = res;
  s.domain.min = Vec3f(0.0f);
  s.domain.max = Vec3f(float(res.x) * dx, float(res.y) * dx, float(res.z) * dx);
  s.domain.walls = {WallType::Closed, WallType::Closed, WallType::Closed,
                    WallType::Open,   WallType::Closed, WallType::Closed};
  s.gravity = Vec3f(0.0f, gravity_y, 0.0f);
  s.solver.density = float(kRhoWater);
  s.solver.particle_level_set = false;
  s.solver.pressure_tolerance = 1e-6f;
  s.solver.pressure_max_iterations = 500;
  s.water = {Shape::box(Vec3f(-1.0f), Vec3f(s.domain.max.x + 1.0f, water_top, s.domain.max.z + 1.0f))};
  s.bubbles.enabled = true;
  s.bubbles.escaped_air = false;
  BubblePreset p = BubblePreset::physical(water);
  // As the scene loader does for [bubbles]: the preset's fluid follows [physics].
  p.fluid.rho_w = s.solver.density;
  p.fluid.rho_a = s.solver.air_density;
  p.fluid.gravity = s.gravity;
  s.bubbles.system.preset = p;
  s.bubbles.system.seed = s.seed;
  return s;
}

WaterKind water_option(const ValidateOptions& o) {
  return o.get_choice("water", "contaminated", {"clean", "contaminated"}) == "clean" ? WaterKind::kClean
                                                                                     : WaterKind::kContaminated;
}

/// One sample of a bubble's state after a grid step.
struct Sample {
  double t;
  Vec3f x, v, u;  // bubble position (m), velocity (m/s), water velocity at the bubble (m/s)
};

nlohmann::json json_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

nlohmann::json run_terminal_velocity(const ValidateOptions& o) {
  Stopwatch watch;
  const double d_mm = o.get_double("diameter-mm", 3.0, 0.5, 12.0);
  const WaterKind water = water_option(o);
  // r / dx: the paper puts bubble radii at 0.3-0.8 grid cells (§5).
  const double r_cells = o.get_double("radius-cells", 0.3, 0.05, 2.0);
  const int width = o.get_int("width-cells", 12, 4, 128);
  const int depth = o.get_int("depth-cells", 48, 24, 512);
  const bool two_way = o.get_choice("coupling", "two-way", {"two-way", "one-way"}) == "two-way";
  // Bubble start in the tank section: at a cell centre (0) or shifted by this many cells
  // along x and z (a generic position inside the cell's trilinear stencil).
  const double offset = o.get_double("offset-cells", 0.0, 0.0, 0.5);
  const double d = d_mm * 1e-3, r = 0.5 * d;
  const float dx = float(r / r_cells);
  const Vec3i res(width, depth + 4, width);
  Scene s = bubble_tank_scene(res, dx, float(depth) * dx, water, -9.81f);
  // One-way: the water never answers, within a grid step either.
  s.bubbles.system.water_feedback = two_way;
  Simulation sim(s);
  const BubblePreset& pr = sim.bubbles()->settings().preset;
  const float c = (float(width / 2) + 0.5f + float(offset)) * dx;
  const float y0 = 2.5f * dx;
  sim.bubbles()->add_bubble(Vec3f(c, y0, c), Vec3f{}, float(r));

  // Window: from 10 cells above the start (transient of the bubble and of its wake) to
  // 6 cells below the surface (the surface's pressure field is felt ~ a few cells ahead).
  const double y_start = y0 + 10.0 * dx, y_stop = (depth - 6.0) * dx;
  const double u_t = terminal_velocity(d, pr);
  const double t_max = 4.0 * (y_stop - y0) / u_t + 1.0;
  std::vector<Sample> w;
  int steps = 0, substeps_max = 0;
  bool popped_early = false;
  while (sim.time() < t_max) {
    const StepStats st = sim.step(sim.stable_dt());
    ++steps;
    substeps_max = std::max(substeps_max, st.bubble_substeps);
    if (!two_way) {
      // One-way comparison: still water is the undisturbed flow; the bubble's reaction is
      // discarded by resetting the water to rest after every step.
      for (int a = 0; a < 3; ++a) {
        Array3f& u = sim.velocity()[a];
        parallel_for(int64_t(u.count()), [&](int64_t n) { u[size_t(n)] = 0.0f; });
      }
    }
    const BubbleParticles& p = sim.bubbles()->particles();
    if (p.empty()) {
      popped_early = true;
      break;
    }
    const Vec3f x = p.position(0), v = p.velocity(0);
    if (x.y >= y_stop) break;
    if (x.y >= y_start) w.push_back({sim.time(), x, v, sample_velocity(sim.grid(), sim.velocity(), x)});
  }
  if (w.size() < 4 || popped_early)
    throw NumericalError("terminal-velocity: the bubble did not cross the measuring window (samples " +
                         std::to_string(w.size()) + ")");
  // Absolute rise speed = path length / time over the window (lab frame, what the
  // experiments measure); slip and water velocity are time-weighted means of the samples.
  const double T = w.back().t - w.front().t;
  const double velocity = (double(w.back().x.y) - w.front().x.y) / T;
  double slip = 0, uw = 0, v1 = 0, v2 = 0, t1 = 0, t2 = 0, lateral = 0;
  for (size_t n = 1; n < w.size(); ++n) {
    const double dt = w[n].t - w[n - 1].t;
    slip += dt * (double(w[n].v.y) - w[n].u.y);
    uw += dt * double(w[n].u.y);
    (w[n].t < w.front().t + 0.5 * T ? v1 : v2) += dt * double(w[n].v.y);
    (w[n].t < w.front().t + 0.5 * T ? t1 : t2) += dt;
    lateral = std::max(lateral, double(std::hypot(w[n].x.x - c, w[n].x.z - c)));
  }
  slip /= T;
  uw /= T;
  const BubbleRiseReference ref = bubble_rise_reference(d, water, pr.fluid);
  nlohmann::json j;
  j["case"] = "terminal-velocity";
  j["diameter_mm"] = d_mm;
  j["water"] = water == WaterKind::kClean ? "clean" : "contaminated";
  j["coupling"] = two_way ? "two-way" : "one-way";
  j["radius_cells"] = r_cells;
  j["offset_cells"] = offset;
  j["dx_m"] = dx;
  j["res"] = {res.x, res.y, res.z};
  j["velocity_m_s"] = velocity;
  j["reference_m_s"] = json_or_null(ref.velocity);
  j["reference_source"] = ref.source;
  j["rel_error"] = json_or_null((velocity - ref.velocity) / ref.velocity);
  j["slip_m_s"] = slip;
  j["water_velocity_at_bubble_m_s"] = uw;
  j["slip_rel_error"] = json_or_null((slip - ref.velocity) / ref.velocity);
  j["drag_law_terminal_m_s"] = u_t;
  j["first_half_m_s"] = v1 / t1;
  j["second_half_m_s"] = v2 / t2;
  j["lateral_drift_max_m"] = lateral;
  j["window_m"] = {y_start, y_stop};
  j["window_s"] = T;
  j["steps"] = steps;
  j["bubble_substeps_max"] = substeps_max;
  j["seconds"] = watch.seconds();
  return j;
}

// ---------------------------------------------------------------------------------------
// zigzag

double lateral_dominant_frequency(const std::vector<double>& t, const std::vector<std::array<double, 2>>& xz,
                                  double* nyquist) {
  // Resample x and z onto a uniform grid of the mean step over [t0, tN] (linear
  // interpolation), remove each mean, apply a Hann window, and sum |DFT|^2 of x and z;
  // the peak over the bins k = 1 .. N/2 gives f = k / (N dt). DC excluded.
  const size_t n = t.size();
  if (n < 8) return std::numeric_limits<double>::quiet_NaN();
  const double T = t.back() - t.front();
  const size_t N = n;
  const double h = T / double(N - 1);
  if (nyquist) *nyquist = 0.5 / h;
  std::array<std::vector<double>, 2> s;
  size_t m = 0;
  for (size_t q = 0; q < N; ++q) {
    const double tq = t.front() + h * double(q);
    while (m + 2 < n && t[m + 1] < tq) ++m;
    const double a = std::clamp((tq - t[m]) / std::max(t[m + 1] - t[m], 1e-300), 0.0, 1.0);
    for (int c = 0; c < 2; ++c) s[size_t(c)].push_back((1.0 - a) * xz[m][size_t(c)] + a * xz[m + 1][size_t(c)]);
  }
  for (int c = 0; c < 2; ++c) {
    double mean = 0;
    for (double v : s[size_t(c)]) mean += v;
    mean /= double(N);
    for (size_t q = 0; q < N; ++q)
      s[size_t(c)][q] = (s[size_t(c)][q] - mean) * 0.5 * (1.0 - std::cos(2.0 * M_PI * double(q) / double(N - 1)));
  }
  double best = -1, f_best = std::numeric_limits<double>::quiet_NaN();
  for (size_t k = 1; k <= N / 2; ++k) {
    double power = 0;
    for (int c = 0; c < 2; ++c) {
      std::complex<double> acc{};
      for (size_t q = 0; q < N; ++q) acc += s[size_t(c)][q] * std::polar(1.0, -2.0 * M_PI * double(k * q % N) / double(N));
      power += std::norm(acc);
    }
    if (power > best) best = power, f_best = double(k) / (double(N) * h);
  }
  return f_best;
}

namespace {

/// Path statistics of one zigzag run.
struct PairPath {
  double lateral_rms = 0;   // m, each bubble from its release point
  double centre_rms = 0;    // m, the pair's mass centre from its release point
  double relative_rms = 0;  // m, each bubble relative to the pair centre, minus its start offset
  double meander_rms = 0;   // m, each bubble about its least-squares straight path x(t) = a + b t
  double frequency = 0;     // Hz
  double nyquist = 0;       // Hz
  double rise_velocity = 0; // m/s, mean over the path
  double separation_mean = 0, separation_max = 0;  // m, centre distance of the pair
  double lone_fraction = 0; // fraction of samples with the pair farther apart than the interaction radius
  int steps = 0;
  bool popped = false;
};

struct ZigzagSetup {
  double d, r, dx, d0, cohesion_k, eps, disturbance_accel, buoyancy, rho_pair;
  int width, depth;
  double max_dt;
  bool centred;       // pair centre on a cell centre (else at a generic point of the cell)
  double axis_angle;  // pair axis in the horizontal plane, radians from +x
};

PairPath run_pair(const ZigzagSetup& z, bool vorticity_on, std::FILE* trace) {
  const Vec3i res(z.width, z.depth + 4, z.width);
  const float dx = float(z.dx);
  Scene s = bubble_tank_scene(res, dx, float(z.depth) * dx, WaterKind::kContaminated, -9.81f);
  s.solver.max_dt = float(z.max_dt);
  BubbleSystemSettings& b = s.bubbles.system;
  b.preset.disturbance_on = true;
  b.preset.disturbance_accel = float(z.disturbance_accel);
  b.sph.cohesion_on = true;
  b.sph.cohesion_k = float(z.cohesion_k);
  b.sph.vorticity_on = vorticity_on;
  b.sph.vorticity_eps = float(z.eps);
  Simulation sim(s);
  // The pair's mass centre on a cell centre (centred, default) or at a generic point of
  // the cell, the pair axis horizontal at axis_angle from +x (default 30 deg: no mirror
  // plane of the grid maps the pair onto itself, only the half turn about the vertical
  // through the cell centre), both bubbles at rest. CHOICE: the centred release keeps
  // the pair's centre on that axis by symmetry, so the sideways drift that an off-centre
  // release gets from its asymmetric trilinear stencil (the same with eq. 7 on and off;
  // measured in docs/validation-cases.md) does not mask the meander.
  const float sx = z.centred ? 0.5f : 0.37f, sz = z.centred ? 0.5f : 0.61f;
  const Vec3f centre((float(z.width / 2) + sx) * dx, 2.5f * dx, (float(z.width / 2) + sz) * dx);
  const Vec3f half(float(0.5 * z.d0 * std::cos(z.axis_angle)), 0.0f, float(0.5 * z.d0 * std::sin(z.axis_angle)));
  const std::array<Vec3f, 2> start = {centre - half, centre + half};
  sim.bubbles()->add_bubble(start[0], Vec3f{}, float(z.r));
  sim.bubbles()->add_bubble(start[1], Vec3f{}, float(z.r));
  const double y_stop = (z.depth - 6.0) * z.dx;
  const double interaction = double(b.sph.support_scale) * z.r;
  std::vector<double> t;
  std::vector<std::array<double, 2>> xz[2];
  PairPath out;
  double sum2 = 0, sep = 0, sumc2 = 0, sumr2 = 0, y_mean_last = centre.y;
  size_t count = 0, lone = 0;
  const double t_max = 4.0 * y_stop / 0.1 + 1.0;
  while (sim.time() < t_max) {
    sim.step(sim.stable_dt());
    ++out.steps;
    const BubbleSystem& bs = *sim.bubbles();
    if (bs.particles().size() < 2) {
      out.popped = true;
      break;
    }
    std::array<Vec3f, 2> x;
    for (size_t n = 0; n < 2; ++n) x[size_t(bs.ids()[n])] = bs.particles().position(n);  // ids 0, 1
    if (std::max(x[0].y, x[1].y) >= y_stop) break;
    t.push_back(sim.time());
    y_mean_last = 0.5 * (double(x[0].y) + x[1].y);
    if (trace)
      std::fprintf(trace, "%d %.6f %.7e %.7e %.7e %.7e %.7e %.7e\n", vorticity_on ? 1 : 0, sim.time(), double(x[0].x),
                   double(x[0].y), double(x[0].z), double(x[1].x), double(x[1].y), double(x[1].z));
    for (int q = 0; q < 2; ++q) {
      const double ex = double(x[size_t(q)].x) - start[size_t(q)].x, ez = double(x[size_t(q)].z) - start[size_t(q)].z;
      xz[q].push_back({ex, ez});
      sum2 += ex * ex + ez * ez;
      ++count;
    }
    // Equal masses: the mass centre is the midpoint.
    const double cx = 0.5 * (double(x[0].x) + x[1].x) - centre.x, cz = 0.5 * (double(x[0].z) + x[1].z) - centre.z;
    sumc2 += cx * cx + cz * cz;
    for (int q = 0; q < 2; ++q) {
      const double rx = xz[q].back()[0] - cx, rz = xz[q].back()[1] - cz;
      sumr2 += 0.5 * (rx * rx + rz * rz);
    }
    const double dsep = double(length(x[0] - x[1]));
    sep += dsep;
    out.separation_max = std::max(out.separation_max, dsep);
    lone += dsep >= interaction ? 1 : 0;
  }
  if (t.size() < 8) throw NumericalError("zigzag: too few samples of the pair's path");
  out.lateral_rms = std::sqrt(sum2 / double(count));
  out.centre_rms = std::sqrt(sumc2 / double(t.size()));
  // Meander: residual of each lateral component about its least-squares line a + b t
  // (a steady sideways drift is removed; an oscillating path is not).
  double res2 = 0;
  const double nt = double(t.size());
  double tm = 0;
  for (double v : t) tm += v;
  tm /= nt;
  double stt = 0;
  for (double v : t) stt += (v - tm) * (v - tm);
  for (int q = 0; q < 2; ++q)
    for (int c = 0; c < 2; ++c) {
      double em = 0, ste = 0;
      for (size_t n = 0; n < t.size(); ++n) em += xz[q][n][size_t(c)];
      em /= nt;
      for (size_t n = 0; n < t.size(); ++n) ste += (t[n] - tm) * (xz[q][n][size_t(c)] - em);
      const double slope = stt > 0 ? ste / stt : 0.0;
      for (size_t n = 0; n < t.size(); ++n) {
        const double e = xz[q][n][size_t(c)] - em - slope * (t[n] - tm);
        res2 += e * e;
      }
    }
  out.meander_rms = std::sqrt(res2 / (2.0 * nt));
  out.relative_rms = std::sqrt(sumr2 / double(t.size()));
  out.separation_mean = sep / double(t.size());
  out.lone_fraction = double(lone) / double(t.size());
  out.rise_velocity = (y_mean_last - centre.y) / t.back();  // mean over the path, from rest
  // Dominant frequency of each bubble's lateral path; the mean of the two peaks is
  // reported (equal when the pair moves as one).
  const double f0 = lateral_dominant_frequency(t, xz[0], &out.nyquist);
  const double f1 = lateral_dominant_frequency(t, xz[1], nullptr);
  out.frequency = 0.5 * (f0 + f1);
  return out;
}

}  // namespace

nlohmann::json run_zigzag(const ValidateOptions& o) {
  Stopwatch watch;
  ZigzagSetup z{};
  const double d_mm = o.get_double("diameter-mm", 3.0, 0.5, 12.0);
  const double r_cells = o.get_double("radius-cells", 0.3, 0.05, 2.0);
  // Confinement force scale: eps rho_pair = alpha F_b (eq. 7 magnitude for omega
  // perpendicular to the pair axis), alpha a fraction of the bubble's buoyancy.
  const double alpha = o.get_double("vorticity-fraction", 0.1, 0.0, 10.0);
  // Disturbance amplitude A = beta F_b / m_eff (a fraction of the buoyant acceleration).
  const double beta = o.get_double("disturbance-fraction", 0.05, 0.0, 10.0);
  z.width = o.get_int("width-cells", 12, 4, 128);
  z.depth = o.get_int("depth-cells", 48, 16, 512);
  z.max_dt = o.get_double("max-dt", 2e-3, 1e-5, 1.0 / 60.0);
  z.centred = o.get_choice("release", "centred", {"centred", "generic"}) == "centred";
  z.axis_angle = o.get_double("axis-angle-deg", 30.0, -180.0, 180.0) * M_PI / 180.0;
  z.d = d_mm * 1e-3;
  z.r = 0.5 * z.d;
  z.dx = z.r / r_cells;
  // Release distance = pressure/cohesion balance distance d0 = r (eq. 4 = eq. 8 there):
  // the pair is bound (cohesion holds it together, §4.2) and inside the support h = 2r of
  // the confinement pair term.
  z.d0 = z.r;
  const BubblePreset pr = BubblePreset::physical(WaterKind::kContaminated);
  SphForceParams sph;
  const double m = mass_for_radius(float(z.r), float(pr.fluid.rho_a));
  const double h = double(sph.support_scale) * z.r;
  z.rho_pair = m * (double(poly6_w(0.0f, float(h))) + double(poly6_w(float(z.d0), float(h))));
  z.cohesion_k = cohesion_k_for_balance(z.r, m, z.d0, sph);
  z.buoyancy = (pr.fluid.rho_w - pr.fluid.rho_a) * 9.81 * double(bubble_volume(float(z.r)));
  z.eps = alpha * z.buoyancy / z.rho_pair;
  z.disturbance_accel = beta * z.buoyancy / double(effective_mass(float(z.r), pr));
  // --trace FILE: one line per grid step "on t x0 y0 z0 x1 y1 z1" (on = 1 / 0) for plots.
  const std::string trace_path = o.get_string("trace", "");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> trace(nullptr, &std::fclose);
  if (!trace_path.empty()) {
    trace.reset(std::fopen(trace_path.c_str(), "w"));
    if (!trace) throw InputError("--trace", 0, "trace", "cannot open " + trace_path + " for writing", "a writable file path");
    std::fprintf(trace.get(), "# on t x0 y0 z0 x1 y1 z1 (s, m)\n");
  }
  const PairPath on = run_pair(z, true, trace.get());
  const PairPath off = run_pair(z, false, trace.get());
  nlohmann::json j;
  j["case"] = "zigzag";
  j["diameter_mm"] = d_mm;
  j["radius_cells"] = r_cells;
  j["dx_m"] = z.dx;
  j["res"] = {z.width, z.depth + 4, z.width};
  j["max_dt_s"] = z.max_dt;
  j["release"] = z.centred ? "centred" : "generic";
  j["axis_angle_deg"] = z.axis_angle * 180.0 / M_PI;
  j["vorticity_fraction"] = alpha;
  j["vorticity_eps"] = z.eps;
  j["disturbance_fraction"] = beta;
  j["disturbance_accel_m_s2"] = z.disturbance_accel;
  j["cohesion_k"] = z.cohesion_k;
  j["release_separation_m"] = z.d0;
  j["lateral_rms_m_on"] = on.lateral_rms;
  j["lateral_rms_m_off"] = off.lateral_rms;
  j["centre_lateral_rms_m_on"] = on.centre_rms;
  j["centre_lateral_rms_m_off"] = off.centre_rms;
  j["relative_lateral_rms_m_on"] = on.relative_rms;
  j["relative_lateral_rms_m_off"] = off.relative_rms;
  j["meander_rms_m_on"] = on.meander_rms;
  j["meander_rms_m_off"] = off.meander_rms;
  j["meander_ratio"] = off.meander_rms > 0 ? nlohmann::json(on.meander_rms / off.meander_rms) : nlohmann::json(nullptr);
  j["rms_ratio"] = off.lateral_rms > 0 ? nlohmann::json(on.lateral_rms / off.lateral_rms) : nlohmann::json(nullptr);
  j["dominant_frequency_hz_on"] = json_or_null(on.frequency);
  j["dominant_frequency_hz_off"] = json_or_null(off.frequency);
  j["nyquist_hz"] = on.nyquist;
  j["rise_velocity_m_s_on"] = on.rise_velocity;
  j["rise_velocity_m_s_off"] = off.rise_velocity;
  j["separation_mean_m_on"] = on.separation_mean;
  j["separation_mean_m_off"] = off.separation_mean;
  j["separation_max_m_on"] = on.separation_max;
  j["separation_max_m_off"] = off.separation_max;
  j["apart_fraction_on"] = on.lone_fraction;
  j["apart_fraction_off"] = off.lone_fraction;
  j["steps_on"] = on.steps;
  j["steps_off"] = off.steps;
  j["seconds"] = watch.seconds();
  return j;
}

// ---------------------------------------------------------------------------------------
// coupling-momentum

nlohmann::json run_coupling_momentum(const ValidateOptions& o) {
  Stopwatch watch;
  const int res = o.get_int("res", 16, 8, 128);
  const int steps = o.get_int("steps", 100, 1, 100000);
  const bool walls = o.get_choice("layout", "walls", {"interior", "walls"}) == "walls";
  const float dx = 5e-3f;  // m
  // Closed box filled with water, no gravity, no buoyancy.
  Scene s = bubble_tank_scene(Vec3i(res, res, res), dx, 1.0f, WaterKind::kContaminated, 0.0f);
  s.domain.walls = {WallType::Closed, WallType::Closed, WallType::Closed,
                    WallType::Closed, WallType::Closed, WallType::Closed};
  s.water = {Shape::box(Vec3f(-1.0f), Vec3f(2.0f))};
  s.solver.max_dt = 5e-3f;
  const float L = float(res) * dx;
  if (walls)  // an obstacle: a box of 2 x 2 x 2 cells near the centre
    s.obstacles = {Shape::box(Vec3f(0.5f * L - dx, 0.5f * L - dx, 0.5f * L - dx), Vec3f(0.5f * L + dx, 0.5f * L + dx, 0.5f * L + dx))};
  BubblePreset& p = s.bubbles.system.preset;
  p.buoyancy_on = false;
  p.disturbance_on = false;
  s.bubbles.system.sph.vorticity_on = false;  // eq. (7) is not momentum-conserving (sph_forces.h)
  Simulation sim(s);
  BubbleSystem& bs = *sim.bubbles();
  // Bubbles (radii 0.3-0.8 dx) with initial velocities; positions as fractions of L.
  struct B { Vec3f x, v; float r_cells; };
  std::vector<B> list = {
      {{0.25f, 0.30f, 0.35f}, {0.20f, 0.05f, -0.10f}, 0.3f},
      {{0.70f, 0.25f, 0.30f}, {-0.10f, 0.15f, 0.05f}, 0.8f},
      {{0.30f, 0.72f, 0.68f}, {0.05f, -0.20f, 0.10f}, 0.5f},
      // A close pair (pressure pair force, eq. 4, acts).
      {{0.66f, 0.70f, 0.70f}, {0.10f, 0.10f, 0.00f}, 0.6f},
      {{0.66f + 0.5f * dx / L, 0.70f, 0.70f}, {-0.05f, 0.00f, 0.15f}, 0.6f},
  };
  if (walls) {
    const float c = 1.5f * dx / L;  // 1.5 cells from a wall: stencils touch the wall faces
    const float ob = 0.5f + 1.6f * dx / L;  // just outside the obstacle's +x face
    list.push_back({{c, 0.5f, 0.4f}, {0.0f, 0.10f, 0.05f}, 0.4f});         // near -x wall, moving along it
    list.push_back({{0.5f, 1.0f - c, 0.6f}, {0.10f, 0.0f, -0.05f}, 0.7f});  // near +y wall
    list.push_back({{0.6f, 0.4f, c}, {-0.05f, 0.05f, 0.0f}, 0.3f});        // near -z wall
    list.push_back({{ob, 0.5f, 0.5f}, {0.05f, 0.10f, 0.0f}, 0.5f});        // next to the obstacle
  }
  for (const B& b : list) bs.add_bubble(b.x * L, b.v, b.r_cells * dx);
  auto norm3 = [](const std::array<double, 3>& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); };
  auto grid_momentum = [&] {
    std::array<double, 3> m{};
    const double cell = double(sim.grid().cell_volume()) * double(s.solver.density);
    for (int a = 0; a < 3; ++a) {
      const Array3f& u = sim.velocity()[a];
      m[size_t(a)] = cell * parallel_sum(int64_t(u.count()), [&](int64_t n) { return double(u[size_t(n)]); });
    }
    return m;
  };
  const std::array<double, 3> p0 = bs.momentum();
  const std::array<double, 3> g0 = grid_momentum();
  std::array<double, 3> exchanged{};
  double worst = 0;
  for (int n = 0; n < steps; ++n) {
    const StepStats st = sim.step(sim.stable_dt());
    for (int a = 0; a < 3; ++a) exchanged[size_t(a)] += st.external_impulse[size_t(a)];
    const std::array<double, 3> pb = bs.momentum();
    std::array<double, 3> diff{};
    for (int a = 0; a < 3; ++a) diff[size_t(a)] = pb[size_t(a)] + exchanged[size_t(a)] - p0[size_t(a)];
    worst = std::max(worst, norm3(diff) / norm3(p0));
  }
  const std::array<double, 3> p1 = bs.momentum();
  const std::array<double, 3> g1 = grid_momentum();
  std::array<double, 3> diff{}, dgrid{};
  for (int a = 0; a < 3; ++a) {
    diff[size_t(a)] = p1[size_t(a)] + exchanged[size_t(a)] - p0[size_t(a)];
    dgrid[size_t(a)] = g1[size_t(a)] - g0[size_t(a)];
  }
  nlohmann::json j;
  j["case"] = "coupling-momentum";
  j["res"] = res;
  j["dx_m"] = dx;
  j["layout"] = walls ? "walls" : "interior";
  j["bubbles"] = bs.particles().size();
  j["steps"] = steps;
  j["time_s"] = sim.time();
  j["bubble_momentum_start"] = p0;
  j["bubble_momentum_end"] = p1;
  j["exchanged_impulse"] = exchanged;
  j["rel_change"] = norm3(diff) / norm3(p0);
  j["rel_change_max_any_step"] = worst;
  j["target"] = 1e-6;
  j["grid_momentum_change"] = dgrid;
  j["grid_momentum_change_rel"] = norm3(dgrid) / norm3(p0);
  j["seconds"] = watch.seconds();
  return j;
}

}  // namespace bubbles
