#include "sim/scene/scene_sections.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <tuple>

namespace bubbles {

namespace {

constexpr const char* kAxis = "xyz";
// A y or z extent counts as whole cells when it is within this many cells of an integer.
constexpr double kWholeCellTolerance = 1e-3;

// Shortest text of v that reads back within `tol` of it (messages and suggestions).
std::string num(double v, double tol = 0.0) {
  if (tol <= 0.0) tol = 1e-6 * std::max(1.0, std::fabs(v));
  for (int p = 3; p <= 17; ++p) {
    std::ostringstream s;
    s.precision(p);
    s << v;
    if (std::fabs(std::strtod(s.str().c_str(), nullptr) - v) <= tol) return s.str();
  }
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

std::string vec_text(const std::array<double, 3>& v) {
  std::string t = "[";  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on "[" + string
  for (int a = 0; a < 3; ++a) t.append(a ? ", " : "").append(num(v[size_t(a)]));
  return t.append("]");
}
std::string vec_text(const Vec3f& v) { return vec_text(std::array<double, 3>{double(v.x), double(v.y), double(v.z)}); }

Vec3f to_vec3f(const std::array<double, 3>& v) { return Vec3f(float(v[0]), float(v[1]), float(v[2])); }

// Distance (m) from point p to the axis-aligned box [lo, hi]; 0 inside.
double point_box_distance(const std::array<double, 3>& p, const Vec3f& lo, const Vec3f& hi) {
  double d2 = 0;
  for (int a = 0; a < 3; ++a) {
    const double c = std::clamp(p[a], double(lo[a]), double(hi[a]));
    d2 += (p[a] - c) * (p[a] - c);
  }
  return std::sqrt(d2);
}

// Distance (m) from the segment p0-p1 to the box: convex along the segment (distance to a
// convex set), so a ternary search on the parameter converges to the minimum.
double segment_box_distance(const std::array<double, 3>& p0, const std::array<double, 3>& p1, const Vec3f& lo,
                            const Vec3f& hi) {
  auto at = [&](double t) {
    return point_box_distance({p0[0] + t * (p1[0] - p0[0]), p0[1] + t * (p1[1] - p0[1]), p0[2] + t * (p1[2] - p0[2])},
                              lo, hi);
  };
  double a = 0, b = 1;
  for (int it = 0; it < 100; ++it) {
    const double m1 = a + (b - a) / 3, m2 = b - (b - a) / 3;
    if (at(m1) < at(m2)) b = m2; else a = m1;
  }
  return std::min({at(0.0), at(1.0), at(0.5 * (a + b))});
}

std::string join(const std::vector<std::string>& items) {
  std::string t;
  for (size_t n = 0; n < items.size(); ++n) t += (n ? ", " : "") + items[n];
  return t;
}

// Fails on `max` unless hi > lo on every axis; `allowed` is the range text for the error.
void require_min_below_max(const CheckedTable& t, const std::array<double, 3>& lo, const std::array<double, 3>& hi,
                           const std::string& suffix, const std::string& allowed) {
  for (int a = 0; a < 3; ++a)
    if (!(hi[a] > lo[a]))
      t.fail("max",
             std::string("max.") + kAxis[a] + " = " + num(hi[a]) + " m is not greater than min." + kAxis[a] + " = " +
                 num(lo[a]) + " m" + suffix,
             allowed);
}

// Reads the start / end keys (s) of a [[source]] or [[emitter]]: end must be after start.
std::pair<float, float> read_time_window(const CheckedTable& t) {
  const double start = t.number("start"), end = t.number("end");
  if (!(end > start))
    t.fail("end", "end = " + num(end) + " s is not after start = " + num(start) + " s",
           "> start (" + num(start) + " s), or inf");
  return {float(start), float(end)};
}

// Reads one [[water]] / [[air]] / [[source]] / [[obstacle]] shape: the keys its kind needs, no
// others, positive sizes, and overlapping the (already built) domain.
Shape read_shape(const CheckedTable& t, const DomainDesc& domain) {
  const std::string& kind = t.text("shape");
  std::vector<std::string> needed;
  if (kind == "box") needed = {"min", "max"};
  else if (kind == "sphere") needed = {"center", "radius"};
  else needed = {"a", "b", "radius"};

  for (const char* key : {"min", "max", "center", "radius", "a", "b"}) {
    const bool need = std::find(needed.begin(), needed.end(), key) != needed.end();
    if (t.present(key) && !need)
      t.fail(key, "is not a key of shape \"" + kind + "\"", "keys of a " + kind + ": shape, " + join(needed));
    if (!t.present(key) && need) t.fail(key, "is required for shape \"" + kind + "\"");
  }

  Shape s;
  const char* where_key = "min";  // the key that places the shape
  double gap = 0;  // distance (m) from the shape to the domain box; >= 0: outside (touching counts)
  const Vec3f dlo = domain.min, dhi = domain.max;
  if (kind == "box") {
    const auto lo = t.vec3("min"), hi = t.vec3("max");
    require_min_below_max(t, lo, hi, " (a box needs a positive size)",
                          "each component > the same component of " + t.path() + ".min");
    s = Shape::box(to_vec3f(lo), to_vec3f(hi));
    where_key = "min";
    bool overlap = true;
    for (int a = 0; a < 3; ++a) overlap = overlap && lo[a] < double(dhi[a]) && hi[a] > double(dlo[a]);
    gap = overlap ? -1.0 : 1.0;
  } else if (kind == "sphere") {
    const auto c = t.vec3("center");
    const double r = t.number("radius");
    s = Shape::sphere(to_vec3f(c), float(r));
    where_key = "center";
    gap = point_box_distance(c, dlo, dhi) - r;
  } else {
    const auto p0 = t.vec3("a"), p1 = t.vec3("b");
    const double r = t.number("radius");
    s = Shape::capsule(to_vec3f(p0), to_vec3f(p1), float(r));
    where_key = "a";
    gap = segment_box_distance(p0, p1, dlo, dhi) - r;
  }
  if (gap >= 0.0)
    t.fail(where_key, "the " + kind + " lies entirely outside the domain",
           "a shape that overlaps the domain box " + vec_text(dlo) + " to " + vec_text(dhi) + " m");
  return s;
}

}  // namespace

Vec3i derive_resolution(const std::array<double, 3>& extent, int64_t cells, bool slab) {
  const double dx = extent[0] / double(cells);
  auto axis_cells = [&](double len) {
    const double n = std::round(len / dx);
    return n >= double(INT_MAX) ? INT_MAX : int(n);
  };
  return Vec3i(int(cells), axis_cells(extent[1]), slab ? 1 : axis_cells(extent[2]));
}

bool whole_cells(double length, double dx) {
  const double n = length / dx;
  return std::fabs(n - std::round(n)) <= kWholeCellTolerance;
}

void apply_scene_section(const CheckedTable& t, Scene& scene) {
  if (t.present("name")) scene.name = t.text("name");
  scene.seed = uint64_t(t.integer("seed"));
}

void apply_domain_section(const CheckedTable& t, Scene& scene) {
  const auto lo = t.vec3("min"), hi = t.vec3("max");
  require_min_below_max(t, lo, hi, "", "each component > the same component of domain.min");

  const int64_t cells = t.integer("cells");
  const bool slab = t.boolean("slab");
  const std::array<double, 3> extent{hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
  const double dx = extent[0] / double(cells);
  const Vec3i res = derive_resolution(extent, cells, slab);

  // The y and z extents must be whole cells of the cubic dx set by x.
  for (int a = 1; a < (slab ? 2 : 3); ++a) {
    const double n = extent[a] / dx;
    const std::string ax(1, kAxis[a]);
    const std::string what = "max." + ax + " - min." + ax + " = " + num(extent[a]) + " m";
    const double tol = 1e-4 * dx;  // suggestions printed well within the whole-cell tolerance
    if (std::round(n) < 1.0)
      t.fail("max", what + " is less than one cell (dx = " + num(dx) + " m)",
             "max." + ax + " >= " + num(lo[a] + dx, tol) + " (at least one cell of dx from min." + ax + ")");
    if (!whole_cells(extent[a], dx)) {
      const double below = std::floor(n), above = std::ceil(n);
      std::string use = "max." + ax + " = ";
      if (below >= 1.0) use += num(lo[a] + below * dx, tol) + " or ";
      use += num(lo[a] + above * dx, tol);
      t.fail("max",
             what + " is " + num(n) + " cells of dx = " + num(dx) +
                 " m (dx = (max.x - min.x) / cells); it must be a whole number of cells",
             use + " (whole cells from min." + ax + "), or another domain.cells");
    }
  }
  // Grid size (cell count and memory) is checked by the loader once [solver] is known.

  // Walls: -x, +x, -y, +y, -z, +z, in the order of the schema's keys.
  const CheckedTable& w = t.table("walls");
  static const char* names[6] = {"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"};
  DomainDesc& d = scene.domain;
  for (int n = 0; n < 6; ++n) {
    const std::string& kind = w.text(names[n]);
    d.walls[size_t(n)] = kind == "open" ? WallType::Open : (kind == "no-slip" ? WallType::NoSlip : WallType::Closed);
  }
  if (slab)
    for (int n = 4; n < 6; ++n)
      if (!wall_is_solid(d.walls[size_t(n)]))
        w.fail(names[n], "must be a solid wall in a slab (domain.slab = true), not \"open\"",
               "\"closed\" or \"no-slip\" when domain.slab = true");

  d.res = res;
  d.dx = float(dx);
  // max follows from whole cells so that max - min == res * dx holds exactly as stated.
  double zlo = lo[2];
  if (slab) zlo = 0.5 * (lo[2] + hi[2]) - 0.5 * dx;
  const std::array<double, 3> origin{lo[0], lo[1], zlo};
  for (int a = 0; a < 3; ++a) {
    d.min[a] = float(origin[size_t(a)]);
    d.max[a] = float(origin[size_t(a)] + double(res[a]) * dx);
  }
}

void apply_physics_section(const CheckedTable& t, Scene& scene) {
  SolverSettings& s = scene.solver;
  scene.gravity = to_vec3f(t.vec3("gravity"));
  s.model = t.text("model") == "two-phase" ? FluidModel::TwoPhase : FluidModel::FreeSurface;
  const double rho = t.number("density"), rho_air = t.number("air_density");
  // The two-phase model needs air lighter than water (the free-surface model ignores air_density).
  // Blame the key the file wrote: air_density when present, else density.
  // Compared as the floats the solver will use.
  if (s.model == FluidModel::TwoPhase && !(float(rho_air) < float(rho))) {
    const std::string values = "air_density = " + format_number(rho_air) + " kg/m^3" +
                               (t.present("air_density") ? "" : " (default)") + " is not less than density = " +
                               format_number(rho) + " kg/m^3" + (t.present("density") ? "" : " (default)") +
                               "; the two-phase model needs air lighter than water";
    if (t.present("air_density") || !t.present("density"))
      t.fail("air_density", values, "> 0 and < density (" + format_number(rho) + " kg/m^3) when model = \"two-phase\"");
    const double rho_max = find_key(t.spec(), "density")->range.hi;
    t.fail("density", values,
           "> air_density (" + format_number(rho_air) + " kg/m^3) and <= " + format_number(rho_max) +
               " kg/m^3 when model = \"two-phase\"");
  }
  s.density = float(rho);
  s.air_density = float(rho_air);
  s.viscosity = float(t.number("viscosity"));
  s.air_viscosity = float(t.number("air_viscosity"));
  s.surface_tension = float(t.number("surface_tension"));
}

void apply_solver_section(const CheckedTable& t, Scene& scene) {
  SolverSettings& s = scene.solver;
  s.cfl = float(t.number("cfl"));
  s.max_dt = float(t.number("max_dt"));
  s.advection = t.text("advection") == "maccormack" ? AdvectionScheme::MacCormack : AdvectionScheme::SemiLagrangian;
  s.pressure_tolerance = float(t.number("pressure_tolerance"));
  s.pressure_max_iterations = int(t.integer("pressure_max_iterations"));
  s.particle_level_set = t.boolean("particle_level_set");
  s.pls_particles_per_cell = int(t.integer("pls_particles_per_cell"));
  s.reinit_every = int(t.integer("reinit_every"));
  s.extrapolation_layers = int(t.integer("extrapolation_layers"));
  s.volume_correction = t.boolean("volume_correction");
}

void apply_output_section(const CheckedTable& t, Scene& scene) {
  scene.output.frames = int(t.integer("frames"));
  scene.output.fps = float(t.number("fps"));
  scene.output.write_vdb = t.boolean("write_vdb");
  scene.output.checkpoint_every = int(t.integer("checkpoint_every"));
}

void apply_water_section(const CheckedTable& t, Scene& scene) { scene.water.push_back(read_shape(t, scene.domain)); }

void apply_air_section(const CheckedTable& t, Scene& scene) { scene.air.push_back(read_shape(t, scene.domain)); }

void apply_source_section(const CheckedTable& t, Scene& scene) {
  Source src;
  src.region = read_shape(t, scene.domain);
  src.velocity = to_vec3f(t.vec3("velocity"));
  std::tie(src.start, src.end) = read_time_window(t);
  scene.sources.push_back(src);
}

void apply_obstacle_section(const CheckedTable& t, Scene& scene) {
  scene.obstacles.push_back(read_shape(t, scene.domain));
}

namespace {

// Emitted radii are sub-grid bubbles: between these multiples of dx (the paper uses 0.3 to
// 0.8, section 5; larger bubbles belong to the grid's level set).
constexpr double kRadiusMinCells = 0.01, kRadiusMaxCells = 2.0;

// Reads the radius pair (min_key, max_key) of t, falling back to (def_min, def_max) when
// absent, and checks 0.01 dx <= r_min <= r_max <= 2 dx.
std::pair<float, float> read_radii(const CheckedTable& t, double def_min, double def_max, double dx) {
  const double r0 = t.present("radius_min") ? t.number("radius_min") : def_min;
  const double r1 = t.present("radius_max") ? t.number("radius_max") : def_max;
  const std::string range = num(kRadiusMinCells * dx) + " to " + num(kRadiusMaxCells * dx) + " m (" +
                            num(kRadiusMinCells) + " to " + num(kRadiusMaxCells) + " dx, dx = " + num(dx) + " m)";
  for (const char* key : {"radius_min", "radius_max"}) {
    const double r = std::string(key) == "radius_min" ? r0 : r1;
    if (r < kRadiusMinCells * dx * (1 - 1e-6) || r > kRadiusMaxCells * dx * (1 + 1e-6))
      t.fail(key, std::string(key) + " = " + num(r) + " m" + (t.present(key) ? "" : " (default)") +
                      " is outside the sub-grid bubble range",
             range);
  }
  if (!(r1 >= r0))
    t.fail(t.present("radius_max") ? "radius_max" : "radius_min",
           "radius_max = " + num(r1) + " m is less than radius_min = " + num(r0) + " m", "radius_max >= radius_min");
  return {float(r0), float(r1)};
}

}  // namespace

void apply_bubbles_section(const CheckedTable& t, Scene& scene) {
  BubbleScene& b = scene.bubbles;
  bool written = false;
  for (const KeySpec& k : t.spec().keys) written = written || t.present(k.name);
  b.enabled = t.present("enabled") ? t.boolean("enabled") : written;
  const double dx = scene.domain.dx;
  std::tie(b.radius_min, b.radius_max) = read_radii(t, 0.3 * dx, 0.8 * dx, dx);
  b.escaped_air = t.boolean("escaped_air");
  b.max_reaction_accel = float(t.number("max_reaction_accel"));

  BubbleSystemSettings& s = b.system;
  s.seed = scene.seed;
  s.max_bubbles = size_t(t.integer("max_bubbles"));
  s.cfl = float(t.number("cfl"));
  s.min_substeps = int(t.integer("min_substeps"));
  s.max_substeps = int(t.integer("max_substeps"));
  if (s.max_substeps < s.min_substeps)
    t.fail("max_substeps",
           "max_substeps = " + std::to_string(s.max_substeps) + " is less than min_substeps = " +
               std::to_string(s.min_substeps),
           ">= min_substeps (" + std::to_string(s.min_substeps) + ")");

  BubblePreset& p = s.preset;
  p = BubblePreset::physical(t.text("water") == "clean" ? WaterKind::kClean : WaterKind::kContaminated);
  p.fluid.rho_w = scene.solver.density;
  p.fluid.rho_a = scene.solver.air_density;
  p.fluid.gravity = scene.gravity;
  p.fluid.mu_w = t.number("water_viscosity");
  p.fluid.sigma = t.number("surface_tension");
  const std::string& drag = t.text("drag");
  p.drag_on = drag != "off";
  p.drag_law = drag == "constant" ? DragLaw::kConstant : DragLaw::kTomiyama;
  p.shape_drag = t.text("shape_drag") == "tomiyama" ? ShapeDrag::kTomiyama : ShapeDrag::kGrace;
  p.drag_k = float(t.number("drag_k"));
  if (drag == "constant" && !(p.drag_k > 0.0f))
    t.fail("drag_k", "drag = \"constant\" needs drag_k > 0 (got " + num(p.drag_k) + ")", "> 0 kg/m^3");
  p.lift_on = t.boolean("lift");
  p.lift_cl = float(t.number("lift_coefficient"));
  p.added_mass_cm = float(t.number("added_mass"));
  const std::string& buoy = t.text("buoyancy");
  p.buoyancy_on = buoy != "off";
  p.buoyancy_mode = buoy == "terminal" ? BuoyancyMode::kTerminal : BuoyancyMode::kVolume;
  p.terminal_model = t.text("terminal_model") == "linear" ? TerminalModel::kLinear : TerminalModel::kDragLaw;
  p.terminal_slope = float(t.number("terminal_slope"));
  p.terminal_rate = float(t.number("terminal_rate"));
  p.disturbance_on = t.boolean("disturbance");
  p.disturbance_accel = float(t.number("disturbance_accel"));
  if (p.buoyancy_on && !(length(p.fluid.gravity) > 0.0f))
    t.fail("buoyancy", "buoyancy = \"" + buoy + "\" needs gravity, but [physics] gravity is zero",
           "\"off\" when gravity = [0, 0, 0]");
  if (!(p.added_mass_cm > 0.0f) && !(p.fluid.rho_a > 0.0))
    t.fail("added_mass", "added_mass = 0 leaves the bubbles with no inertia", "> 0");

  SphForceParams& sp = s.sph;
  sp.support_scale = float(t.number("support_scale"));
  sp.pressure_on = t.boolean("pressure");
  sp.pressure_k = float(t.number("pressure_k"));
  sp.cohesion_on = t.boolean("cohesion");
  sp.cohesion_k = float(t.number("cohesion_k"));
  sp.vorticity_on = t.boolean("vorticity_confinement");
  sp.vorticity_eps = float(t.number("vorticity_epsilon"));
  sp.max_neighbors = int(t.integer("max_neighbors"));
  s.max_slip_speed = float(t.number("max_slip_speed"));
  s.water_feedback = t.boolean("water_feedback");
  s.self_induced_correction = t.boolean("self_induced_correction");
}

void apply_emitter_section(const CheckedTable& t, Scene& scene) {
  const auto lo = t.vec3("min"), hi = t.vec3("max");
  require_min_below_max(t, lo, hi, "", "each component > the same component of " + t.path() + ".min");
  const DomainDesc& d = scene.domain;
  for (int a = 0; a < 3; ++a)
    if (!(lo[a] < double(d.max[a]) && hi[a] > double(d.min[a])))
      t.fail("min", "the emitter box lies entirely outside the domain",
             "a box that overlaps the domain box " + vec_text(d.min) + " to " + vec_text(d.max) + " m");
  BubbleEmitter e;
  // Positions are kept inside the domain (the driver clamps them too).
  for (int a = 0; a < 3; ++a) {
    e.lo[a] = float(std::max(lo[a], double(d.min[a])));
    e.hi[a] = float(std::min(hi[a], double(d.max[a])));
  }
  e.rate = float(t.number("rate"));
  std::tie(e.r_min, e.r_max) = read_radii(t, scene.bubbles.radius_min, scene.bubbles.radius_max, d.dx);
  e.velocity = to_vec3f(t.vec3("velocity"));
  std::tie(e.start, e.end) = read_time_window(t);
  scene.bubbles.system.emitters.push_back(e);
}

namespace {

constexpr double kPi = 3.14159265358979323846;

std::array<double, 3> to_array(const Vec3f& v) { return {double(v.x), double(v.y), double(v.z)}; }

// Largest edge (m) of the domain box: the bound on still-frame bubble radii.
double largest_extent(const DomainDesc& d) {
  return std::max({double(d.max.x - d.min.x), double(d.max.y - d.min.y), double(d.max.z - d.min.z)});
}

// |a x b| / (|a| |b|): the sine of the angle between two non-zero vectors.
double sine_between(const Vec3f& a, const Vec3f& b) {
  const std::array<double, 3> x = to_array(a), y = to_array(b);
  const double c0 = x[1] * y[2] - x[2] * y[1], c1 = x[2] * y[0] - x[0] * y[2], c2 = x[0] * y[1] - x[1] * y[0];
  const double la = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
  const double lb = std::sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]);
  return std::sqrt(c0 * c0 + c1 * c1 + c2 * c2) / (la * lb);
}

// Below this sine, two directions count as parallel (0.06 degrees).
constexpr double kParallelSine = 1e-3;

// Enabled flag of a section that is on when written: `enabled` when given, else whether
// the table is in the file.
bool enabled_when_written(const CheckedTable& t) { return t.present("enabled") ? t.boolean("enabled") : t.written(); }

// The auto-framed view direction (from the target towards the eye): 15 degrees above +z.
constexpr double kAutoElevationDeg = 15.0;
// Fraction of the field of view the domain box fills when auto-framed.
constexpr double kAutoFill = 0.95;

Vec3f auto_view_back() {
  const double e = kAutoElevationDeg * kPi / 180.0;
  return Vec3f(0.0f, float(std::sin(e)), float(std::cos(e)));
}

}  // namespace

void auto_frame_camera(CameraSettings& camera, const Vec3f& lo, const Vec3f& hi, const Vec3f& target) {
  // Camera basis: w from the target towards the eye, r to the right, u up (right-handed).
  const Vec3f w = auto_view_back();
  const Vec3f r = normalize(cross(camera.up, w));
  const Vec3f u = cross(w, r);
  const double ty = kAutoFill * std::tan(0.5 * double(camera.fov_y_deg) * kPi / 180.0);
  const double tx = ty * double(camera.width) / double(camera.height);
  // A corner at (x, y, z) in that basis, relative to the target, is seen at depth D - z
  // from an eye at distance D: inside the frame when |y| <= (D - z) ty and |x| <= (D - z) tx.
  double dist = 0.0;
  for (int c = 0; c < 8; ++c) {
    const Vec3f p((c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z);
    const Vec3f q = p - target;
    const double x = dot(q, r), y = dot(q, u), z = dot(q, w);
    dist = std::max({dist, z + std::fabs(y) / ty, z + std::fabs(x) / tx});
  }
  camera.target = target;
  camera.eye = target + w * float(dist);
}

void apply_render_section(const CheckedTable& t, Scene& scene) {
  RenderSettings& r = scene.render;
  r.enabled = enabled_when_written(t);
  r.camera.width = int(t.integer("width"));
  r.camera.height = int(t.integer("height"));
  const int64_t pixels = int64_t(r.camera.width) * r.camera.height;
  if (pixels > kMaxRenderPixels)
    t.fail(t.present("height") || !t.present("width") ? "height" : "width",
           "width * height = " + std::to_string(r.camera.width) + " * " + std::to_string(r.camera.height) + " = " +
               std::to_string(pixels) + " pixels is more than an image may have",
           "width * height <= " + std::to_string(kMaxRenderPixels) + " pixels (64 Mpixel)");
  r.spp = int(t.integer("spp"));
  r.max_depth = int(t.integer("max_depth"));
  r.rr_depth = int(t.integer("rr_depth"));
  r.seed = scene.seed;
  r.exposure = float(t.number("exposure"));
  r.bubble_radius_scale = float(t.number("bubble_radius_scale"));
  r.tile_size = int(t.integer("tile_size"));
  WaterLook& w = r.water;
  w.ior = float(t.number("ior"));
  w.bubble_ior = t.present("bubble_ior") ? float(t.number("bubble_ior")) : w.ior;
  w.absorption = to_vec3f(t.vec3("absorption"));
  w.absorption_scale = float(t.number("absorption_scale"));
  w.roughness = float(t.number("roughness"));
  w.bubble_roughness = float(t.number("bubble_roughness"));
  scene.still.obstacles = t.boolean("obstacles");
}

void apply_camera_section(const CheckedTable& t, Scene& scene) {
  CameraSettings& c = scene.render.camera;
  const DomainDesc& d = scene.domain;
  c.up = to_vec3f(t.vec3("up"));
  c.fov_y_deg = float(t.number("fov"));
  if (!(length(c.up) > 0.0f)) t.fail("up", "up = [0, 0, 0] has no direction", "a non-zero [x, y, z]");
  const Vec3f target = t.present("target") ? to_vec3f(t.vec3("target")) : (d.min + d.max) * 0.5f;
  if (t.present("eye")) {
    c.eye = to_vec3f(t.vec3("eye"));
    c.target = target;
  } else {
    if (sine_between(c.up, auto_view_back()) < kParallelSine)
      t.fail("up", "up = " + vec_text(c.up) + " is parallel to the auto-framed view direction " +
                       vec_text(-auto_view_back()),
             "a direction not parallel to " + vec_text(-auto_view_back()) + " (or give camera.eye)");
    auto_frame_camera(c, d.min, d.max, target);
  }
  const Vec3f view = c.target - c.eye;
  if (!(length(view) > 0.0f))
    t.fail("eye", "eye = " + vec_text(c.eye) + " m is the same point as target = " + vec_text(c.target) + " m",
           "a point other than camera.target " + vec_text(c.target) + " m");
  if (sine_between(c.up, view) < kParallelSine)
    t.fail("up", "up = " + vec_text(c.up) + " is parallel to the view direction target - eye = " + vec_text(view),
           "a direction not parallel to target - eye = " + vec_text(view));
}

void apply_environment_section(const CheckedTable& t, Scene& scene) {
  EnvironmentSettings& e = scene.render.environment;
  const std::string& kind = t.text("kind");
  e.kind = kind == "hdr" ? EnvironmentSettings::Kind::Hdr
                         : (kind == "uniform" ? EnvironmentSettings::Kind::Uniform : EnvironmentSettings::Kind::Sky);
  e.color = to_vec3f(t.vec3("color"));
  e.intensity = float(t.number("intensity"));
  e.rotation_deg = float(t.number("rotation"));
  e.sky_zenith = to_vec3f(t.vec3("zenith"));
  e.sky_horizon = to_vec3f(t.vec3("horizon"));
  e.ground = to_vec3f(t.vec3("ground"));
  e.sun_direction = to_vec3f(t.vec3("sun_direction"));
  e.sun_angular_radius_deg = float(t.number("sun_angular_radius"));
  e.sun_radiance = to_vec3f(t.vec3("sun_radiance"));
  if (e.sun_angular_radius_deg > 0.0f && !(length(e.sun_direction) > 0.0f))
    t.fail("sun_direction", "sun_direction = [0, 0, 0] has no direction, but sun_angular_radius > 0",
           "a non-zero [x, y, z], or sun_angular_radius = 0 (no sun)");
  const std::string allowed_file = "a path to an existing image file, relative to the scene file's folder";
  if (kind != "hdr") {
    if (t.present("file"))
      t.fail("file", "is only used with kind = \"hdr\", not kind = \"" + kind + "\"",
             "absent unless kind = \"hdr\"");
    e.hdr_path.clear();
    return;
  }
  if (!t.present("file")) t.fail("file", "is required with kind = \"hdr\"", allowed_file);
  const std::filesystem::path p = std::filesystem::path(scene.source_file).parent_path() / t.text("file");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(p, ec))
    t.fail("file", "no such image file: " + p.lexically_normal().string(), allowed_file);
  e.hdr_path = p.lexically_normal().string();
}

void apply_light_section(const CheckedTable& t, Scene& scene) {
  AreaLightSettings& l = scene.render.area_light;
  l.enabled = enabled_when_written(t);
  l.corner = to_vec3f(t.vec3("corner"));
  l.edge_u = to_vec3f(t.vec3("edge_u"));
  l.edge_v = to_vec3f(t.vec3("edge_v"));
  l.radiance = to_vec3f(t.vec3("radiance"));
  for (const char* key : {"edge_u", "edge_v"})
    if (!(length(to_vec3f(t.vec3(key))) > 0.0f))
      t.fail(key, std::string(key) + " = [0, 0, 0] is not an edge", "a non-zero [x, y, z] m");
  if (sine_between(l.edge_u, l.edge_v) < kParallelSine)
    t.fail("edge_v", "edge_v = " + vec_text(l.edge_v) + " m is parallel to edge_u = " + vec_text(l.edge_u) +
                         " m: the light has no area",
           "a vector not parallel to edge_u " + vec_text(l.edge_u) + " m");
}

void apply_floor_section(const CheckedTable& t, Scene& scene) {
  StillFrameSettings& s = scene.still;
  const DomainDesc& d = scene.domain;
  s.floor = enabled_when_written(t);
  const double y = t.present("y") ? t.number("y") : double(d.min.y);
  if (float(y) > d.min.y)
    t.fail("y", "y = " + num(y) + " m is above the domain's bottom min.y = " + num(d.min.y) + " m",
           "<= domain min.y (" + num(d.min.y) + " m): the floor lies under the domain");
  s.floor_y = float(y);
  s.floor_albedo = to_vec3f(t.vec3("albedo"));
  s.floor_checker = t.boolean("checker");
  s.floor_checker_size = float(t.number("checker_size"));
}

namespace {

// Fails on `key` when radius r (m) exceeds the domain's largest extent.
void require_radius_within_domain(const CheckedTable& t, const char* key, double r, const DomainDesc& d) {
  const double big = largest_extent(d);
  if (r > big)
    t.fail(key, std::string(key) + " = " + num(r) + " m is larger than the domain (largest extent " + num(big) + " m)",
           "> 0 and <= " + num(big) + " m (the domain's largest extent)");
}

}  // namespace

void apply_bubble_section(const CheckedTable& t, Scene& scene) {
  StillBubble b;
  b.center = to_vec3f(t.vec3("center"));
  const double r = t.number("radius");
  require_radius_within_domain(t, "radius", r, scene.domain);
  b.radius = float(r);
  scene.still.bubbles.push_back(b);
}

void apply_bubble_cloud_section(const CheckedTable& t, Scene& scene) {
  const auto lo = t.vec3("min"), hi = t.vec3("max");
  require_min_below_max(t, lo, hi, " (a bubble cloud needs a box of positive size)",
                        "each component > the same component of " + t.path() + ".min");
  StillBubbleCloud c;
  c.min = to_vec3f(lo);
  c.max = to_vec3f(hi);
  c.count = t.integer("count");
  const double r0 = t.number("radius_min"), r1 = t.number("radius_max");
  if (!(r1 >= r0))
    t.fail("radius_max", "radius_max = " + num(r1) + " m is less than radius_min = " + num(r0) + " m",
           ">= radius_min (" + num(r0) + " m)");
  require_radius_within_domain(t, "radius_max", r1, scene.domain);
  c.radius_min = float(r0);
  c.radius_max = float(r1);
  scene.still.clouds.push_back(c);
}

}  // namespace bubbles
