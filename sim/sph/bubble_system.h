#pragma once
/// The SPH bubble driver (Hong et al. 2008, "Bubbles Alive", §3.2-§4): owns the bubble
/// particles, spawns them (emitters, escaped air particles of the particle level set),
/// advances them in CFL-limited substeps inside one grid step, pops them at the free
/// surface and hands the reactions of drag and lift to the grid ONCE per grid step (§3.3).
///
/// Per advance() (one grid step dt_grid):
///   1. emit (emitters), drop bubbles sitting in obstacle cells, clamp them into the domain;
///   2. omega = curl u on the grid, once per grid step (the grid does not change during the
///      substeps), evaluated lazily only in the cells the bubbles' box reads (extended if
///      they leave it): the same values as the whole-grid curl where they are sampled;
///   3. substeps until dt_grid is covered, each
///        dt_sub = min(remaining, dt_grid / min_substeps, cfl * r_min / s_max)
///      (s_max the largest |v| or |u| at a bubble at the substep's start), but never less
///      than remaining / (max_substeps - taken), so at most max_substeps are taken:
///        neighbour grid (over the bubbles' bounding box) -> u, omega at bubbles -> SPH
///        density + pair forces (eqs. 3, 4, 7, 8; compute_sph_forces_sorted, whose
///        neighbour count also gives the lone bubbles) -> buoyancy / disturbance (§4.3,
///        §4.4) -> lift (eq. 6) -> velocity update semi-implicit in drag (eq. 5), slip
///        cap -> reaction impulse into the ReactionAccumulator -> move, with walls and
///        obstacles -> pop bubbles whose centre is in air (phi > 0);
///   4. accumulator.apply_to(external_accel, dt_grid, rho_water), once.
/// Storage order: at the start of every advance() (after emission and removals) the
/// bubbles are re-sorted cell by cell (BubbleParticles::reorder with the neighbour grid's
/// order; ids() follow), so every per-bubble pass reads memory almost sequentially; grid
/// reads also run in the current cell order. Results are deterministic (the order is a
/// function of the state), not bitwise those of insertion order (sums visit neighbours
/// in index order within a cell). r_min / r_max are cached and refreshed whenever bubbles are
/// added or removed.
///
/// Crowding policy (issue 4 hard case, e.g. 100 000 bubbles started in one cell): each
/// bubble's SPH sums use at most SphForceParams::max_neighbors neighbours (bounded cost,
/// counted in BubbleStepStats::neighbor_capped), and its slip speed |v - u| is capped at
/// BubbleSystemSettings::max_slip_speed after the velocity update, the removed momentum
/// going to the water with the reaction (bounded kinetic energy, exact exchange; counted
/// in BubbleStepStats::slip_capped). Neither triggers in the benchmark's dense plume
/// (sim/bench/sph_bench.h); the slip cap does at the first substep of a bubble born at
/// rest in water faster than max_slip_speed (it then starts at that slip, the drag
/// relaxation it would go through within ~10 ms anyway).
///
/// Integration (a = F / m_eff, m_eff = effective_mass(r), bubble_forces.h). Drag is
/// linearised about the substep's old relative speed, c = k_drag(|v_rel|) r^2 |v_rel|
/// (kg/s), and taken implicitly (the paper's sequential Euler, eq. 3 text, with the stiff
/// term implicit):
///     v' = (v + dt/m (F_nw + F_lift + c u)) / (1 + dt c / m),   x' = x + v' dt,
/// (then v' = u + (v' - u) max_slip / |v' - u| where |v' - u| > max_slip_speed),
/// F_nw = pair + buoyancy + disturbance forces (not exchanged with the water); u is the
/// sampled water velocity plus the water feedback minus the bubble's own self-induced
/// velocity (self_induced.h, BubbleSystemSettings::self_induced_correction). This is
/// unconditionally stable in drag (v' lies between v + dt F/m and u), so the drag
/// relaxation time m/c (~6 ms at 3 mm) does not limit dt_sub; its fixed point is exactly
/// the steady state of the explicit force balance (terminal velocity is unbiased).
///
/// Momentum exchange. The water's reaction impulse of one substep is
///     J_n = -(m_n (v'_n - v_n) - dt F_nw,n)      (= -(f_drag,eff + f_lift) dt, eqs. 5-6),
/// evaluated in double from the stored float velocities, so the bubbles' momentum change
/// plus the impulse handed to the grid equals dt sum F_nw exactly (to double rounding):
/// zero when buoyancy and disturbance are off and the pair forces cancel (pressure and
/// cohesion are antisymmetric; vorticity confinement is not, see sph_forces.h).
/// Walls and obstacles remove a bubble's normal velocity without a reaction (the solid
/// absorbs it), so exchange is exact only for bubbles that touch nothing.
///
/// Popping (§3.3, "reaction forces to model the popping of bubbles"): a bubble whose
/// centre has phi > 0 (trilinear sample of the water level set) after a move is removed
/// and its momentum m_eff v is added to the water faces around it as an impulse (same
/// trilinear spreading). CHOICE: m_eff includes the added mass of the water carried
/// along, which is exactly what the water keeps when the air vanishes; total momentum
/// (bubbles + grid impulse) is therefore conserved by popping too.
///
/// Bubble cap: at most settings.max_bubbles live bubbles. POLICY: new bubbles (emitter,
/// escaped particles, add_bubble) are refused once the cap is reached and counted in
/// BubbleStepStats::refused_cap / refused_total(); existing bubbles are never culled.
///
/// Determinism: every per-bubble kernel writes only its own outputs, reductions use the
/// fixed-chunk parallel_reduce, and the emitters draw from Pcg32 streams keyed by
/// (seed, emitter index): results are bitwise identical for any thread count and
/// reproducible from the seed.
///
/// Units SI (m, s, kg, N); positions world m; bubble index n in [0, particles().size()).
#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>
#include "sim/core/array3.h"
#include "sim/core/rng.h"
#include "sim/core/timer.h"
#include "sim/core/vec.h"
#include "sim/grid/mac_grid.h"
#include "sim/levelset/particle_level_set.h"
#include "sim/sph/bubble_forces.h"
#include "sim/sph/bubble_particles.h"
#include "sim/sph/bubble_settings.h"
#include "sim/sph/grid_transfer.h"
#include "sim/sph/neighbor_grid.h"
#include "sim/sph/self_induced.h"
#include "sim/sph/sph_forces.h"

namespace bubbles {

class StateWriter;
class StateReader;

/// What one advance() did.
struct BubbleStepStats {
  int substeps = 0;            ///< substeps taken
  float dt_sub_min = 0.0f;     ///< smallest substep (s)
  size_t bubbles = 0;          ///< live bubbles at the end
  size_t emitted = 0;          ///< bubbles created by the emitters this step
  size_t popped = 0;           ///< bubbles removed at the free surface (phi > 0)
  size_t refused_cap = 0;      ///< emitter bubbles refused because the cap was reached
  size_t refused_solid = 0;    ///< emitter bubbles refused because they fell in an obstacle
  size_t removed_in_solid = 0; ///< bubbles (added from outside) found inside an obstacle, dropped
  std::array<double, 3> impulse_to_grid{};  ///< total impulse handed to the grid (N s)
  size_t neighbor_capped = 0;  ///< bubble-substeps whose SPH sums hit SphForceParams::max_neighbors
  size_t slip_capped = 0;      ///< bubble-substeps whose slip speed was capped (max_slip_speed)
};

/// The neighbour grid lattice of BubbleSystem's substeps: cells of edge cell (m) >= the
/// interaction radius sph_interaction_radius_for(r_max, sph) (grown by 1.5 until the grid
/// has at most 4M cells), anchored on the lattice of that edge at the domain origin, lo
/// (world m) the lattice corner at or below the bubbles' box [box_lo, box_hi] (clamped
/// into the domain), dims the cells covering the box plus one per axis.
struct BubbleNeighborLattice {
  Vec3f lo{};       ///< lower corner of cell (0,0,0) (world m)
  float cell = 1;   ///< cell edge (m)
  Vec3i dims{1, 1, 1};  ///< cells per axis
};
/// The lattice BubbleSystem::advance builds its neighbour grid on (see BubbleNeighborLattice).
BubbleNeighborLattice bubble_neighbor_lattice(const GridDesc& g, Vec3f box_lo, Vec3f box_hi, float r_max,
                                              const SphForceParams& sph);

/// New bubbles made for a driver that keeps the bubbles elsewhere (the device driver,
/// sim/vulkan/sph/sph_bubble_system.h), NOT stored in BubbleSystem's particle arrays.
struct DetachedBubbles {
  BubbleParticles particles;  ///< in creation order: position, velocity, radius, mass (rest 0)
  std::vector<uint32_t> ids;  ///< their ids (the disturbance key), one per bubble
  size_t refused_cap = 0;     ///< refused by the cap (emit_detached: plus the pending refusals)
  size_t refused_solid = 0;   ///< emitter bubbles refused in an obstacle cell
};

/// The SPH bubble set and its time stepping (see the file comment).
class BubbleSystem {
 public:
  /// Takes the settings (validated: cfl > 0, 1 <= min_substeps <= max_substeps,
  /// emitter radii 0 < r_min <= r_max, rate >= 0; InputError otherwise).
  explicit BubbleSystem(BubbleSystemSettings settings);

  /// Adds one bubble at pos (world m) with velocity vel (m/s) and radius r (m > 0).
  /// Returns false (and counts a cap refusal) when max_bubbles is reached. Position is
  /// checked against the domain/obstacles at the next advance().
  bool add_bubble(Vec3f pos, Vec3f vel, float r);
  /// Turns escaped AIR particles (sign > 0) of the particle level set, found inside the
  /// water, into bubbles at rest with the particle's radius (so the air volume 4/3 pi r^3
  /// is preserved). Water particles (sign <= 0) are ignored. Returns how many were added
  /// (the rest are refused by the cap and counted).
  size_t add_escaped(const std::vector<EscapedParticle>& escaped);

  /// Advances the bubbles over one grid step dt_grid (s) in the water velocity u (m/s,
  /// MAC faces of g) with water level set phi (cells of g, negative in water; an empty
  /// array means water everywhere, nothing pops), inside the walls/obstacles of solid.
  /// ADDS the accumulated reactions (drag, lift, popping) to external_accel (m/s^2, MAC
  /// faces, sized for g) once, as J_f / (rho_water dx^3 dt_grid), also on a two-phase
  /// grid (bubbles live in water; docs/design.md). u is not modified.
  BubbleStepStats advance(const GridDesc& g, const SolidBoundary& solid, const MacVelocity& u, const Array3f& phi,
                          float dt_grid, MacVelocity& external_accel, float rho_water);

  /// The bubbles (SoA). Forces hold the last substep's non-drag forces. advance() stores
  /// them cell by cell (re-sorted at its start), so index n is not a stable identity
  /// across advance() calls: use ids().
  const BubbleParticles& particles() const { return p_; }
  /// Stable id of every bubble (index n as particles()), the disturbance key.
  std::span<const uint32_t> ids() const { return ids_; }
  /// Effective mass m_eff (kg) of bubble n (added mass included, bubble_forces.h).
  float effective_mass_of(size_t n) const { return effective_mass(p_.radius[n], s_.preset); }
  /// Total bubble momentum sum_n m_eff,n v_n (N s, per component), in double.
  std::array<double, 3> momentum() const;
  /// The reactions of the last advance() (face impulses, totals).
  const ReactionAccumulator& reactions() const { return acc_; }
  /// Total number of bubbles ever refused by the cap.
  size_t refused_total() const { return refused_total_; }
  /// Sum of BubbleStepStats::neighbor_capped over every advance() so far.
  size_t neighbor_capped_total() const { return neighbor_capped_total_; }
  /// Sum of BubbleStepStats::slip_capped over every advance() so far.
  size_t slip_capped_total() const { return slip_capped_total_; }
  /// The settings.
  const BubbleSystemSettings& settings() const { return s_; }
  /// Simulated time (s): the sum of the dt_grid of every advance() (emitter windows).
  double time() const { return time_; }
  /// Optional wall-clock accounting (benchmarks, never asserted on): while times is not
  /// null, every advance() adds the seconds of each of its phases to (*times)[name],
  /// names "bubbles.<phase>" (see bubble_system.cpp). nullptr (the default) turns it off.
  /// Results do not depend on it.
  void set_phase_times(PhaseTimes* times) { times_ = times; }

  // ---- hooks for a driver that keeps the bubbles elsewhere (sph_bubble_system.h) --------
  // Such a driver calls, per grid step: emit_detached (instead of advance's emission),
  // then its own advance, then finish_detached_step; escaped air through escaped_detached.
  /// advance()'s emission step for [time(), time() + dt_grid) with `live` bubbles alive
  /// (the cap test counts live + those created so far): the same RNG draws, cap and
  /// obstacle refusals and ids as emit(); the new bubbles are returned, not kept.
  /// refused_cap also takes (and clears) the refusals pending since the last step, as
  /// advance()'s stats do. Does not move time() (finish_detached_step does).
  DetachedBubbles emit_detached(const GridDesc& g, const SolidBoundary& solid, float dt_grid, size_t live);
  /// add_escaped() with `live` bubbles alive: the air particles as bubbles at rest (same
  /// filter, cap and ids), returned, not kept; cap refusals are counted (refused_total(),
  /// and in the next emit_detached's refused_cap).
  DetachedBubbles escaped_detached(const std::vector<EscapedParticle>& escaped, size_t live);
  /// Ends a grid step taken elsewhere: time() += dt_grid, the substep counter += substeps
  /// (the disturbance key), the capped totals += the step's counts.
  void finish_detached_step(float dt_grid, int substeps, size_t neighbor_capped, size_t slip_capped);
  /// Substeps taken so far (the disturbance key of the next substep).
  uint64_t substep_counter() const { return step_; }
  /// Checkpoint (sim/core/state_archive.h): writes, as sections "<prefix>...", every part
  /// of the state a later advance() reads: the bubbles (all SoA fields, in order), ids,
  /// own-reaction trails, emitter RNGs and carries, the substep counter, time and the
  /// counters. Scratch and per-step caches (neighbour grid, vorticity, reactions) are
  /// rebuilt by advance() and not saved.
  void save_state(StateWriter& w, const std::string& prefix) const;
  /// Restores what save_state wrote (same settings and emitters); throws InputError
  /// naming the file and section when a section is missing or does not fit.
  void load_state(const StateReader& r, const std::string& prefix);
  /// Replaces the bubbles by p with ids (one per bubble) and empty own-reaction trails
  /// (output of a driver that keeps the bubbles elsewhere; radius range refreshed).
  void restore_particles(const BubbleParticles& p, std::span<const uint32_t> ids);

 private:
  void emit(const GridDesc& g, const SolidBoundary& solid, float dt, BubbleStepStats& st);
  // emit()'s body: new bubbles into (out, out_ids) while live + out.size() < max_bubbles.
  void emit_into(const GridDesc& g, const SolidBoundary& solid, float dt, size_t live, BubbleParticles& out,
                 std::vector<uint32_t>& out_ids, BubbleStepStats& st);
  // One substep from the water sampled by sample_water() at the bubbles' current positions.
  void substep(const GridDesc& g, const SolidBoundary& solid, const Array3f& phi, float dt, BubbleStepStats& st);
  void remove_flagged(size_t* counter);  // drops bubbles with flag_ set, adds the count
  void refresh_radius_range();           // r_min_, r_max_ from the radii (after any add/remove)
  void build_neighbors(const GridDesc& g);  // ngrid_ over the bubbles' box; sets box_lo_/hi_
  void ensure_vorticity(const GridDesc& g, const MacVelocity& u);  // omega_grid_ valid over box_
  void configure_reactions(const GridDesc& g, const SolidBoundary& solid);  // acc_ for this step

  BubbleSystemSettings s_;
  BubbleParticles p_;
  std::vector<uint32_t> ids_;
  uint32_t next_id_ = 0;
  uint64_t step_ = 0;  // substep counter (disturbance key)
  double time_ = 0.0;  // simulated time at the start of the next advance() (s)
  size_t refused_total_ = 0;
  size_t pending_refusals_ = 0;  // refusals of add_bubble/add_escaped since the last advance
  std::vector<Pcg32> emitter_rng_;
  std::vector<double> emitter_carry_;  // fractional bubbles owed per emitter
  size_t neighbor_capped_total_ = 0, slip_capped_total_ = 0;
  ReactionAccumulator acc_;
  bool acc_configured_ = false;  // acc_ holds the blocked faces of (acc_grid_, acc_walls_, acc_solid_)
  GridDesc acc_grid_{};
  std::array<WallType, 6> acc_walls_{};
  Array3u8 acc_solid_;
  NeighborGrid ngrid_;
  Vec3f box_lo_{}, box_hi_{};   // bubbles' bounding box at the last neighbour build (world m)
  float r_min_ = 0.0f, r_max_ = 0.0f;  // smallest / largest radius (m) of the live bubbles
  std::array<Array3f, 3> omega_grid_;
  bool omega_valid_ = false;    // omega_grid_ holds curl u of this grid step in [omega_lo_, omega_hi_]
  Vec3i omega_lo_{}, omega_hi_{};
  PhaseTimes* times_ = nullptr;  // not owned; see set_phase_times
  SphSortedWork sph_work_;
  // Scratch (per bubble).
  void sample_water(const GridDesc& g, const MacVelocity& u, float rho_w);  // u_at_ (+ du_at_, inv_own_at_)
  std::vector<Vec3f> u_at_, w_at_, impulse_;
  std::vector<Vec3f> du_at_, inv_own_at_;  // per bubble: water feedback du (m/s), 1/M_a (1/kg), reaction_feedback.h
  std::vector<Vec3f> own_impulse_;  // per bubble: its reactions (N s) so far this grid step
  std::vector<OwnTrail> trail_;     // per bubble: its recent reactions (self_induced.h)
  std::vector<OwnTrail> trail_tmp_;
  std::vector<double> shape_cd_;    // per bubble: DragKEvaluator::shape_cd(r), set once per advance()
  std::vector<uint32_t> others_, id_tmp_;
  std::vector<uint8_t> flag_;
};

}  // namespace bubbles
