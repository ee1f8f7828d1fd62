#pragma once
/// The per-bubble parts of BubbleSystem::advance (sim/sph/bubble_system.h) on the device,
/// over gpu::DeviceBubbles: grid -> bubble transfers (u, omega), one substep's forces and
/// integration (buoyancy / terminal, disturbance, lift eq. 6, drag eq. 5 implicit, slip
/// cap, water feedback and self-induced correction), the reaction accumulator
/// (ReactionAccumulator: spreading as a deterministic per-face gather, accumulated across
/// substeps in double, applied once per grid step), the move with walls/obstacles and
/// popping with stable compaction. Shaders: shaders/sph/sph_bubble_*.comp; layout:
/// shaders/layout/sph_bubble.h.
///
/// Driver order per grid step (mirrors BubbleSystem::advance / substep):
///   reset_reactions; begin_grid_step; compute_vorticity (once);
///   per substep: interpolate_velocity [; max_speed_now for the CFL] ; interpolate_vorticity;
///     (SPH-PAIR: pair forces into FX..FZ, neighbour counts into `others`);
///     integrate; add_reaction_impulses(dt); move; flag_popped; add_reaction_impulses(1);
///     remove_flagged (submits, reads the kept count);
///   apply_reactions.
/// Over many grid steps (DeviceBubbleSystem, sph_bubble_system.h) the step starts with
/// append_bubbles (emitted / escaped), clamp_and_flag_solid + remove_flagged, and the
/// reorder by the neighbour grid's cell order.
/// Every function records into a Stream and does not submit, except the ones that return
/// a host value (they say so).
///
/// Per-bubble state beside DeviceBubbles (same index n, compacted with it): ids (uint, the
/// disturbance key), a scratch record (GpuBubbleScratch: u, du, 1/M, omega, own impulse,
/// J), the own-reaction trail (GpuOwnTrail) and the radius constants (6 doubles: they need
/// libm pow / a bisection, so the host computes them when bubbles are added:
/// upload_bubbles / set_radius_constants).
///
/// Determinism: every per-bubble kernel writes only its own outputs; the reaction gather
/// visits, per face, the bubbles binned by their stencil's base cell in a fixed order
/// (cells z, y, x; ascending index within a cell: SPH-PAIR's DeviceNeighborGrid counting
/// sort over the base cells' centres) and sums in double. Integer atomics only for counts and the
/// order-independent max of non-negative float bits.
/// Units SI; positions world m; face arrays in MacVelocity layout.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "shaders/layout.h"
#include "shaders/layout/sph_bubble.h"
#include "sim/grid/mac_grid.h"
#include "sim/sph/bubble_particles.h"
#include "sim/sph/bubble_settings.h"
#include "sim/vulkan/device_bubbles.h"
#include "sim/vulkan/device_grid.h"
#include "sim/vulkan/sph/sph_neighbor_grid.h"
#include "sim/vulkan/scan.h"
#include "sim/vulkan/vulkan_context.h"

namespace bubbles::gpu {

/// Cell-centred vorticity omega = curl u (1/s) on the device, one field per component.
struct DeviceVorticity {
  std::array<DeviceField, 3> comp;
  DeviceVorticity() = default;
  /// Fields of g.res cells, zero-filled (as compute_vorticity's resize).
  DeviceVorticity(Context& ctx, const GridDesc& g);
  /// Device -> host (each resized to the grid).
  void download(std::array<Array3f, 3>& w) const;
};

/// Radius constants of one bubble (host, double): see shaders/layout/sph_bubble.h.
std::array<double, BUBBLES_RCONST_DOUBLES> bubble_radius_constants(float r, const BubblePreset& preset);

class DeviceBubbleSubstep {
 public:
  /// Kernels and buffers for grid g with the driver settings s (copied). Reactions are
  /// configured without a solid (call configure_reactions for one).
  DeviceBubbleSubstep(Context& ctx, const GridDesc& g, const BubbleSystemSettings& s);

  // ---- per-bubble state ------------------------------------------------------------------
  /// Host bubbles -> b (DeviceBubbles::upload) plus ids (empty: 0..n-1), radius constants,
  /// empty trails and zero scratch. Synchronous.
  void upload_bubbles(DeviceBubbles& b, const BubbleParticles& p, std::span<const uint32_t> ids = {});
  /// Recomputes the radius constants of bubbles [first, first + radii.size()) from their
  /// radii (host) and uploads them (after bubbles were appended on the device).
  void set_radius_constants(uint32_t first, std::span<const float> radii);
  /// Grows the per-bubble buffers to b.capacity, keeping their contents (synchronous).
  void reserve(uint32_t capacity);
  /// Records the start of a grid step for the first n bubbles: own impulse = 0,
  /// begin_trail_step (self_induced.h).
  void begin_grid_step(Stream& s, uint32_t n);

  // ---- 1. grid -> bubble -----------------------------------------------------------------
  /// interpolate_velocity (grid_transfer.h) = sample_velocity_with_feedback: the scratch
  /// record's u (m/s) of every bubble and, with settings.water_feedback, du (m/s) and
  /// 1/M_a (1/kg) from the face impulses accumulated so far (reaction_feedback.h).
  void interpolate_velocity(Stream& s, const DeviceMac& u, const DeviceBubbles& b);
  /// compute_vorticity(g, u, omega, lo, hi): omega = curl u in cells [lo, hi] (clamped);
  /// other cells keep their values.
  void compute_vorticity(Stream& s, const DeviceMac& u, DeviceVorticity& omega, Vec3i lo, Vec3i hi);
  /// compute_vorticity over the whole grid.
  void compute_vorticity(Stream& s, const DeviceMac& u, DeviceVorticity& omega);
  /// interpolate_vorticity: the scratch record's omega (1/s) at every bubble and, when
  /// omega_xyz is given (>= 3 b.count floats), also there as x, y, z of bubble n at
  /// 3n..3n+2 (the layout of sph_pair_forces' omega_xyz, vorticity confinement).
  void interpolate_vorticity(Stream& s, const DeviceVorticity& omega, const DeviceBubbles& b,
                             Buffer* omega_xyz = nullptr);
  /// s_max of the CFL, max over bubbles of max(|v|, |u|) (m/s), u from interpolate_velocity.
  /// Records, SUBMITS and reads back the one float.
  float max_speed_now(Stream& s, const DeviceBubbles& b);

  // ---- 2. forces and integration ---------------------------------------------------------
  /// One substep of dt (s) for every bubble, BubbleSystem::substep's integration: FX..FZ
  /// hold the pair forces on entry (SPH-PAIR; zero without them) and F_nw on exit; v is
  /// updated; the scratch record's J (N s) gets the reaction impulse, the own impulse /
  /// trail the feedback state. step: the substep counter (disturbance key). others: uint
  /// per bubble, neighbours within the SPH radius (0 = lone, §4.3); nullptr = all lone.
  /// Slip-capped bubbles are counted on the device (counters()).
  void integrate(Stream& s, DeviceBubbles& b, float dt, uint64_t step, const Buffer* others);
  /// move_bubble of every bubble: x += v dt axis by axis with the domain walls and the
  /// obstacle cells of solid; non-finite results are counted (counters()).
  void move(Stream& s, DeviceBubbles& b, const DeviceSolids& solid, float dt);

  // ---- 3. reactions ----------------------------------------------------------------------
  /// ReactionAccumulator::configure: blocked faces of the solid (nullptr: none) and zero
  /// impulses (synchronous upload of the face masks).
  void configure_reactions(const SolidBoundary* solid);
  /// ReactionAccumulator::reset: zero face impulses and totals.
  void reset_reactions(Stream& s);
  /// ReactionAccumulator::add_impulses(p, J, dt) with force = the scratch record's J (N s)
  /// of every bubble at its current position; the driver passes dt = 1 (J is already an
  /// impulse, after integrate and after flag_popped). Gather per face, accumulated in
  /// double; the totals (reaction_totals) are accumulated too.
  void add_reaction_impulses(Stream& s, const DeviceBubbles& b, float dt);
  /// ReactionAccumulator::apply_to(a, dt_grid, rho): a_f += J_f / (rho dx^3 dt_grid).
  void apply_reactions(Stream& s, DeviceMac& accel, float dt_grid, float rho);
  /// Face impulses (N s) of axis a: doubles in MacVelocity::comp[a] layout.
  const Buffer& face_impulse(int a) const { return impulse_[size_t(a)]; }
  /// particle_impulse() (0..2) and dropped_impulse() (3..5), N s: SUBMITS and reads.
  std::array<double, 6> reaction_totals(Stream& s);

  // ---- 4. popping --------------------------------------------------------------------
  /// Popping test after the move: bubbles whose centre has phi > 0 (trilinear) are flagged
  /// and their momentum m_eff v goes to the scratch record's J (0 for the others).
  void flag_popped(Stream& s, const DeviceBubbles& b, const DeviceField& phi);
  /// Stable compaction of every per-bubble buffer (DeviceBubbles fields, ids, scratch,
  /// trail, radius constants) keeping the unflagged bubbles in order (exclusive scan of
  /// the keep flags + scatter). Records, SUBMITS and reads back only the counters (16 B:
  /// the kept count and the non-finite count of move, which throws NumericalError as the
  /// CPU substep does); sets b.count and returns the number removed.
  uint32_t remove_flagged(Stream& s, DeviceBubbles& b);

  // ---- drivers over many grid steps (DeviceBubbleSystem, sph_bubble_system.h) -------------
  /// Appends the host bubbles p (ids: one per bubble) at [b.count, b.count + p.size()):
  /// DeviceBubbles fields, ids, zero scratch, an empty trail (OwnTrail{}) and the radius
  /// constants; grows the buffers as needed and sets b.count. Synchronous uploads: the
  /// caller submits recorded work on these buffers first.
  void append_bubbles(DeviceBubbles& b, const BubbleParticles& p, std::span<const uint32_t> ids);
  /// The start-of-step pass over bubbles added from outside (BubbleSystem::advance): each
  /// position is clamped into the domain shrunk by the wall margin, and bubbles whose
  /// clamped cell is an obstacle of solid are flagged for remove_flagged.
  void clamp_and_flag_solid(Stream& s, DeviceBubbles& b, const DeviceSolids& solid);
  /// BubbleParticles::reorder(order) of every per-bubble buffer (DeviceBubbles fields, ids,
  /// scratch, trail, radius constants): record n becomes old record order[n]; order holds
  /// a permutation of [0, b.count) (uint, e.g. DeviceNeighborGrid::sorted).
  void reorder(Stream& s, DeviceBubbles& b, const Buffer& order);

  // ---- state access (tests, output) ------------------------------------------------------
  const Buffer& ids() const { return ids_; }
  /// The own-reaction trails (GpuOwnTrail per bubble).
  const Buffer& trails() const { return trail_; }
  const Buffer& scratch() const { return scratch_; }
  /// BUBBLES_COUNTERS uints (slip-capped, non-finite, kept, s_max bits); zeroed by
  /// reset_reactions.
  const Buffer& counters() const { return counters_; }
  const GridDesc& grid() const { return g_; }

 private:
  void bin(Stream& s, const DeviceBubbles& b);
  void compact_buffer(Stream& s, Buffer& data, Buffer& tmp, uint32_t n, uint32_t stride);
  void gather_buffer(Stream& s, const Buffer& order, Buffer& data, Buffer& tmp, uint32_t n, uint32_t stride);
  Buffer& sized(Buffer& b, size_t bytes);

  Context& ctx_;
  GridDesc g_;
  BubbleSystemSettings set_;
  Kernel k_sample_, k_vort_, k_vort_sample_, k_integrate_, k_move_, k_pop_, k_begin_, k_max_speed_;
  Kernel k_prepare_, k_boxsum_, k_gather_, k_apply_, k_totals_;
  Kernel k_compact_, k_clamp_, k_gather_order_;
  uint32_t capacity_ = 0;
  Buffer ids_, scratch_, trail_, rconst_;
  DeviceNeighborGrid bins_;  // bubbles by base cell (SPH-PAIR, sph_neighbor_grid.h)
  DeviceScan scan_;          // the keep flags' exclusive scan (compaction)
  Buffer counters_;
  // Reactions.
  bool masked_ = false;
  std::array<Buffer, 3> mask_, impulse_;
  Buffer totals_sum_, totals_, totals_partial_;
  std::array<Buffer, 3> base_;  // per bubble: centre of its stencil base cell (world m)
  Buffer coef_, mode_, near_a_, near_b_;
  // Scan / compaction scratch.
  Buffer keep_, offset_;
  Buffer tmp1_, tmp_ids_, tmp_scratch_, tmp_trail_, tmp_rconst_;
  Buffer dummy_;
};

}  // namespace bubbles::gpu
