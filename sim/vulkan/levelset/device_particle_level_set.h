#pragma once
/// The particle level set's particles on the device (Enright et al. 2002), mirroring
/// ParticleLevelSet (sim/levelset/particle_level_set.h): SoA buffers x, y, z, radius
/// (float, world m) and sign (int32, +-1), in the host set's storage order. advect,
/// correct, adjust_radii, take_escaped and reseed run on the device; the first seeding
/// stays on the host (ParticleLevelSet::seed, then the constructor or upload()).
#include <cstdint>
#include <vector>

#include "shaders/layout.h"
#include "sim/levelset/particle_level_set.h"
#include "sim/vulkan/device_grid.h"
#include "sim/vulkan/levelset/particle_binning.h"
#include "sim/vulkan/scan.h"
#include "sim/vulkan/vulkan_context.h"

namespace bubbles::gpu {

/// A ParticleLevelSet's particles and the kernels that move and use them
/// (levelset_pls_*), with the scan and binning they need.
class DeviceParticleLevelSet {
 public:
  /// Device copy of `host` (same grid and PlsParams; uploads its particles).
  DeviceParticleLevelSet(Context& ctx, const ParticleLevelSet& host);

  /// Replaces the device particles by host's (synchronous). Commands already recorded
  /// against this set must have been submitted (buffers may be reallocated).
  void upload(const ParticleLevelSet& host);
  /// host.restore(the device particles, with the seed and generation of the last upload)
  /// (synchronous; sees only submitted work: submit the stream first).
  void download(ParticleLevelSet& host) const;

  /// ParticleLevelSet::advect(vel, dt): Ralston's RK3 through the trilinear MAC velocity
  /// (m/s) over dt (s), clamped to the domain. With drop_particles_leaving_domain the
  /// particles the clamp moved are removed (stable compaction): that needs the new count,
  /// so the stream (with whatever was recorded before) is submitted, one uint read back
  /// and the compaction recorded; otherwise only records.
  void advect(Stream& s, const DeviceMac& vel, float dt);

  /// ParticleLevelSet::correct(phi): phi+ / phi- rebuild from the escaped particles
  /// (s*phi(x_p) < -r_p), done as a gather over a counting sort of those particles by
  /// their base cell (cell c reads the particles binned at c - {0,1}^3 in index order,
  /// so phi is bit-identical to the CPU's). Submits the stream and reads back one uint:
  /// the number of escaped particles that corrected (returned).
  int correct(Stream& s, DeviceField& phi);

  /// ParticleLevelSet::adjust_radii(phi): r_p = clamp(s*phi(x_p), r_min, r_max). Records.
  void adjust_radii(Stream& s, const DeviceField& phi);

  /// ParticleLevelSet::escaped(phi).size(): the particles of either sign outside their
  /// side by more than escape_factor r_p, counted (nothing removed). Submits `s` and
  /// reads back one uint.
  uint32_t count_escaped(Stream& s, const DeviceField& phi);

  /// ParticleLevelSet::take_escaped(phi, sign): the particles of sign `sign` (+1 air, -1
  /// water, 0 both) with s*phi(x_p) < -escape_factor r_p, in storage order, removed from the set
  /// (flag, prefix scan, scatter). Submits the stream; reads back the count and the list.
  std::vector<EscapedParticle> take_escaped(Stream& s, const DeviceField& phi, int sign);

  /// ParticleLevelSet::reseed(phi) (Enright et al. 2002): drops particles with |phi(x_p)|
  /// > band + half a cell diagonal, trims seeding (cell, sign) buckets holding more than
  /// particles_per_cell (the deepest non-escaped go), tops up those holding fewer from
  /// the CPU's Pcg32 streams keyed by (seed, generation, bucket) with the same attraction
  /// steps, and orders the particles by cell (stable). Same particles in the same order
  /// as the CPU: bitwise where the device rounds / and sqrt exactly (lavapipe), else within
  /// those roundings. Integer atomics only (counting sorts, scans). Submits the stream twice
  /// and reads back three uints (kept, new slots, final count).
  void reseed(Stream& s, const DeviceField& phi);
  /// The count of (re)seedings so far (ParticleLevelSet::State::generation).
  uint64_t generation() const { return generation_; }

  /// Number of particles.
  uint32_t size() const { return n_; }
  /// The SoA buffers (first size() elements valid): x, y, z, radius (m), sign (int32).
  const Buffer& x() const { return a_.x; }
  const Buffer& y() const { return a_.y; }
  const Buffer& z() const { return a_.z; }
  const Buffer& radius() const { return a_.r; }
  const Buffer& sign() const { return a_.s; }

 private:
  struct Soa {
    Buffer x, y, z, r, s;
  };
  /// SoA buffers for `capacity` particles.
  Soa allocate_soa(uint32_t capacity) const;
  /// flags_, keys_, scan_, escaped_ for capacity_ particles.
  void allocate_scratch();
  GpuPlsParams params() const;
  GpuPlsReseedParams reseed_params() const;
  uint32_t groups() const;
  uint32_t read_word(const Buffer& b, uint32_t index) const;

  Context& ctx_;
  GridDesc grid_;
  PlsParams pls_;
  int ppc_ = 0;
  uint64_t seed_ = 0, generation_ = 0;
  uint32_t n_ = 0, capacity_ = 0;
  Soa a_, b_;  // a_: the particles; b_: compaction target
  Buffer flags_, scan_, keys_, escaped_;
  DeviceScan prefix_;
  ParticleBinning binning_;
  Kernel advect_, compact_, escape_flags_, correct_keys_, correct_gather_, adjust_radii_;
  // Reseeding: kernels, s*phi per particle, bucket needs and their scan, the new
  // particles' slots (cand_, placed flags, their scan) and the cell keys of the final sort.
  Kernel reseed_keys_, reseed_trim_, reseed_seed_, reseed_append_, reseed_cell_keys_, reseed_gather_;
  Buffer sphi_, need_, offset_, placed_, placed_scan_, cell_keys_;
  Soa cand_;
  std::vector<Buffer> retired_;  // outgrown reseeding scratch (see ensure_capacity)
};

}  // namespace bubbles::gpu
