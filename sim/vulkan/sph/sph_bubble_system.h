#pragma once
/// BubbleSystem::advance (sim/sph/bubble_system.h) on the device over many grid steps:
/// the bubbles, their ids, own-reaction trails and radius constants live in device
/// buffers (DeviceBubbles + DeviceBubbleSubstep); the host BubbleSystem only does what is
/// inherently sequential host work, through its detached hooks:
///   - emission (its Pcg32 emitter streams): emit_detached returns the step's new bubbles,
///     which are appended on the device (upload at [count, count + k));
///   - escaped air of the particle level set: add_escaped -> escaped_detached -> append;
///   - the clock, substep counter (disturbance key) and capped totals: finish_detached_step.
/// Per advance() (one grid step), in BubbleSystem::advance's order:
///   emit (host) + append; reset reactions; clamp into the domain and drop bubbles in
///   obstacle cells (remove_flagged); bounds (device min/max reduction: box, r_min, r_max;
///   exact, so the host lattice bubble_neighbor_lattice equals the CPU's); neighbour grid
///   over the box and the reorder of every per-bubble buffer by its cell order; start of
///   the grid step (own impulses, trails); omega = curl u on the whole grid (the CPU
///   evaluates it lazily by box: the same values where sampled);
///   substeps until dt_grid is covered (CFL dt from max_speed_now and r_min, as the CPU):
///     bounds + u at bubbles + s_max (one submit, 48 bytes read) -> neighbour grid ->
///     omega at bubbles -> sph_forces_sorted (pair forces, neighbour counts = lone test)
///     -> integrate -> reactions -> move -> pop -> reactions -> remove_flagged (one submit,
///     ~20 bytes read: kept count, non-finite count, neighbour-capped count);
///   apply_reactions into external_accel; reaction totals and the slip-capped count
///   (one submit, 64 bytes read).
/// r_min / r_max: computed on the device at every substep start (after the last pop),
/// which is exactly the CPU's cached r_min_ / r_max_ (refreshed after every add/remove).
/// Results match the CPU to float rounding (the same kernels as sph_bubble_substep.h and
/// sph_pair.h; the neighbour grid and hence the storage order and sum orders are bit
/// identical while the positions agree bit for bit, and stay close otherwise).
/// Assumes a static solid (the one given to the constructor; the CPU reconfigures its
/// reactions when it changes).
/// Units SI; positions world m; bubble index n in [0, size()).
#include <cstdint>
#include <vector>

#include "sim/grid/mac_grid.h"
#include "sim/levelset/particle_level_set.h"
#include "sim/sph/bubble_system.h"
#include "sim/vulkan/device_bubbles.h"
#include "sim/vulkan/device_grid.h"
#include "sim/vulkan/sph/sph_bubble_substep.h"
#include "sim/vulkan/sph/sph_neighbor_grid.h"
#include "sim/vulkan/vulkan_context.h"

namespace bubbles::gpu {

/// The SPH bubble set of a BubbleSystem stepped on the device (see the file comment).
class DeviceBubbleSystem {
 public:
  /// Device state for grid g inside solid (copied: the emitters' obstacle test and the
  /// reactions' blocked faces), driven for `host` (kept by reference: its settings, emitters,
  /// ids and clock; it must outlive this object). host's current bubbles and ids are
  /// uploaded (with empty trails), so start from a host that has not advanced yet for
  /// exact parity with a host-only run.
  DeviceBubbleSystem(Context& ctx, const GridDesc& g, const SolidBoundary& solid, BubbleSystem& host);

  /// BubbleSystem::advance over one grid step dt_grid (s) in the water velocity u (m/s,
  /// MAC faces of g), water level set phi (cells of g; count 0: nothing pops), inside the
  /// device copy `solids` of the constructor's solid. ADDS the reactions to external_accel
  /// (m/s^2) as J_f / (rho_water dx^3 dt_grid). Submits s (work recorded before is run
  /// first) a few times per substep and reads back only small counts (file comment);
  /// on return everything is submitted. Returns the CPU's BubbleStepStats.
  BubbleStepStats advance(Stream& s, const DeviceSolids& solids, const DeviceMac& u, const DeviceField& phi,
                          float dt_grid, DeviceMac& external_accel, float rho_water);
  /// BubbleSystem::add_escaped on the device: the escaped AIR particles (sign > 0) become
  /// bubbles at rest appended after the live ones (cap refusals counted by the host and
  /// reported in the next advance's refused_cap). Returns how many were added. Synchronous.
  size_t add_escaped(const std::vector<EscapedParticle>& escaped);
  /// Writes the device bubbles and ids into host (BubbleSystem::restore_particles: its
  /// trails become empty), for output and frames.
  void download(BubbleSystem& host) const;
  /// Device bubbles -> p and ids (tests, output).
  void download(BubbleParticles& p, std::vector<uint32_t>& ids) const;
  /// Live bubbles.
  uint32_t size() const { return b_.count; }
  /// The device bubbles (the first size() are live).
  const DeviceBubbles& bubbles() const { return b_; }
  /// The per-bubble pipeline and its state (ids, trails, scratch, counters).
  const DeviceBubbleSubstep& substep_kernels() const { return sub_; }

 private:
  struct Bounds {
    Vec3f lo, hi;
    float r_min = 0, r_max = 0;
  };
  void record_bounds(Stream& s);         // bounds_ <- box and radius range of the live bubbles
  Bounds read_bounds() const;            // after a submit
  void build_neighbors(Stream& s, const Bounds& bd);  // ngrid_ over bd's box (CPU lattice)
  void ensure_capacity();                // others_, omega_xyz_ sized for b_.capacity
  void append(const DetachedBubbles& d); // d's bubbles after the live ones

  Context& ctx_;
  GridDesc g_;
  SolidBoundary solid_;
  BubbleSystem& host_;
  BubbleSystemSettings set_;
  DeviceBubbleSubstep sub_;
  DeviceBubbles b_;
  DeviceNeighborGrid ngrid_;
  DeviceVorticity w_;
  Kernel k_bounds_;
  Buffer bounds_, capped_, others_, omega_xyz_;
};

}  // namespace bubbles::gpu
