#pragma once
/// The SPH neighbour grid on the device: NeighborGrid (sim/sph/neighbor_grid.h) built by
/// the same counting sort, with bit-identical results:
///   1. clamped cell of every particle (the CPU's float ops: floor((x - o) * (1/cell)),
///      1/cell rounded on the host), 2. per-cell counts (integer atomics),
///   3. exclusive prefix scan (DeviceScan, sph_scan.h), 4. scatter through atomic
///      per-cell cursors, 5. segmented sort of every cell's range ascending (insertion
///      sort per thread for <= 32 particles, a workgroup merge sort for crowded cells),
///   6. positions gathered into sorted-slot order (for the queries).
/// Cell index space x-fastest: c = cx + dims.x (cy + dims.y cz). Particles outside the
/// grid are clamped into the border cells, as on the CPU.
///
/// The grid also owns the pipelines of the gathers that walk it (sph_pair.h), so those
/// launchers need only a Stream.
#include <array>
#include <cstdint>
#include <vector>

#include "sim/core/vec.h"
#include "sim/vulkan/device_bubbles.h"
#include "sim/vulkan/scan.h"
#include "sim/vulkan/vulkan_context.h"

namespace bubbles::gpu {

/// Pipelines of the neighbour queries owned by a DeviceNeighborGrid (see sph_pair.h).
enum class SphQuery { DensityPack, Density, PairPack, PairForces };

class DeviceNeighborGrid {
 public:
  explicit DeviceNeighborGrid(Context& ctx);

  /// Records the build from the positions of b's first b.count particles into cells of
  /// edge cell_size (m) of a dims grid whose cell (0,0,0) has its lower corner at origin
  /// (world m). Same checks as NeighborGrid::build (cell_size > 0, dims >= 1, < 2^32 cells).
  void build(Stream& s, const DeviceBubbles& b, Vec3f origin, float cell_size, Vec3i dims);
  /// Same, from any float position buffers x, y, z (world m) holding n entries each (e.g.
  /// bubbles binned by simulation-grid cell). Buffers passed to a build must stay alive
  /// until the stream is submitted.
  void build(Stream& s, const Buffer& x, const Buffer& y, const Buffer& z, uint32_t n, Vec3f origin,
             float cell_size, Vec3i dims);

  /// Per cell + 1 (uint32): first sorted slot of each cell; the last entry = particles.
  Buffer cell_start;
  /// Per sorted slot (uint32): particle index; ascending inside each cell.
  Buffer sorted;
  /// Per particle (uint32): linear cell index.
  Buffer particle_cell;
  /// Per sorted slot (float, world m): position of particle sorted[s] (NeighborGrid::sorted_x/y/z).
  Buffer sorted_x, sorted_y, sorted_z;
  Vec3f origin{};          ///< lower corner of cell (0,0,0) (world m)
  float cell_size = 1.0f;  ///< cell edge (m)
  Vec3i dims{1, 1, 1};     ///< cells per axis
  uint32_t particles = 0;  ///< particles sorted by the last build

  /// Number of cells.
  uint32_t cells() const { return uint32_t(dims.volume()); }
  /// The context the grid was made with.
  Context& context() const { return ctx_; }
  /// Pipeline of a query that walks this grid (used by sph_pair.cpp).
  const Kernel& query_kernel(SphQuery q) const {
    switch (q) {
      case SphQuery::DensityPack: return density_pack_;
      case SphQuery::Density: return density_;
      case SphQuery::PairPack: return pack_;
      default: return pair_;
    }
  }
  /// A 16-byte buffer bound where a query's optional buffer is absent.
  const Buffer& dummy() const { return dummy_; }
  /// Per-slot scratch of the queries (k = 0, 1, 2: three vec4 per slot, see
  /// sph_pair_pack.comp and sph_pair_pack_density.comp), sized for the last build's particles. Query scratch, not grid
  /// state, hence usable through a const grid.
  Buffer& query_scratch(int k) const { return pack_buffers_[size_t(k)]; }

 private:
  void ensure(Buffer& b, size_t bytes);
  Context& ctx_;
  Kernel cells_, scatter_, sort_small_, sort_big_, gather_;
  Kernel density_pack_, density_, pack_, pair_;
  DeviceScan scan_;
  Buffer cursor_, scratch_, big_, dummy_;
  mutable std::array<Buffer, 3> pack_buffers_;
  std::vector<Buffer> retired_;  // outgrown buffers, kept for commands not yet submitted
};

}  // namespace bubbles::gpu
