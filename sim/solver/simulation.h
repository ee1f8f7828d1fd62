#pragma once
/// The free-surface grid solver driver: one object owns the state of a run and
/// advances it grid step by grid step (paper §3.1; Enright et al. 2002).
#include <array>
#include <memory>
#include <string>
#include "sim/backend/backend.h"
#include "sim/core/array3.h"
#include "sim/core/timer.h"
#include "sim/grid/mac_grid.h"
#include "sim/grid/advection.h"
#include "sim/grid/pressure_projection.h"
#include "sim/grid/two_phase.h"
#include "sim/grid/viscosity.h"
#include "sim/levelset/particle_level_set.h"
#include "sim/scene/scene.h"

namespace bubbles {

class PressureProjection;
class StateWriter;
class StateReader;
class ParticleLevelSet;
class ViscositySolver;
class BubbleSystem;
class DeviceStepper;
struct BubbleStepStats;

/// What one grid step did.
struct StepStats {
  double dt = 0;                   ///< s
  int pressure_iterations = 0;
  double pressure_residual = 0;    ///< relative residual reached
  int viscosity_iterations = 0;    ///< CG iterations of the implicit viscosity (0: off)
  int bubble_substeps = 0;         ///< SPH substeps of the bubbles (0: bubbles off or none)
  int bubbles_emitted = 0;         ///< new bubbles from the emitters
  int bubbles_from_air = 0;        ///< new bubbles from escaped air particles
  int bubbles_popped = 0;          ///< bubbles removed at the free surface
  int bubbles_refused = 0;         ///< new bubbles refused by the cap
  int bubbles_neighbor_capped = 0; ///< bubble-substeps whose SPH sums hit bubbles.max_neighbors
  int bubbles_slip_capped = 0;     ///< bubble-substeps whose slip hit bubbles.max_slip_speed
  /// Faces whose external (reaction) acceleration the force phase clamped to
  /// bubbles.max_reaction_accel (sim/solver/face_forces.h); 0 in dilute flows.
  int reactions_capped = 0;
  /// Vulkan backend: bytes copied between host and device in this step (0 on the CPU
  /// backend, and 0 on the device once every phase of the scene runs there).
  double transfer_bytes = 0;
  /// Momentum (N s, per axis) the force phase added to the water through
  /// external_acceleration(): sum over faces of rho_water dx^3 dt a_f (bubble reactions).
  std::array<double, 3> external_impulse{};
};

/// What one frame did (one line of stats.jsonl).
struct FrameStats {
  int frame = 0;                   ///< 1-based index of the frame just finished
  double time = 0;                 ///< simulated time at the end of the frame (s)
  int steps = 0;                   ///< grid steps taken in the frame
  double dt_min = 0, dt_max = 0;   ///< s
  double water_volume = 0;         ///< m^3, from the level set (smeared Heaviside)
  double max_speed = 0;            ///< max |u| over faces next to water (m/s)
  int pressure_iterations_max = 0; ///< largest iteration count of the frame's solves
  int pressure_iterations_total = 0;
  double pressure_residual_max = 0;
  int viscosity_iterations_max = 0;  ///< 0 when the viscosity solve is off
  int escaped_particles = 0;       ///< PLS particles outside their side at frame end
  int bubbles = 0;                 ///< live SPH bubbles at frame end
  int bubble_substeps_max = 0;     ///< most SPH substeps in one grid step of the frame
  int bubbles_emitted = 0, bubbles_from_air = 0, bubbles_popped = 0, bubbles_refused = 0;  ///< frame totals
  int bubbles_neighbor_capped = 0, bubbles_slip_capped = 0;  ///< frame totals (safety caps, 0 normally)
  int bubbles_reactions_capped = 0;  ///< frame total of StepStats::reactions_capped (safety cap, 0 normally)
  std::string backend = "cpu";
  /// Vulkan backend: the step phases that ran on the device this frame, and the bytes
  /// copied between host and device (per frame, output read-back included).
  std::vector<std::string> device_phases;
  double transfer_bytes = 0;
  PhaseTimes seconds;              ///< wall seconds per phase
};

/// Water on a MAC grid with a particle level set: free surface (air a pressure-free void)
/// or two-phase (air solved too, variable density), per the scene's physics.model.
class Simulation {
 public:
  /// `backend`: where the step's kernels run (resolve_backend() chose it). Vulkan keeps the
  /// state on the device between steps (sim/solver/device_stepper.h) and copies it back
  /// once per frame, so phi(), velocity() etc. are current after advance_frame().
  explicit Simulation(const Scene& scene, Backend backend = Backend::Cpu);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Step size (s) for the current velocity: CFL, plus the capillary limit when surface
  /// tension is on, capped by scene max_dt.
  double stable_dt() const;
  /// Advances one grid step of size dt (s): bubbles (when on; their reactions enter this
  /// step's forces) -> velocity advection -> sources and forces ->
  /// projection -> extrapolation -> level set advection + PLS correction ->
  /// reinitialisation (docs/design.md says why advection precedes the forces).
  StepStats step(double dt);
  /// Steps until the next frame boundary (1/fps of simulated time) and reports it.
  /// Throws NumericalError naming the frame, step and field if a NaN or blow-up appears.
  FrameStats advance_frame();
  /// Wall seconds per phase of the steps since the current frame began (advance_frame
  /// clears them at its start; step() adds to them). `bench step` reads one step's.
  const PhaseTimes& phase_seconds() const { return phases_; }
  /// Rings of faces the free-surface velocity is extended into the air: the scene's
  /// solver.extrapolation_layers, at least ceil(cfl) + 2 (what a back-trace can reach).
  int extrapolation_layers() const;

  const Scene& scene() const { return scene_; }
  const GridDesc& grid() const { return grid_; }
  const SolidBoundary& solids() const { return solids_; }
  /// Water level set (m), cell-centred, negative inside water. On the Vulkan backend the
  /// state accessors return the host copies of the last read-back (every frame's end, for
  /// u, phi and the bubbles; sync_to_host() for everything, the PLS particles included),
  /// and writes through them are not seen by the device.
  const Array3f& phi() const { return phi_; }
  Array3f& phi() { return phi_; }
  /// Face velocities (m/s).
  const MacVelocity& velocity() const { return vel_; }
  MacVelocity& velocity() { return vel_; }
  /// Pressure (Pa) of the last projection, cell-centred.
  const Array3f& pressure() const;
  /// External-force hook: face-centred accelerations (m/s^2) added to the velocity once
  /// in the next step's force phase, each clamped to +-bubbles.max_reaction_accel, then
  /// cleared (the bubbles' reactions go here).
  MacVelocity& external_acceleration() { return external_; }
  /// SPH bubbles (Hong et al. 2008 §3.2-§4), or nullptr when the scene has none.
  const BubbleSystem* bubbles() const { return bubbles_.get(); }
  BubbleSystem* bubbles() { return bubbles_.get(); }
  /// Particle level set, or nullptr when the scene turns it off.
  const ParticleLevelSet* particles() const { return pls_.get(); }
  ParticleLevelSet* particles() { return pls_.get(); }

  double time() const { return time_; }
  int frame() const { return frame_; }
  int64_t steps_taken() const { return steps_; }
  /// Water volume (m^3) from the level set.
  double water_volume() const;
  /// Water volume (m^3) of the initial level set once reinitialised (distances measured
  /// from the interface, not from shape faces lying on the walls): the reference for
  /// volume drift and the target of solver.volume_correction.
  double reference_volume() const { return initial_volume_; }
  /// Max |u| (m/s) at cell centres in or next to water (free surface) or anywhere
  /// (two-phase, where the air moves too).
  double max_speed() const;
  /// Kinetic energy (J) of the water, 1/2 rho_w |u|^2 dx^3 over water cells (phi < 0, not
  /// solid, u at cell centres), plus that of the SPH bubbles, sum 1/2 m_eff |v|^2 (m_eff
  /// with added mass, the mass the bubbles' equation of motion uses, bubble_forces.h).
  double kinetic_energy() const;
  bool two_phase() const { return scene_.solver.model == FluidModel::TwoPhase; }
  /// The backend the steps run on.
  Backend backend() const { return backend_; }

  /// Checkpoint (sim/core/state_archive.h; issue 7): writes every field a later step
  /// reads, so that load_state() into a Simulation built from the same scene continues
  /// bit-identically on the CPU backend: time, frame, step count, reference volume, level
  /// set, velocity, the escaped air carried to the next step, the particle level set's
  /// particles and RNG generation, and the bubbles (BubbleSystem::save_state). Fields a
  /// step recomputes before reading (scratch, the force accumulator, which phase_forces
  /// leaves zero, face validity) are not saved. CPU backend only (the Vulkan backend keeps
  /// the particle level set on the device): throws InputError otherwise.
  void save_state(StateWriter& w) const;
  /// Restores what save_state wrote. Throws InputError naming the file and section when a
  /// section is missing or does not fit this scene (grid size, emitters, switches).
  void load_state(const StateReader& r);
  /// Brings the host copies (phi(), velocity(), particles, bubbles) up to date with the
  /// device (a no-op on the CPU backend; advance_frame() calls it at every frame's end).
  void sync_to_host();
  /// Vulkan backend: the phases that ran on the device and the bytes copied between host
  /// and device since the last call (advance_frame() takes them for its FrameStats).
  struct DeviceUsage {
    std::vector<std::string> phases;
    double transfer_bytes = 0;
  };
  DeviceUsage take_device_usage();

  /// Narrow band half-width (cells) kept by reinitialisation: the PLS band is 3 cells,
  /// MacCormack's stencil needs one more, and extrapolated velocities reach 4.
  static constexpr int kBandCells = 5;
  /// Speed (m/s) above which a run is declared exploded (advance_frame throws
  /// NumericalError); nothing in a water scene at human scale moves at 1 km/s.
  static constexpr double kExplodedSpeed = 1000.0;

 private:
  friend class DeviceStepper;
  // The phases of step(), in order (the device stepper runs them one by one, on the
  // device where it can, else here with the fields copied back and forth).
  void phase_advect(float dt);
  void phase_forces(float dt, StepStats& st);
  void phase_viscosity(float dt, StepStats& st);
  /// The densities and viscosities phase_viscosity solves with (both backends).
  PhaseProperties viscosity_properties() const;
  /// Records a viscosity solve in st; throws NumericalError when it did not converge.
  static void finish_viscosity(const ViscosityResult& r, StepStats& st);
  void phase_project(float dt, StepStats& st);
  void phase_extrapolate();
  void phase_levelset(float dt);
  void phase_reinit();
  void phase_reseed();
  /// Two-phase reseeding's escaped particles (taken from the set): the air ones become
  /// bubbles at the next step when the scene turns escaped air into bubbles.
  void keep_escaped_air(const std::vector<EscapedParticle>& gone);
  ProjectionSettings projection_settings() const;
  OpenBoundaryValue open_boundary_air() const;
  bool reinit_due() const;
  bool reseed_due() const;
  /// Two-phase velocity advection into vel_tmp_: each phase's faces are advected from a
  /// field holding that phase's velocity extended across the interface (docs/design.md).
  void advect_two_phase_velocity(float dt);
  /// Fills each active source region with water moving at the source velocity.
  void apply_sources();
  /// The bubble phase of step(): escaped air -> bubbles, then one BubbleSystem::advance
  /// whose reactions go into external_ for this step's force phase.
  void advance_bubbles(float dt, StepStats& st);
  /// advance_bubbles after the escaped air particles were collected into escaped_air_.
  void advance_bubbles_with_escaped(float dt, StepStats& st);
  /// escaped_air_ filtered to the air entrained in water (a cell or more deep, not in an
  /// active source) and merged per cell into bubble seeds (merge_escaped_per_cell).
  std::vector<EscapedParticle> entrained_air() const;
  /// One bubble advance's counts into the step's statistics.
  static void record_bubble_stats(const BubbleStepStats& b, StepStats& st);
  /// stable_dt() for a known max speed (m/s).
  double stable_dt_for(double speed) const;
  void check_finite(const char* field) const;
  /// solver.volume_correction: shifts phi so the water volume returns to its start value.
  void correct_volume();

  Scene scene_;
  GridDesc grid_;
  SolidBoundary solids_;
  Array3f phi_, phi_tmp_, phi_scratch_;          // level set and advection buffers
  MacVelocity vel_, vel_tmp_, vel_scratch_, external_;
  std::array<Array3u8, 3> face_valid_;
  std::unique_ptr<PressureProjection> projection_;
  std::unique_ptr<BubbleSystem> bubbles_;
  std::unique_ptr<ParticleLevelSet> pls_;
  std::unique_ptr<ViscositySolver> viscosity_;   // nullptr when the viscosity solve is off
  MacVelocity face_density_;                     // kg/m^3, for the viscosity solve
  MacVelocity side_vel_, side_out_;              // two-phase advection: one phase's field
  std::array<Array3u8, 3> side_mask_, face_liquid_;
  Array3f cell_mu_;                              // Pa s, for the viscosity solve
  std::vector<EscapedParticle> escaped_air_;     // air particles to turn into bubbles next step
  PhaseTimes phases_;
  double initial_volume_ = 0;   // m^3, the target of volume_correction
  double time_ = 0;
  int frame_ = 0;
  int64_t steps_ = 0;
  Backend backend_ = Backend::Cpu;
  std::unique_ptr<DeviceStepper> device_;        // Vulkan backend only
};

}  // namespace bubbles
