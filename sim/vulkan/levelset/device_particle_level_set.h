#pragma once
/// The particle level set's particles on the device (Enright et al. 2002), mirroring
/// ParticleLevelSet (sim/levelset/particle_level_set.h): SoA buffers x, y, z, radius
/// (float, world m) and sign (int32, +-1), in the host set's storage order. advect,
/// correct, adjust_radii and take_escaped run on the device; seeding and reseeding
/// (random, once per reseed interval) stay on the host: download(), reseed with
/// ParticleLevelSet, upload().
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
  GpuPlsParams params() const;
  uint32_t groups() const;
  uint32_t read_word(const Buffer& b, uint32_t index) const;

  Context& ctx_;
  GridDesc grid_;
  PlsParams pls_;
  uint64_t seed_ = 0, generation_ = 0;
  uint32_t n_ = 0, capacity_ = 0;
  Soa a_, b_;  // a_: the particles; b_: compaction target
  Buffer flags_, scan_, keys_, escaped_;
  DeviceScan prefix_;
  ParticleBinning binning_;
  Kernel advect_, compact_, escape_flags_, correct_keys_, correct_gather_, adjust_radii_;
};

}  // namespace bubbles::gpu
