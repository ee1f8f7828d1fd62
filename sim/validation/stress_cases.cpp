// `bubbles validate stress` (issue 8): the hard-case matrix of the coupled solver. Each
// case builds one extreme scene in code (the set-ups of tests/solver/test_bubbles.cpp
// SimulationBubblesHard.* and tests/sph/test_bubble_hard_cases*.cpp, copied, not
// linked), runs the full Simulation (grid + SPH bubbles, two-way coupled) for a fixed
// number of grid steps of stable_dt(), and reports whether it finished, whether any
// non-finite value appeared, the largest kinetic energy and the water volume drift.
// Units SI; y up, gravity -9.81 m/s^2 along y.
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <string>
#include <vector>

#include "sim/core/error.h"
#include "sim/core/rng.h"
#include "sim/core/timer.h"
#include "sim/grid/mac_grid.h"
#include "sim/solver/simulation.h"
#include "sim/sph/bubble_forces.h"
#include "sim/sph/bubble_particles.h"
#include "sim/sph/bubble_system.h"
#include "sim/sph/sph_forces.h"
#include "sim/validation/cases.h"

namespace bubbles {
namespace {

constexpr float kDx = 0.01f;  // m: every case uses 1 cm cells
/// Max |u| (m/s) beyond which a run counts as exploded: where Simulation::advance_frame
/// stops `bubbles run` with a NumericalError.
constexpr double kExplodedSpeed = Simulation::kExplodedSpeed;

/// A 3D tank of nx x ny x nz cells of kDx, closed walls, open top, water from the floor
/// up to `depth` (m), gravity -9.81 m/s^2 along y, SPH bubbles on (physical preset,
/// contaminated water) with the preset's fluid following the solver's densities and
/// gravity, as the scene loader fills it. Escaped air is off (each case adds its bubbles).
/// The set-up of test_bubbles.cpp's bubble_tank.
Scene stress_tank(int nx, int ny, int nz, float depth) {
  Scene s;
  s.name = "stress";
  s.source_file = "<validation>";
  s.seed = 5;
  s.domain.dx = kDx;
  s.domain.res = Vec3i(nx, ny, nz);
  s.domain.min = Vec3f(0.0f);
  s.domain.max = Vec3f(float(nx) * kDx, float(ny) * kDx, float(nz) * kDx);
  s.domain.walls = {WallType::Closed, WallType::Closed, WallType::Closed,
                    WallType::Open,   WallType::Closed, WallType::Closed};
  if (depth > 0.0f) s.water = {Shape::box(Vec3f(-1.0f), Vec3f(s.domain.max.x + 1.0f, depth, s.domain.max.z + 1.0f))};
  s.solver.max_dt = 0.01f;
  s.bubbles.enabled = true;
  s.bubbles.escaped_air = false;
  s.bubbles.radius_min = 0.3f * kDx;
  s.bubbles.radius_max = 0.8f * kDx;
  s.bubbles.system.seed = s.seed;
  return s;
}

/// Fills the bubble preset's fluid from the solver settings (as apply_bubbles_section).
void sync_preset_fluid(Scene& s) {
  FluidProps& f = s.bubbles.system.preset.fluid;
  f.rho_w = s.solver.density;
  f.rho_a = s.solver.air_density;
  f.gravity = s.gravity;
}

/// Adds n bubbles at rest, positions uniform in [lo, hi) (m), radii uniform in [r0, r1)
/// (m), from PCG32 (seed, stream 2) (test_bubbles.cpp's add_random_bubbles).
void add_random_bubbles(Simulation& sim, uint64_t seed, int n, Vec3f lo, Vec3f hi, float r0, float r1) {
  Pcg32 rng(seed, 2);
  for (int k = 0; k < n; ++k)
    sim.bubbles()->add_bubble(Vec3f(rng.uniform(lo.x, hi.x), rng.uniform(lo.y, hi.y), rng.uniform(lo.z, hi.z)),
                              Vec3f{}, rng.uniform(r0, r1));
}

/// One hard case: its scene and the bubbles it starts with.
struct StressSetup {
  Scene scene;
  void (*populate)(Simulation&) = nullptr;  ///< adds the initial bubbles (may be null)
};

/// A registered hard case.
struct StressCase {
  const char* name;
  const char* summary;
  int default_steps;  ///< grid steps when --steps is not given
  StressSetup (*make)();
};

// ---- the cases ---------------------------------------------------------------------------

StressSetup density_ratio_1000() {
  // SimulationBubblesHard.DensityRatioThousandTwoPhase: two-phase, rho_w / rho_a = 1000.
  StressSetup c{stress_tank(12, 20, 12, 0.16f)};
  c.scene.solver.model = FluidModel::TwoPhase;
  c.scene.solver.density = 1000.0f;
  c.scene.solver.air_density = 1.0f;
  sync_preset_fluid(c.scene);
  c.populate = [](Simulation& sim) {
    add_random_bubbles(sim, 8, 30, Vec3f(0.02f, 0.01f, 0.02f), Vec3f(0.1f, 0.05f, 0.1f), 0.003f, 0.008f);
  };
  return c;
}

StressSetup max_cfl() {
  // SimulationBubblesHard.LargestAllowedTimeStep: [solver] cfl and max_dt at the top of
  // their scene ranges (scene_schema.cpp: cfl in (0, 10], max_dt in (0, 1] s) in a tank
  // of still water with 30 bubbles rising through it.
  StressSetup c{stress_tank(12, 20, 12, 0.18f)};
  c.scene.solver.cfl = 10.0f;
  c.scene.solver.max_dt = 1.0f;
  sync_preset_fluid(c.scene);
  c.populate = [](Simulation& sim) {
    add_random_bubbles(sim, 4, 30, Vec3f(0.02f, 0.01f, 0.02f), Vec3f(0.1f, 0.05f, 0.1f), 0.003f, 0.008f);
  };
  return c;
}

StressSetup max_cfl_dam_break() {
  // The same limits on a dam break (water column 0.08 x 0.12 m in a 0.24 m long tank, 30
  // bubbles in the column), where the water moves ~10 cells per step. On this 24-cell
  // grid the level set alone loses several per cent of the water even at cfl 1 (the
  // dambreak case's volume_drift_percent), so the solver's volume correction is on, as a
  // user would run a coarse, fast scene: the case checks that the largest steps stay
  // finite and that the correction holds the volume.
  StressSetup c{stress_tank(24, 16, 8, 0.0f)};
  c.scene.water = {Shape::box(Vec3f(-1.0f), Vec3f(0.08f, 0.12f, 1.0f))};
  c.scene.solver.cfl = 10.0f;
  c.scene.solver.max_dt = 1.0f;
  c.scene.solver.volume_correction = true;
  sync_preset_fluid(c.scene);
  c.populate = [](Simulation& sim) {
    add_random_bubbles(sim, 4, 30, Vec3f(0.01f, 0.01f, 0.01f), Vec3f(0.07f, 0.08f, 0.07f), 0.003f, 0.008f);
  };
  return c;
}

StressSetup crowd_one_cell() {
  // test_bubble_hard_cases_slow.cpp: 100 000 bubbles (radii 0.3-0.8 dx, at rest) uniform
  // in one grid cell, every force on (all_terms_on), here in the full Simulation: cell
  // (3, 1, 3) of an 8 x 8 x 8 tank of still water 7 cells deep. CHOICE: the full
  // Simulation (about 1-2 s per grid step here) rather than the unit test's BubbleSystem
  // over a still grid, so the reactions of the crowd reach the water as in a real run.
  StressSetup c{stress_tank(8, 8, 8, 0.07f)};
  BubbleSystemSettings& b = c.scene.bubbles.system;
  b.max_bubbles = 100000;
  b.sph.cohesion_on = true;
  b.sph.cohesion_k = 1e-9f;
  b.sph.vorticity_on = true;
  b.sph.vorticity_eps = 1e-5f;
  b.preset.disturbance_on = true;
  sync_preset_fluid(c.scene);
  c.populate = [](Simulation& sim) {
    Pcg32 rng(4242);
    const Vec3f lo(3 * kDx, 1 * kDx, 3 * kDx);
    for (int n = 0; n < 100000; ++n)
      sim.bubbles()->add_bubble(lo + Vec3f(rng.uniform(), rng.uniform(), rng.uniform()) * kDx, Vec3f{},
                                rng.uniform(0.3f, 0.8f) * kDx);
  };
  return c;
}

StressSetup corners_and_obstacles() {
  // SimulationBubblesHard.BubblesInEveryCornerAndAgainstAnObstacle: a closed box full of
  // water with a sphere obstacle; a bubble in each of the 8 corners thrown at the walls,
  // 8 more under and against the obstacle.
  StressSetup c{stress_tank(12, 16, 12, 0.16f)};
  c.scene.domain.walls[3] = WallType::Closed;
  c.scene.obstacles = {Shape::sphere(Vec3f(0.06f, 0.08f, 0.06f), 0.025f)};
  sync_preset_fluid(c.scene);
  c.populate = [](Simulation& sim) {
    const float lo = 0.0005f, hi = 0.1195f, top = 0.1595f;
    for (float x : {lo, hi})
      for (float y : {lo, top})
        for (float z : {lo, hi}) sim.bubbles()->add_bubble(Vec3f(x, y, z), Vec3f(0.3f, -0.3f, 0.3f), 0.006f);
    for (int k = 0; k < 8; ++k) {
      const float a = float(k) * 0.785f;
      sim.bubbles()->add_bubble(Vec3f(0.06f + 0.027f * std::cos(a), 0.05f, 0.06f + 0.027f * std::sin(a)), Vec3f{},
                                0.004f);
    }
  };
  return c;
}

StressSetup empty_domain() {
  // No water at all: an emitter (200 bubbles/s) and 10 added bubbles, all in air; they
  // pop at their first move. The grid has no fluid cell to project.
  StressSetup c{stress_tank(12, 12, 12, 0.0f)};
  c.scene.bubbles.system.emitters.push_back(
      BubbleEmitter{Vec3f(0.02f, 0.005f, 0.02f), Vec3f(0.1f, 0.03f, 0.1f), 200.0f, 0.003f, 0.008f, Vec3f{}, 0.0f, 1e9f});
  sync_preset_fluid(c.scene);
  c.populate = [](Simulation& sim) {
    add_random_bubbles(sim, 11, 10, Vec3f(0.02f), Vec3f(0.1f), 0.003f, 0.008f);
  };
  return c;
}

StressSetup full_of_water() {
  // A closed box (lid on) entirely water; 60 bubbles rise and pile up under the lid, where
  // nothing can pop them.
  StressSetup c{stress_tank(12, 12, 12, 1.0f)};
  c.scene.domain.walls[3] = WallType::Closed;
  sync_preset_fluid(c.scene);
  c.populate = [](Simulation& sim) {
    add_random_bubbles(sim, 12, 60, Vec3f(0.01f), Vec3f(0.11f), 0.003f, 0.008f);
  };
  return c;
}

StressSetup strong_cohesion() {
  // SimulationBubblesHard.CohesionTenTimesTooStrong: cohesion_k ten times the value that
  // balances the SPH pressure of a pair of 5 mm bubbles at 1.5 r; 60 such bubbles.
  StressSetup c{stress_tank(12, 20, 12, 0.18f)};
  SphForceParams& sp = c.scene.bubbles.system.sph;
  const float r = 0.005f;
  sp.cohesion_on = true;
  sp.cohesion_k = float(10.0 * cohesion_k_for_balance(r, mass_for_radius(r, 1.2f), 1.5 * r, sp));
  sync_preset_fluid(c.scene);
  c.populate = [](Simulation& sim) {
    add_random_bubbles(sim, 6, 60, Vec3f(0.03f, 0.02f, 0.03f), Vec3f(0.09f, 0.06f, 0.09f), 0.005f, 0.005f);
  };
  return c;
}

/// 40 bubbles of radius r_cells * dx, at random positions in the water of a 12 x 20 x 12
/// tank 0.18 m deep (SimulationBubblesHard.RadiiAtBothEndsOfTheAllowedRange, one end each).
StressSetup radii_case(float r_cells) {
  StressSetup c{stress_tank(12, 20, 12, 0.18f)};
  c.scene.bubbles.radius_min = c.scene.bubbles.radius_max = r_cells * kDx;
  sync_preset_fluid(c.scene);
  return c;
}

// scene_sections.cpp: radii are allowed in [0.01 dx, 2 dx].
StressSetup tiny_radii() {
  StressSetup c = radii_case(0.01f);
  c.populate = [](Simulation& sim) {
    add_random_bubbles(sim, 9, 40, Vec3f(0.02f), Vec3f(0.1f, 0.08f, 0.1f), 0.01f * kDx, 0.01f * kDx);
  };
  return c;
}

StressSetup large_radii() {
  StressSetup c = radii_case(2.0f);
  c.populate = [](Simulation& sim) {
    add_random_bubbles(sim, 9, 40, Vec3f(0.02f), Vec3f(0.1f, 0.08f, 0.1f), 2.0f * kDx, 2.0f * kDx);
  };
  return c;
}

const std::vector<StressCase>& stress_cases() {
  static const std::vector<StressCase> cases = {
      {"density-ratio-1000", "two-phase tank 12x20x12, rho_w/rho_a = 1000/1, 30 bubbles of 3-8 mm", 48,
       &density_ratio_1000},
      {"max-cfl", "tank 12x20x12 of still water with 30 bubbles, solver cfl = 10 and max_dt = 1 s (top of the scene ranges)",
       16, &max_cfl},
      {"max-cfl-dam-break", "dam break 24x16x8 with 30 bubbles, cfl = 10, max_dt = 1 s, volume correction on", 16,
       &max_cfl_dam_break},
      {"crowd-one-cell", "100000 bubbles started in one cell of an 8x8x8 tank, all SPH terms on, full Simulation", 3,
       &crowd_one_cell},
      {"corners-and-obstacles",
       "closed box 12x16x12 full of water, 8 bubbles in the corners thrown at the walls, 8 against a sphere obstacle",
       48, &corners_and_obstacles},
      {"empty-domain", "12^3 tank without water, an emitter and 10 bubbles in air (they pop at once)", 24, &empty_domain},
      {"full-of-water", "closed 12^3 box entirely water, 60 bubbles piling up under the lid", 48, &full_of_water},
      {"strong-cohesion", "60 bubbles of 5 mm with cohesion_k 10x the pair balance at 1.5 r", 48, &strong_cohesion},
      {"tiny-radii", "40 bubbles of radius 0.01 dx = 0.1 mm (lower end of the allowed range) in a 12x20x12 tank", 48,
       &tiny_radii},
      {"large-radii", "40 bubbles of radius 2 dx = 20 mm (upper end of the allowed range) in a 12x20x12 tank", 48,
       &large_radii},
  };
  return cases;
}

bool all_finite(const Array3f& a) {
  for (size_t n = 0; n < a.count(); ++n)
    if (!std::isfinite(a[n])) return false;
  return true;
}

/// Any non-finite face velocity, level set value, bubble position or velocity.
bool state_has_nan(const Simulation& sim) {
  for (int a = 0; a < 3; ++a)
    if (!all_finite(sim.velocity()[a])) return true;
  if (!all_finite(sim.phi())) return true;
  if (const BubbleSystem* b = sim.bubbles()) {
    const BubbleParticles& p = b->particles();
    for (size_t n = 0; n < p.size(); ++n) {
      const Vec3f x = p.position(n), v = p.velocity(n);
      for (int c = 0; c < 3; ++c)
        if (!std::isfinite(x[c]) || !std::isfinite(v[c])) return true;
    }
  }
  return false;
}

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

/// Runs one case for `steps` grid steps of stable_dt() and measures it.
nlohmann::json run_one(const StressCase& c, int steps) {
  Stopwatch watch;
  nlohmann::json j;
  j["name"] = c.name;
  j["summary"] = c.summary;
  bool finished = false, nan_seen = false;
  double ke_max = 0, v0 = 0, v1 = 0, t = 0, speed_max = 0;
  int taken = 0;
  size_t bubbles_start = 0, bubbles_end = 0;
  std::string error;
  const StressSetup setup = c.make();
  const Vec3i res = setup.scene.domain.res;
  try {
    Simulation sim(setup.scene);
    if (setup.populate) setup.populate(sim);
    bubbles_start = sim.bubbles() ? sim.bubbles()->particles().size() : 0;
    v0 = sim.reference_volume();
    auto sample = [&] {
      nan_seen = nan_seen || state_has_nan(sim);
      const double e = sim.kinetic_energy();
      if (std::isfinite(e)) ke_max = std::max(ke_max, e);
      else nan_seen = true;
    };
    sample();
    try {
      while (taken < steps) {
        sim.step(sim.stable_dt());
        ++taken;
        sample();
        const double speed = sim.max_speed();
        speed_max = std::max(speed_max, speed);
        if (speed > kExplodedSpeed)  // what advance_frame does: the run stops here
          throw NumericalError("velocity exploded (max |u| = " + std::to_string(speed) + " m/s) at step " +
                               std::to_string(taken));
      }
      finished = true;
    } catch (const NumericalError& e) {
      // step() checks velocity and level set for non-finite values and throws.
      error = e.what();
      nan_seen = nan_seen || state_has_nan(sim) || error.find("non-finite") != std::string::npos;
    }
    v1 = sim.water_volume();
    t = sim.time();
    bubbles_end = sim.bubbles() ? sim.bubbles()->particles().size() : 0;
  } catch (const InputError&) {
    throw;  // a bad set-up is a bug of this file, not a result
  } catch (const std::exception& e) {
    error = e.what();
  }
  const double drift = v0 > 0 ? std::fabs(v1 - v0) / v0 * 100.0 : std::numeric_limits<double>::quiet_NaN();
  const bool drift_ok = !(v0 > 0) || drift <= 1.0;
  j["res"] = {res.x, res.y, res.z};
  j["finished"] = finished;
  j["nan_seen"] = nan_seen;
  j["max_kinetic_energy"] = ke_max;
  j["volume_drift_percent"] = finite_or_null(drift);
  j["water_volume_start_m3"] = v0;
  j["water_volume_end_m3"] = v1;
  j["steps"] = taken;
  j["time_s"] = t;
  j["max_speed_m_s"] = speed_max;
  j["bubbles_start"] = bubbles_start;
  j["bubbles_end"] = bubbles_end;
  if (!error.empty()) j["error"] = error;
  j["seconds"] = watch.seconds();
  j["pass"] = finished && !nan_seen && drift_ok;
  return j;
}

}  // namespace

nlohmann::json run_stress(const ValidateOptions& o) {
  Stopwatch watch;
  std::vector<std::string> names;
  for (const StressCase& c : stress_cases()) names.push_back(c.name);
  const std::string only = o.get_choice("case", "", names);
  const int steps = o.get_int("steps", 0, 1, 10000);  // 0: each case's default
  nlohmann::json list = nlohmann::json::array();
  bool pass = true;
  Vec3i res_max(0, 0, 0);
  for (const StressCase& c : stress_cases()) {
    if (!only.empty() && only != c.name) continue;
    nlohmann::json r = run_one(c, steps > 0 ? steps : c.default_steps);
    pass = pass && r["pass"].get<bool>();
    for (int a = 0; a < 3; ++a) res_max[a] = std::max(res_max[a], r["res"][size_t(a)].get<int>());
    list.push_back(std::move(r));
  }
  nlohmann::json j;
  j["case"] = "stress";
  j["res"] = {res_max.x, res_max.y, res_max.z};
  j["cases"] = std::move(list);
  j["pass"] = pass;
  j["seconds"] = watch.seconds();
  return j;
}

}  // namespace bubbles
