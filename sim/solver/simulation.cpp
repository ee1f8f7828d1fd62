#include "sim/solver/simulation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "sim/core/error.h"
#include "sim/core/parallel.h"
#include "sim/grid/advection.h"
#include "sim/grid/extrapolation.h"
#include "sim/grid/pressure_projection.h"
#include "sim/grid/two_phase.h"
#include "sim/grid/viscosity.h"
#include "sim/levelset/level_set.h"
#include "sim/levelset/particle_level_set.h"
#include "sim/levelset/reinitialize.h"
#include "sim/scene/memory_estimate.h"
#include "sim/solver/face_forces.h"
#include "sim/sph/bubble_system.h"
#ifdef BUBBLES_HAVE_VULKAN
#include "sim/solver/device_stepper.h"
#else
namespace bubbles {
class DeviceStepper {};  // never created without the Vulkan backend; complete for unique_ptr
}  // namespace bubbles
#endif

namespace bubbles {
namespace {

constexpr int kBandCells = Simulation::kBandCells;
/// Steps between PLS reseedings (Enright et al. 2002 reseed "periodically"; 20 is theirs).
constexpr int kReseedEvery = 20;
constexpr double kExplodedSpeed = Simulation::kExplodedSpeed;

/// Escaped air particles -> bubble seeds with the same air volume, one per grid cell: the
/// particles of a cell (PLS seeds up to 16 per sign per cell, radii 0.1-0.5 dx) merge
/// into one bubble at their volume-weighted centroid, radius (3 V / 4 pi)^(1/3), split
/// into equal bubbles of at most r_max when larger. This keeps the air volume exact
/// (paper §3: escaped particles become bubbles "with their volume") without flooding a
/// plunging jet's cells with overlapping bubbles. Deterministic: cells in index order,
/// particles of a cell in input order.
std::vector<EscapedParticle> merge_escaped_per_cell(const GridDesc& g, const std::vector<EscapedParticle>& in,
                                                    float r_max) {
  std::vector<std::pair<int64_t, size_t>> keyed;
  keyed.reserve(in.size());
  for (size_t n = 0; n < in.size(); ++n) {
    if (in[n].sign <= 0 || !(in[n].radius > 0.0f)) continue;
    const Vec3f c = (in[n].position - g.origin) / g.dx;
    auto axis = [&](int a) { return std::clamp(int(std::floor(c[a])), 0, g.res[a] - 1); };
    keyed.emplace_back((int64_t(axis(2)) * g.res.y + axis(1)) * g.res.x + axis(0), n);
  }
  std::stable_sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<EscapedParticle> out;
  const double v_max = (4.0 / 3.0) * M_PI * double(r_max) * r_max * r_max;
  for (size_t a = 0; a < keyed.size();) {
    size_t b = a;
    double vol = 0, cx = 0, cy = 0, cz = 0;
    for (; b < keyed.size() && keyed[b].first == keyed[a].first; ++b) {
      const EscapedParticle& e = in[keyed[b].second];
      const double v = (4.0 / 3.0) * M_PI * double(e.radius) * e.radius * e.radius;
      vol += v;
      cx += v * e.position.x;
      cy += v * e.position.y;
      cz += v * e.position.z;
    }
    const int pieces = std::max(1, int(std::ceil(vol / v_max - 1e-9)));
    const float r = float(std::cbrt(3.0 * vol / pieces / (4.0 * M_PI)));
    // Pieces sit around the centroid, spread along x by their radius (still in the cell's
    // neighbourhood; SPH pressure separates them).
    for (int k = 0; k < pieces; ++k) {
      const float off = (float(k) - 0.5f * float(pieces - 1)) * r;
      out.push_back(EscapedParticle{Vec3f(float(cx / vol) + off, float(cy / vol), float(cz / vol)), r, +1});
    }
    a = b;
  }
  return out;
}

}  // namespace

Simulation::Simulation(const Scene& scene, Backend backend)
    : scene_(scene), grid_(scene.domain.grid()), backend_(backend) {
  solids_.walls = scene_.domain.walls;
  solids_.solid.resize(grid_.res, 0);
  if (!scene_.obstacles.empty()) {
    parallel_for_3d(grid_.res, [&](int i, int j, int k) {
      solids_.solid(i, j, k) = union_sdf(scene_.obstacles, grid_.cell_center(i, j, k)) < 0.0f ? 1 : 0;
    });
  }
  phi_.resize(grid_.res);
  const float band = kBandCells * grid_.dx;
  parallel_for_3d(grid_.res, [&](int i, int j, int k) {
    phi_(i, j, k) = clampv(initial_water_sdf(scene_.water, scene_.air, grid_.cell_center(i, j, k)), -band, band);
  });
  extrapolate_into_solids(solids_, phi_, kBandCells);
  {
    // The reference volume is measured on a reinitialised copy: a water box whose faces
    // lie on the domain walls has phi = -dx/2 in the wall cells (distance to the box
    // face), which the smeared Heaviside counts as half air, while after the first
    // reinitialisation those cells are deep water (3 % of air_pocket.toml's water).
    const Array3f start = phi_;
    reinitialize(grid_, phi_, kBandCells);
    extrapolate_into_solids(solids_, phi_, kBandCells);
    initial_volume_ = water_volume();
    phi_ = start;
  }
  vel_.resize(grid_);
  vel_tmp_.resize(grid_);
  vel_scratch_.resize(grid_);
  if (two_phase()) {
    side_vel_.resize(grid_);
    side_out_.resize(grid_);
  }
  external_.resize(grid_);
  for (int a = 0; a < 3; ++a) face_valid_[a].resize(grid_.face_res(a), 0);
  projection_ = std::make_unique<PressureProjection>();
  if (viscosity_solve_on(scene_.solver)) viscosity_ = std::make_unique<ViscositySolver>();
  if (scene_.solver.particle_level_set) {
    PlsParams params;
    // Free surface: air velocity is only extrapolated, so air particles do not correct
    // (Enright et al. 2002 §6). Two-phase: both phases carry real velocity and both
    // particle signs correct the level set (air pockets in water stay resolved).
    params.air_particles_correct = two_phase();
    pls_ = std::make_unique<ParticleLevelSet>(grid_, scene_.solver.pls_particles_per_cell, scene_.seed, params);
    pls_->seed(phi_);
  }
  if (scene_.bubbles.enabled) bubbles_ = std::make_unique<BubbleSystem>(scene_.bubbles.system);
  if (backend_ == Backend::Vulkan) {
#ifdef BUBBLES_HAVE_VULKAN
    device_ = std::make_unique<DeviceStepper>(*this);
#else
    throw InputError("", 0, "--device", "this build has no Vulkan backend", "auto|cpu");
#endif
  }
}

Simulation::~Simulation() = default;

Simulation::DeviceUsage Simulation::take_device_usage() {
  DeviceUsage u;
#ifdef BUBBLES_HAVE_VULKAN
  if (device_) {
    u.phases = device_->take_device_phases();
    u.transfer_bytes = device_->take_transfer_bytes();
  }
#endif
  return u;
}

void Simulation::sync_to_host() {
#ifdef BUBBLES_HAVE_VULKAN
  if (device_) device_->sync_to_host(*this, /*particles=*/true);
#endif
}

const Array3f& Simulation::pressure() const { return projection_->pressure(); }

double Simulation::kinetic_energy() const {
  const double cell = double(grid_.cell_volume()) * double(scene_.solver.density);
  double e = 0;
  for (int k = 0; k < grid_.res.z; ++k)
    for (int j = 0; j < grid_.res.y; ++j)
      for (int i = 0; i < grid_.res.x; ++i) {
        if (!(phi_(i, j, k) < 0.0f) || solids_.cell_solid(i, j, k)) continue;
        const Vec3f u = cell_velocity(vel_, i, j, k);
        e += 0.5 * cell * double(dot(u, u));
      }
  if (bubbles_)
    for (size_t n = 0; n < bubbles_->particles().size(); ++n) {
      const Vec3f v = bubbles_->particles().velocity(n);
      e += 0.5 * double(bubbles_->effective_mass_of(n)) * double(dot(v, v));
    }
  return e;
}

double Simulation::max_speed() const {
  // Cell-centre speed over cells in or next to water (phi < dx).
  const float near = two_phase() ? std::numeric_limits<float>::infinity() : grid_.dx;
  return parallel_max(int64_t(phi_.count()), [&](int64_t n) {
    const int i = int(n % grid_.res.x), j = int((n / grid_.res.x) % grid_.res.y), k = int(n / (int64_t(grid_.res.x) * grid_.res.y));
    if (phi_[size_t(n)] >= near) return 0.0f;
    return length(cell_velocity(vel_, i, j, k));
  });
}

double Simulation::stable_dt() const { return stable_dt_for(max_speed()); }

double Simulation::stable_dt_for(double speed) const {
  // CFL on the advective speed plus sqrt(5 dx |g|), the speed gravity alone gives within
  // a few cells, so the first step from rest is bounded too (as Bridson 2015 suggests).
  const double umax = speed + std::sqrt(5.0 * grid_.dx * double(length(scene_.gravity)));
  double dt = scene_.solver.max_dt;
  if (umax > 0) dt = std::min(dt, double(scene_.solver.cfl) * grid_.dx / umax);
  // Gravity waves, whatever the cfl: the surface moves explicitly (level-set advection)
  // under a pressure that gravity sets, an oscillator of the dispersion relation
  // omega^2 = |g| k, fastest for the shortest wave the grid holds (k = pi / dx). Any
  // explicit oscillator needs omega dt <= 2; past it still water in a tank grows
  // spurious waves and loses volume (measured: 12^3 cm tank, cfl 5 and 10;
  // `bubbles validate stress --case max-cfl`). Below cfl ~2.5 the CFL term is smaller.
  const double g = double(length(scene_.gravity));
  if (g > 0) dt = std::min(dt, 2.0 * std::sqrt(double(grid_.dx) / (M_PI * g)));
  const SolverSettings& sv = scene_.solver;
  if (sv.surface_tension > 0) {
    // Capillary waves (Brackbill, Kothe & Zemach 1992, eq. 61): dt < sqrt(rho_mean dx^3 /
    // (2 pi sigma)), rho_mean = (rho_l + rho_g) / 2; the free surface has rho_g = 0.
    const double rho_sum = double(sv.density) + (two_phase() ? double(sv.air_density) : 0.0);
    const double dx3 = double(grid_.dx) * grid_.dx * grid_.dx;
    dt = std::min(dt, std::sqrt(rho_sum * dx3 / (4.0 * M_PI * double(sv.surface_tension))));
  }
  return dt;
}

void Simulation::apply_sources() {
  const float t = float(time_);
  for (const Source& s : scene_.sources) {
    if (t < s.start || t >= s.end) continue;
    // Water fills the region and its faces take the source velocity.
    parallel_for_3d(grid_.res, [&](int i, int j, int k) {
      phi_(i, j, k) = std::min(phi_(i, j, k), s.region.sdf(grid_.cell_center(i, j, k)));
    });
    for (int a = 0; a < 3; ++a) {
      parallel_for_3d(vel_[a].size(), [&](int i, int j, int k) {
        if (s.region.sdf(grid_.face_center(a, i, j, k)) < 0.0f) vel_[a](i, j, k) = s.velocity[a];
      });
    }
  }
}

void Simulation::advect_two_phase_velocity(float dt) {
  // At a density ratio of 1000 the air next to the interface moves much faster than the
  // water; interpolating across the interface would hand air momentum to water faces
  // (and back), which grows into a blow-up where a bubble meets the surface. Each phase is
  // therefore advected from its own field: the phase's face velocities, extended a few
  // rings across the interface (as the free-surface solver extends water into air), then
  // the result is kept on that phase's faces only. The velocity that carries the fields
  // is the full, divergence-free one (continuous normal velocity). This is the two-field
  // idea of Boyd & Bridson 2012 (MultiFLIP) on a single grid. Measured in
  // docs/design.md ("Velocity advection per phase").
  constexpr int kSideLayers = 3;  // MacCormack's stencil reaches 2 cells beyond the face
  mark_liquid_faces(grid_, phi_, face_liquid_);
  for (int liquid = 1; liquid >= 0; --liquid) {
    side_vel_ = vel_;
    for (int a = 0; a < 3; ++a) {
      side_mask_[a].resize(grid_.face_res(a), 0);
      parallel_for(int64_t(side_mask_[a].count()), [&](int64_t n) {
        side_mask_[a][size_t(n)] = face_liquid_[a][size_t(n)] == liquid ? 1 : 0;
      });
    }
    extrapolate_velocity(side_vel_, side_mask_, kSideLayers);
    enforce_solid_velocity(grid_, solids_, side_vel_);
    // MacCormack reverts to semi-Lagrangian within a cell of the interface, seen from this
    // phase (the extended values there are not this phase's solution, and the
    // error-compensation step would amplify their mismatch): phi for water, -phi for air.
    const Array3f* own = &phi_;
    if (!liquid) {
      phi_scratch_.resize(grid_.res);
      parallel_for(int64_t(phi_.count()), [&](int64_t n) { phi_scratch_[size_t(n)] = -phi_[size_t(n)]; });
      own = &phi_scratch_;
    }
    advect_velocity(grid_, vel_, dt, scene_.solver.advection, side_vel_, side_out_, vel_scratch_, own);
    // Keep the result on this phase's faces (side_mask_ now also holds the extended ones).
    for (int a = 0; a < 3; ++a)
      parallel_for(int64_t(vel_tmp_[a].count()), [&](int64_t n) {
        if (face_liquid_[a][size_t(n)] == liquid) vel_tmp_[a][size_t(n)] = side_out_[a][size_t(n)];
      });
  }
}

StepStats Simulation::step(double dt_in) {
  const float dt = float(dt_in);
  StepStats st;
  st.dt = dt_in;
#ifdef BUBBLES_HAVE_VULKAN
  if (device_) {
    device_->step(*this, dt, st);  // checks finiteness on the device
    time_ += dt_in;
    ++steps_;
    return st;
  }
#endif
  check_finite("velocity");
  if (bubbles_) {
    ScopedPhase p(phases_, "bubbles");
    advance_bubbles(dt, st);
  }
  {
    ScopedPhase p(phases_, "advect");
    phase_advect(dt);
  }
  {
    ScopedPhase p(phases_, "forces");
    phase_forces(dt, st);
  }
  if (viscosity_) {
    ScopedPhase p(phases_, "viscosity");
    phase_viscosity(dt, st);
  }
  {
    ScopedPhase p(phases_, "project");
    phase_project(dt, st);
  }
  {
    ScopedPhase p(phases_, "extrapolate");
    phase_extrapolate();
  }
  {
    ScopedPhase p(phases_, "levelset");
    phase_levelset(dt);
  }
  {
    ScopedPhase p(phases_, "reinit");
    phase_reinit();
  }
  if (scene_.solver.volume_correction) correct_volume();
  check_finite("level set");
  time_ += dt_in;
  ++steps_;
  return st;
}

void Simulation::phase_advect(float dt) {
  // Eq. (1), (u·∇)u term: the divergence-free, extrapolated velocity of the last step
  // advects itself. This comes before the forces: advecting with u + g dt moves the
  // velocity field downwards relative to the surface (which moves with the projected
  // field) and pumps energy into surface waves (docs/design.md, "Step order").
  // MacCormack reverts to semi-Lagrangian next to the surface, where its stencil would
  // read extrapolated velocities: the free surface's air, or (two-phase) the other
  // phase's extension.
  if (two_phase()) advect_two_phase_velocity(dt);
  else advect_velocity(grid_, vel_, dt, scene_.solver.advection, vel_, vel_tmp_, vel_scratch_, &phi_);
  std::swap(vel_, vel_tmp_);
  enforce_solid_velocity(grid_, solids_, vel_);
}

void Simulation::phase_forces(float dt, StepStats& st) {
  apply_sources();
  // Eq. (1), f term: gravity plus the external hook (bubble reactions), once per step,
  // each face's reaction capped at bubbles.max_reaction_accel (face_forces.h). The
  // momentum the hook adds (the capped reactions) is summed (double) with the densities
  // its reactions were divided by, so the coupling's momentum balance can be checked.
  const double mass = double(grid_.cell_volume()) * scene_.solver.density;  // kg per face
  const FaceForcesResult r =
      apply_face_forces(vel_, external_, scene_.gravity, dt, mass, scene_.bubbles.max_reaction_accel);
  st.external_impulse = r.impulse;
  st.reactions_capped = int(r.capped);
}

PhaseProperties Simulation::viscosity_properties() const {
  const SolverSettings& sv = scene_.solver;
  const bool tp = two_phase();
  return {sv.density, tp ? sv.air_density : sv.density, sv.viscosity, tp ? sv.air_viscosity : 0.0f};
}

void Simulation::finish_viscosity(const ViscosityResult& r, StepStats& st) {
  if (!r.converged)
    throw NumericalError("viscosity solve did not converge (residual " + std::to_string(r.residual) + " after " +
                         std::to_string(r.iterations) + " iterations)");
  st.viscosity_iterations = r.iterations;
}

void Simulation::phase_viscosity(float dt, StepStats& st) {
  // Eq. (1), viscous term, implicit and in stress form (viscosity.h, eq. V1): before the
  // projection, so the projected field is divergence-free.
  const PhaseProperties m = viscosity_properties();
  compute_face_densities(grid_, phi_, m, face_density_);
  cell_viscosity(grid_, phi_, m.liquid_viscosity, m.gas_viscosity, cell_mu_);
  finish_viscosity(viscosity_->solve(grid_, solids_, cell_mu_, face_density_, dt, vel_), st);
}

ProjectionSettings Simulation::projection_settings() const {
  ProjectionSettings ps;
  ps.density = scene_.solver.density;
  ps.two_phase = two_phase();
  ps.air_density = scene_.solver.air_density;
  ps.surface_tension = scene_.solver.surface_tension;
  ps.tolerance = scene_.solver.pressure_tolerance;
  ps.max_iterations = scene_.solver.pressure_max_iterations;
  return ps;
}

void Simulation::phase_project(float dt, StepStats& st) {
  // Eqs. (1)-(2): pressure projection; the free surface at phi = 0, or (two-phase) the
  // density jump across it, with the surface-tension jump sigma kappa when enabled.
  const ProjectionResult r = projection_->project(grid_, solids_, phi_, dt, vel_, projection_settings());
  st.pressure_iterations = r.iterations;
  st.pressure_residual = r.residual;
}

int Simulation::extrapolation_layers() const {
  // A back-trace from water may travel cfl cells, plus gravity's g dt^2 in a step from
  // rest, plus the 2-cell stencil of MacCormack: the air it lands in must hold the
  // extrapolated velocity, else it reads the stale, unprojected one.
  const int reach = int(std::ceil(double(scene_.solver.cfl))) + 2;
  return std::max(scene_.solver.extrapolation_layers, reach);
}

void Simulation::phase_extrapolate() {
  // Two-phase velocity is solved everywhere: nothing to extrapolate.
  if (!two_phase()) {
    face_valid_ = projection_->face_valid();
    extrapolate_velocity(vel_, face_valid_, extrapolation_layers());
  }
  enforce_solid_velocity(grid_, solids_, vel_);
  // Checked before the level set and its particles move with it.
  check_finite("velocity");
}

void Simulation::phase_levelset(float dt) {
  // Beyond an open wall there is air: inflow there brings air into the domain.
  const OpenBoundaryValue air = open_boundary_air();
  advect_cell_field(grid_, vel_, dt, scene_.solver.advection, phi_, phi_tmp_, phi_scratch_, &air);
  std::swap(phi_, phi_tmp_);
  extrapolate_into_solids(solids_, phi_, kBandCells);
  if (pls_) {
    pls_->advect(vel_, dt);
    pls_->correct(phi_);
  }
}

OpenBoundaryValue Simulation::open_boundary_air() const { return OpenBoundaryValue{solids_.walls, kBandCells * grid_.dx}; }

bool Simulation::reinit_due() const { return (steps_ + 1) % scene_.solver.reinit_every == 0; }
bool Simulation::reseed_due() const { return (steps_ + 1) % kReseedEvery == 0; }

void Simulation::phase_reinit() {
  if (reinit_due()) {
    reinitialize(grid_, phi_, kBandCells);
    extrapolate_into_solids(solids_, phi_, kBandCells);
    if (pls_) pls_->correct(phi_);
  }
  if (pls_) {
    pls_->adjust_radii(phi_);
    if (reseed_due()) phase_reseed();
  }
}

void Simulation::phase_reseed() {
  // Two-phase: particles escaped by more than 1.5 r_p are features below the
  // grid's resolution; left in the set they re-imprint sub-cell blobs at every
  // correction and roughen the interface (docs/design.md). They leave the set here
  // (the bubbles issue turns escaped air into SPH bubbles through the same call).
  // With bubbles on, the air ones among them become bubbles at the next step.
  if (two_phase()) keep_escaped_air(pls_->take_escaped(phi_, 0));
  pls_->reseed(phi_);
}

void Simulation::keep_escaped_air(const std::vector<EscapedParticle>& gone) {
  if (!bubbles_ || !scene_.bubbles.escaped_air) return;
  for (const EscapedParticle& e : gone)
    if (e.sign > 0) escaped_air_.push_back(e);
}

void Simulation::advance_bubbles(float dt, StepStats& st) {
  // Paper §3: escaped air particles of the particle level set inside water become
  // bubbles with their volume. Free surface: air particles never correct the level set,
  // so every escaped one is taken here; two-phase: those dropped at the last reseeding.
  if (pls_ && scene_.bubbles.escaped_air && !two_phase()) escaped_air_ = pls_->take_escaped(phi_, +1);
  advance_bubbles_with_escaped(dt, st);
}

std::vector<EscapedParticle> Simulation::entrained_air() const {
  // Air particles inside an active source were not entrained: the source overwrote
  // their air with water (apply_sources), so they are dropped, not turned into bubbles.
  const float t = float(time_);
  // Only air found a cell or more inside the water counts as entrained: within the
  // first cell the particle and the level set merely disagree about where the surface
  // is (the free-surface air velocity is extrapolated, not solved), and taking those as
  // bubbles turns a splashing surface into a froth the water cannot carry.
  std::vector<EscapedParticle> kept = escaped_air_;
  std::erase_if(kept, [&](const EscapedParticle& e) {
    if (!(sample_cell(grid_, phi_, e.position) < -grid_.dx)) return true;
    for (const Source& src : scene_.sources)
      if (t >= src.start && t < src.end + 1.0f / scene_.output.fps && src.region.sdf(e.position) < grid_.dx)
        return true;
    return false;
  });
  return merge_escaped_per_cell(grid_, kept, scene_.bubbles.radius_max);
}

void Simulation::advance_bubbles_with_escaped(float dt, StepStats& st) {
  if (pls_ && scene_.bubbles.escaped_air) st.bubbles_from_air = int(bubbles_->add_escaped(entrained_air()));
  escaped_air_.clear();
  // The bubbles move through this step in u^n and phi^n; their reactions enter this step's
  // force phase (eq. 1 right-hand side, once per grid step, §3.3), over the same dt.
  // The reactions are divided by the water density on every face, also in the two-phase
  // model: bubbles live in water (they pop where phi > 0), and a bubble next to the
  // interface whose stencil reaches an air face would otherwise give that face 1000 times
  // the acceleration (measured: the ratio-1000 hard case blew up at 8e3 m/s).
  record_bubble_stats(bubbles_->advance(grid_, solids_, vel_, phi_, dt, external_, scene_.solver.density), st);
}

void Simulation::record_bubble_stats(const BubbleStepStats& b, StepStats& st) {
  st.bubble_substeps = b.substeps;
  st.bubbles_emitted = int(b.emitted);
  st.bubbles_popped = int(b.popped);
  st.bubbles_refused = int(b.refused_cap);
  st.bubbles_neighbor_capped = int(b.neighbor_capped);
  st.bubbles_slip_capped = int(b.slip_capped);
}

void Simulation::check_finite(const char* field) const {
  auto bad = [](const Array3f& f) {
    return parallel_max(int64_t(f.count()), [&](int64_t n) { return std::isfinite(f[size_t(n)]) ? 0.0 : 1.0; }) > 0;
  };
  bool nan = false;
  if (std::string(field) == "velocity") {
    for (int a = 0; a < 3; ++a) nan = nan || bad(vel_[a]);
  } else {
    nan = bad(phi_);
  }
  if (nan) {
    std::ostringstream s;
    s << "non-finite " << field;
    throw NumericalError(s.str());
  }
}

FrameStats Simulation::advance_frame() {
  FrameStats fs;
  phases_.clear();
  Stopwatch total;
  const double frame_end = double(frame_ + 1) / double(scene_.output.fps);
  fs.dt_min = 1e30;
  // One pass per step serves both the CFL and the blow-up check (on the device when the
  // state lives there: one scalar comes back).
  auto current_speed = [&] {
#ifdef BUBBLES_HAVE_VULKAN
    if (device_) return device_->max_speed(*this);
#endif
    return max_speed();
  };
  double speed = current_speed();
  while (time_ < frame_end - 1e-9) {
    double dt = stable_dt_for(speed);
    const double remaining = frame_end - time_;
    // Land exactly on the frame boundary without a sliver step at the end.
    if (dt >= remaining) dt = remaining;
    else if (dt > 0.5 * remaining) dt = 0.5 * remaining;
    StepStats st;
    try {
      st = step(dt);
    } catch (const NumericalError& e) {
      sync_to_host();
      std::ostringstream s;
      s << "frame " << frame_ + 1 << ", step " << steps_ + 1 << " (t = " << time_ << " s): " << e.what();
      throw NumericalError(s.str());
    }
    ++fs.steps;
    fs.dt_min = std::min(fs.dt_min, dt);
    fs.dt_max = std::max(fs.dt_max, dt);
    fs.pressure_iterations_max = std::max(fs.pressure_iterations_max, st.pressure_iterations);
    fs.pressure_iterations_total += st.pressure_iterations;
    fs.pressure_residual_max = std::max(fs.pressure_residual_max, st.pressure_residual);
    fs.viscosity_iterations_max = std::max(fs.viscosity_iterations_max, st.viscosity_iterations);
    fs.bubble_substeps_max = std::max(fs.bubble_substeps_max, st.bubble_substeps);
    fs.bubbles_emitted += st.bubbles_emitted;
    fs.bubbles_from_air += st.bubbles_from_air;
    fs.bubbles_popped += st.bubbles_popped;
    fs.bubbles_refused += st.bubbles_refused;
    fs.bubbles_neighbor_capped += st.bubbles_neighbor_capped;
    fs.bubbles_slip_capped += st.bubbles_slip_capped;
    fs.bubbles_reactions_capped += st.reactions_capped;
    speed = current_speed();
    if (speed > kExplodedSpeed) {
      std::ostringstream s;
      s << "velocity exploded (max |u| = " << speed << " m/s) in frame " << frame_ + 1 << " at step " << steps_
        << " (t = " << time_ << " s)";
      throw NumericalError(s.str());
    }
  }
  ++frame_;
#ifdef BUBBLES_HAVE_VULKAN
  // Output and the frame's statistics below read the host copies; the PLS particles stay
  // on the device (their escaped count comes back as one number).
  if (device_) device_->sync_to_host(*this, /*particles=*/false);
#endif
  fs.backend = backend_name(backend_);
  if (backend_ != Backend::Cpu) {
    DeviceUsage u = take_device_usage();
    fs.device_phases = std::move(u.phases);
    fs.transfer_bytes = u.transfer_bytes;
  }
  fs.frame = frame_;
  fs.time = time_;
  fs.water_volume = water_volume();
  fs.max_speed = speed;
#ifdef BUBBLES_HAVE_VULKAN
  if (pls_ && device_) fs.escaped_particles = device_->escaped_particles(*this);
  else
#endif
    if (pls_) fs.escaped_particles = int(pls_->escaped(phi_).size());
  if (bubbles_) fs.bubbles = int(bubbles_->particles().size());
  fs.seconds = phases_;
  fs.seconds["total"] = total.seconds();
  return fs;
}

void Simulation::correct_volume() {
  // Global correction used by level-set two-phase codes (e.g. Sussman & Fatemi 1999 in
  // spirit): dV/dc of phi + c is -(interface area), measured with the same smeared delta
  // as the volume, so c = (V - V0) / A; two Newton steps reach ~1e-6 relative.
  const float eps = kHeavisideHalfWidthCells * grid_.dx;
  const double cell = double(grid_.cell_volume());
  for (int it = 0; it < 2; ++it) {
    const double v = water_volume();
    const double area = parallel_sum(int64_t(phi_.count()), [&](int64_t n) {
      if (solids_.solid.count() != 0 && solids_.solid[size_t(n)]) return 0.0;
      return smeared_delta(phi_[size_t(n)], eps) * cell;
    });
    if (area <= 0) return;
    const float shift = float((v - initial_volume_) / area);
    parallel_for(int64_t(phi_.count()), [&](int64_t n) { phi_[size_t(n)] += shift; });
  }
}

double Simulation::water_volume() const {
  // Obstacle cells hold the level set extended into them (a contact condition); they
  // hold no water.
  return level_set_volume(grid_, phi_, scene_.obstacles.empty() ? nullptr : &solids_.solid);
}

}  // namespace bubbles
