#pragma once
/// Uniform-cell neighbour search for the SPH bubbles, built by counting sort so the same
/// algorithm runs as a compute shader (Green 2008, "Particle simulation using CUDA";
/// Hoetzlein 2014, "Fast fixed-radius nearest neighbors"):
///   1. cell id of every particle (clamped to the grid),
///   2. per-cell counts (integer atomics),
///   3. exclusive prefix scan of the counts -> cell_start,
///   4. scatter each particle index into its cell's range (atomic cursor per cell),
///   5. sort each cell's range ascending (a segmented sort), which makes the result
///      independent of the scatter order and hence of the thread count and schedule.
/// The cell index space is x-fastest: c = cx + dims.x * (cy + dims.y * cz), as Array3.
///
/// Cell size rule: queries are exact for ANY radius (the cell range searched covers the
/// query ball), but they touch at most 3x3x3 cells only when the query radius is at most
/// the cell size. So choose cell_size >= the largest interaction radius in use: with
/// adaptive radii the largest support, e.g. max_i h(r_i), or r_i + r_j <= 2 max r for the
/// cohesion kernel of Hong et al. 2008, eq. (8).
///
/// Particles outside the grid are clamped into the border cells; they are still found by
/// every query whose ball reaches them (the clamped query range includes those cells).
#include <cstdint>
#include <span>
#include <vector>
#include "sim/core/vec.h"
#include "sim/sph/bubble_particles.h"

namespace bubbles {

/// Grid resolution (cells per axis, each >= 1) that covers the box [lo, hi] (world m)
/// with cubic cells of edge cell_size (m) starting at lo.
Vec3i neighbor_grid_dims_for_box(Vec3f lo, Vec3f hi, float cell_size);

/// The cell grid and the particles sorted by cell. Rebuilt whenever particles move.
class NeighborGrid {
 public:
  /// Sorts the particles of p into cells of edge cell_size (m) of a grid with dims cells
  /// whose cell (0,0,0) has its lower corner at origin (world m).
  void build(const BubbleParticles& p, Vec3f origin, float cell_size, Vec3i dims);
  /// Same, from raw position arrays x, y, z (world m) of equal length.
  void build(std::span<const float> x, std::span<const float> y, std::span<const float> z, Vec3f origin,
             float cell_size, Vec3i dims);

  /// Calls f(j, r_vec, dist2) for every particle j with dist2 = |x - x_j|^2 < radius^2,
  /// r_vec = x - x_j (m), dist2 (m^2), j its index in the particle arrays given to build.
  /// A particle sitting at x (e.g. the querying particle itself) is included. Visit order
  /// is deterministic: ascending cell index, ascending j inside a cell. radius (m) <= 0
  /// finds nothing.
  template <class F>
  void for_each_neighbor(Vec3f x, float radius, F&& f) const;

  /// Clamped cell coordinates (in [0, dims-1] per axis) of the point x (world m). NaN
  /// components map to 0.
  Vec3i cell_coord(Vec3f x) const;
  /// Linear cell index (x-fastest) of cell coordinates c (must be inside the grid).
  uint32_t cell_index(Vec3i c) const { return uint32_t(c.x + int64_t(dims_.x) * (c.y + int64_t(dims_.y) * c.z)); }

  /// First sorted slot of every cell, plus a final entry = particle count (cells + 1
  /// entries). Particles of cell c occupy slots [cell_start[c], cell_start[c+1]).
  std::span<const uint32_t> cell_start() const { return cell_start_; }
  /// Number of particles in cell c (linear index).
  uint32_t cell_count(uint32_t c) const { return cell_start_[c + 1] - cell_start_[c]; }
  /// Particle index held in each sorted slot (particle count entries).
  std::span<const uint32_t> sorted_indices() const { return sorted_; }
  /// Linear cell index of every particle, in particle order (particle count entries).
  std::span<const uint32_t> particle_cells() const { return cell_of_; }
  /// Positions (world m) of the particles in sorted-slot order: slot s holds particle
  /// sorted_indices()[s] (particle count entries each). The storage continues with
  /// kSortedPad readable zero entries, so a vector load of up to kSortedPad floats that
  /// starts at a valid slot stays inside the allocation.
  std::span<const float> sorted_x() const { return {sx_.data(), sorted_.size()}; }
  std::span<const float> sorted_y() const { return {sy_.data(), sorted_.size()}; }  ///< see sorted_x
  std::span<const float> sorted_z() const { return {sz_.data(), sorted_.size()}; }  ///< see sorted_x
  /// Readable padding after the sorted positions (floats), see sorted_x().
  static constexpr size_t kSortedPad = 8;

  /// Lower corner of cell (0,0,0) (world m).
  Vec3f origin() const { return origin_; }
  /// Cell edge length (m).
  float cell_size() const { return cell_size_; }
  /// Cells per axis.
  Vec3i dims() const { return dims_; }
  /// Number of cells.
  int64_t cell_total() const { return dims_.volume(); }
  /// Number of particles sorted by the last build.
  size_t particle_count() const { return sorted_.size(); }

 private:
  int axis_cell(float x, int axis) const;

  Vec3f origin_{};
  float cell_size_ = 1.0f;
  float inv_cell_size_ = 1.0f;
  Vec3i dims_{1, 1, 1};
  std::vector<uint32_t> cell_of_;     // per particle: linear cell index
  std::vector<uint32_t> cell_start_;  // per cell + 1: first sorted slot
  std::vector<uint32_t> sorted_;      // per sorted slot: particle index
  std::vector<float> sx_, sy_, sz_;   // per sorted slot: position (world m), for the queries
};

inline int NeighborGrid::axis_cell(float x, int axis) const {
  // floor((x - origin) / cell_size) clamped to [0, dims - 1] in float before the cast (no
  // overflow; NaN -> 0), without the floor: floor(q) > 0 iff q >= 1, and for q >= 1
  // floor(q) < hi iff q < hi (hi an integer) and int(q) = floor(q).
  const float q = (x - origin_[axis]) * inv_cell_size_;
  const float hi = float(dims_[axis] - 1);
  return !(q >= 1.0f) ? 0 : (q < hi ? int(q) : dims_[axis] - 1);
}

inline Vec3i NeighborGrid::cell_coord(Vec3f x) const { return {axis_cell(x.x, 0), axis_cell(x.y, 1), axis_cell(x.z, 2)}; }

template <class F>
void NeighborGrid::for_each_neighbor(Vec3f x, float radius, F&& f) const {
  if (!(radius > 0.0f) || sorted_.empty()) return;
  const float r2 = radius * radius;
  // The searched cell range is padded by a relative 1e-4 so that float rounding in
  // x +- radius can never drop a cell that holds a particle passing the distance test.
  const float pad = radius * 1.0001f;
  const Vec3i lo = cell_coord(x - Vec3f(pad)), hi = cell_coord(x + Vec3f(pad));
  for (int k = lo.z; k <= hi.z; ++k) {
    for (int j = lo.y; j <= hi.y; ++j) {
      // Cells lo.x..hi.x of one row are consecutive, so their particles are one slot range.
      const uint32_t row = cell_index({0, j, k});
      const uint32_t begin = cell_start_[row + uint32_t(lo.x)], end = cell_start_[row + uint32_t(hi.x) + 1];
      for (uint32_t s = begin; s < end; ++s) {
        const Vec3f r_vec{x.x - sx_[s], x.y - sy_[s], x.z - sz_[s]};
        const float d2 = dot(r_vec, r_vec);
        if (d2 < r2) f(sorted_[s], r_vec, d2);
      }
    }
  }
}

}  // namespace bubbles
