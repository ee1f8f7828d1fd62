// Validation cases of the two-phase grid solver: Hysing et al. 2009 rising bubble and a
// water/air column at rest.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "sim/core/error.h"
#include "sim/core/parallel.h"
#include "sim/core/timer.h"
#include "sim/levelset/level_set.h"
#include "sim/solver/simulation.h"
#include "sim/validation/cases.h"

namespace bubbles {
namespace {

/// Length (in cell widths) of the marching-squares polyline of phi = 0 in the square
/// with corner values v00, v10, v01, v11 (x fastest), the square's corners at unit
/// spacing. Saddles (four crossings) are split by the sign of the mean of the corners.
double square_contour_length(float v00, float v10, float v01, float v11) {
  // Crossings on the edges: bottom (y=0), right (x=1), top (y=1), left (x=0).
  struct P { double x, y; };
  P pts[4];
  int n = 0;
  auto cross = [](float a, float b) { return double(a) / (double(a) - double(b)); };
  const bool s00 = v00 > 0, s10 = v10 > 0, s01 = v01 > 0, s11 = v11 > 0;
  if (s00 != s10) pts[n++] = {cross(v00, v10), 0.0};
  if (s10 != s11) pts[n++] = {1.0, cross(v10, v11)};
  if (s01 != s11) pts[n++] = {cross(v01, v11), 1.0};
  if (s00 != s01) pts[n++] = {0.0, cross(v00, v01)};
  auto dist = [](const P& a, const P& b) { return std::hypot(a.x - b.x, a.y - b.y); };
  if (n == 2) return dist(pts[0], pts[1]);
  if (n == 4) {
    // pts: bottom, right, top, left. The mean decides which diagonal pair is joined.
    const bool centre = 0.25 * (double(v00) + v10 + v01 + v11) > 0;
    // If the centre has the sign of v00's diagonal partner... join around the corners
    // whose sign differs from the centre.
    if (centre == s00) return dist(pts[0], pts[1]) + dist(pts[2], pts[3]);  // cut off corners 10 and 01
    return dist(pts[0], pts[3]) + dist(pts[1], pts[2]);                    // cut off corners 00 and 11
  }
  return 0.0;
}

}  // namespace

BubbleShape2D measure_bubble_2d(const GridDesc& g, const Array3f& phi, const MacVelocity* u) {
  BubbleShape2D b;
  const float eps = kHeavisideHalfWidthCells * g.dx;
  const double da = double(g.dx) * g.dx;
  double a = 0, mx = 0, my = 0, mv = 0;
  for (int j = 0; j < g.res.y; ++j)
    for (int i = 0; i < g.res.x; ++i) {
      const double h = smeared_heaviside(phi(i, j, 0), eps);  // 1 in the gas
      if (h == 0) continue;
      const Vec3f c = g.cell_center(i, j, 0);
      a += h;
      mx += h * c.x;
      my += h * c.y;
      if (u) mv += h * 0.5 * (double((*u)[1](i, j, 0)) + (*u)[1](i, j + 1, 0));
    }
  b.area = a * da;
  if (a > 0) {
    b.centroid_x = mx / a;
    b.centroid_y = my / a;
    b.rise_velocity = mv / a;
  }
  double len = 0;
  for (int j = 0; j + 1 < g.res.y; ++j)
    for (int i = 0; i + 1 < g.res.x; ++i)
      len += square_contour_length(phi(i, j, 0), phi(i + 1, j, 0), phi(i, j + 1, 0), phi(i + 1, j + 1, 0));
  b.perimeter = len * g.dx;
  if (b.perimeter > 0) b.circularity = 2.0 * std::sqrt(M_PI * b.area) / b.perimeter;
  return b;
}

nlohmann::json run_hysing(const ValidateOptions& o) {
  Stopwatch watch;
  // Hysing et al. 2009 (validation-data.md §3): 1 x 2 box, bubble r = 0.25 at (0.5, 0.5),
  // no-slip top and bottom, free-slip sides, g = 0.98, to t = 3. Non-dimensional units
  // used as SI (the case is defined by its Re and Eo).
  const int which = o.get_int("case", 1, 1, 2);
  const int res = o.get_int("res", 40, 10, 640);
  const double t_end = o.get_double("t-end", 3.0, 0.01, 3.0);
  const std::string trace_path = o.get_string("trace", "");
  Scene s = validation_slab_scene(1.0f, 2.0f, res);
  s.domain.walls = {WallType::Closed, WallType::Closed, WallType::NoSlip,
                    WallType::NoSlip, WallType::Closed, WallType::Closed};
  s.gravity = Vec3f(0.0f, -0.98f, 0.0f);
  SolverSettings& sv = s.solver;
  sv.model = FluidModel::TwoPhase;
  sv.density = 1000.0f;
  sv.viscosity = 10.0f;
  if (which == 1) {
    sv.air_density = 100.0f;
    sv.air_viscosity = 1.0f;
    sv.surface_tension = 24.5f;
  } else {
    sv.air_density = 1.0f;
    sv.air_viscosity = 0.1f;
    sv.surface_tension = 1.96f;
  }
  sv.advection = scheme_option(o);
  sv.cfl = float(o.get_double("cfl", 0.5, 0.05, 2.0));
  sv.max_dt = 0.01f;
  sv.pressure_tolerance = 1e-6f;
  sv.pressure_max_iterations = 1000;
  sv.particle_level_set = o.get_choice("method", "pls", {"ls", "pls"}) == "pls";
  s.water = {Shape::box(Vec3f(-1.0f, -1.0f, -1.0f), Vec3f(2.0f, 3.0f, 1.0f))};
  s.air = {Shape::sphere(Vec3f(0.5f, 0.5f, 0.5f * s.domain.dx), 0.25f)};
  // The sphere cut from the slab at its mid-plane is the disk of radius 0.25.
  Simulation sim(s);

  double v_max = -1e30, t_v_max = 0, c_min = 1e30, t_c_min = 0, yc_end = 0;
  const BubbleShape2D start = measure_bubble_2d(sim.grid(), sim.phi(), &sim.velocity());
  double area_drift = 0;
  int steps = 0, p_iter_max = 0, v_iter_max = 0;
  // --trace FILE: one line per step "t v_c circularity y_c area" for plots.
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> trace(nullptr, &std::fclose);
  if (!trace_path.empty()) {
    trace.reset(std::fopen(trace_path.c_str(), "w"));
    if (!trace) throw InputError("--trace", 0, "trace", "cannot open " + trace_path + " for writing", "a writable file path");
    std::fprintf(trace.get(), "# t v_c circularity y_c area\n");
  }
  while (sim.time() < t_end - 1e-9) {
    const double dt = std::min(sim.stable_dt(), t_end - sim.time());
    const StepStats st = sim.step(dt);
    ++steps;
    p_iter_max = std::max(p_iter_max, st.pressure_iterations);
    v_iter_max = std::max(v_iter_max, st.viscosity_iterations);
    const BubbleShape2D b = measure_bubble_2d(sim.grid(), sim.phi(), &sim.velocity());
    if (b.rise_velocity > v_max) v_max = b.rise_velocity, t_v_max = sim.time();
    if (b.circularity < c_min) c_min = b.circularity, t_c_min = sim.time();
    yc_end = b.centroid_y;
    area_drift = std::max(area_drift, std::fabs(b.area / start.area - 1.0));
    if (trace) std::fprintf(trace.get(), "%.6f %.6f %.6f %.6f %.6e\n", sim.time(), b.rise_velocity, b.circularity, b.centroid_y, b.area);
  }
  nlohmann::json j;
  j["case"] = "hysing";
  j["test_case"] = which;
  j["res"] = res;
  j["h"] = 1.0 / res;
  j["scheme"] = scheme_name(sv.advection);
  j["method"] = sv.particle_level_set ? "pls" : "ls";
  j["t_end"] = t_end;
  j["v_max"] = v_max;
  j["t_v_max"] = t_v_max;
  j["c_min"] = c_min;
  j["t_c_min"] = t_c_min;
  j["yc_t3"] = t_end >= 3.0 ? nlohmann::json(yc_end) : nlohmann::json(nullptr);
  j["yc_end"] = yc_end;
  j["area_drift_max"] = area_drift;
  j["steps"] = steps;
  j["pressure_iterations_max"] = p_iter_max;
  j["viscosity_iterations_max"] = v_iter_max;
  if (which == 1) {
    // TP2D reference values (Hysing et al. 2009, Table; validation-data.md §3).
    constexpr double kVmax = 0.2417, kCmin = 0.9013, kYc = 1.0813;
    j["reference"] = {{"source", "TP2D, Hysing et al. 2009"}, {"v_max", kVmax}, {"c_min", kCmin}, {"yc_t3", kYc}};
    j["v_max_rel_error"] = std::fabs(v_max - kVmax) / kVmax;
    j["c_min_rel_error"] = std::fabs(c_min - kCmin) / kCmin;
    if (t_end >= 3.0) j["yc_t3_rel_error"] = std::fabs(yc_end - kYc) / kYc;
  }
  j["seconds"] = watch.seconds();
  return j;
}

nlohmann::json run_still_column(const ValidateOptions& o) {
  Stopwatch watch;
  // Validation-data.md §9: a flat water/air interface at rest must stay at rest.
  const double ratio = o.get_double("ratio", 1000.0, 1.0, 1e5);
  const int res = o.get_int("res", 32, 8, 1024);
  const double t_end = o.get_double("t-end", 1.0, 0.01, 100.0);
  Scene s = validation_slab_scene(1.0f, 1.0f, res);
  s.domain.walls = {WallType::Closed, WallType::Closed, WallType::Closed,
                    WallType::Closed, WallType::Closed, WallType::Closed};
  SolverSettings& sv = s.solver;
  sv.model = FluidModel::TwoPhase;
  sv.density = 1000.0f;
  sv.air_density = float(1000.0 / ratio);
  sv.pressure_tolerance = float(o.get_double("tolerance", 1e-6, 1e-10, 1e-2));
  sv.cfl = 0.5f;
  // The interface 0.3 cells above a cell face: a fractional ghost-fluid theta.
  const float level = 0.5f + 0.3f * s.domain.dx;
  s.water = {Shape::box(Vec3f(-1.0f, -1.0f, -1.0f), Vec3f(2.0f, level, 1.0f))};
  Simulation sim(s);
  auto max_face_speed = [&] {
    double m = 0;
    for (int a = 0; a < 3; ++a) {
      const Array3f& c = sim.velocity()[a];
      m = std::max(m, parallel_max(int64_t(c.count()), [&](int64_t n) { return std::fabs(c[size_t(n)]); }));
    }
    return m;
  };
  const double v0 = sim.water_volume();
  double peak = 0;
  int steps = 0, iter_max = 0;
  while (sim.time() < t_end - 1e-9) {
    const StepStats st = sim.step(std::min(sim.stable_dt(), t_end - sim.time()));
    ++steps;
    iter_max = std::max(iter_max, st.pressure_iterations);
    peak = std::max(peak, max_face_speed());
  }
  nlohmann::json j;
  j["case"] = "still-column";
  j["ratio"] = ratio;
  j["res"] = res;
  j["t_end"] = t_end;
  j["max_velocity"] = max_face_speed();
  j["max_velocity_any_step"] = peak;
  j["target"] = 1e-4;
  j["volume_drift"] = sim.water_volume() / v0 - 1.0;
  j["pressure_tolerance"] = sv.pressure_tolerance;
  j["pressure_iterations_max"] = iter_max;
  j["steps"] = steps;
  j["seconds"] = watch.seconds();
  return j;
}

}  // namespace bubbles
