#pragma once
/// Uniform grid over a set of spheres (packed x, y, z, r as RenderFrame::bubbles) that
/// answers "is this point inside any / any other sphere" with one cell lookup: every
/// sphere is listed in every cell its bounding box overlaps (counting sort, two passes).
/// The cell size adapts to the mean radius and the bounds' volume, so 1 M bubbles of
/// mixed radii stay within a few entries per bubble (4 bytes each, plus 4 bytes per cell
/// and 1 per sphere; the spheres are read from the caller's buffer). (Copying each
/// entry's x, y, z, r into the lists, 5x the memory, measured no faster.) A sphere that no other comes within
/// 2e-3 of its radius of is marked isolated at build: a query excluding it from a point
/// within 1e-3 r of its centre's sphere (a hit on its wall) is answered without the grid
/// (not computed when the spheres are dense: > 2 expected neighbours each).
/// Immutable after build; thread-safe.
#include <cstdint>
#include <vector>
#include "sim/core/vec.h"

namespace bubbles::render {

class BubbleHashGrid {
 public:
  BubbleHashGrid() = default;
  /// Builds over `count` spheres read from `packed` (4 floats each: x, y, z, r in m).
  /// Spheres with r <= 0 are left out. `packed` must outlive the grid.
  void build(const float* packed, std::size_t count);

  /// Index of a sphere that strictly contains p (|p - c| < r), other than `exclude`;
  /// -1 if none. World space (m).
  int64_t find_containing(const Vec3f& p, int64_t exclude = -1) const;
  /// True if p lies strictly inside a sphere other than `exclude`.
  bool inside_any(const Vec3f& p, int64_t exclude = -1) const { return find_containing(p, exclude) >= 0; }

  /// Cell edge (m), cells per axis and total list entries (for tests and logs).
  float cell_size() const { return cell_; }
  Vec3i resolution() const { return res_; }
  std::size_t entries() const { return items_.size(); }
  /// Bytes the grid holds (cell offsets, entries, isolation flags).
  std::size_t bytes() const { return start_.size() * 4 + items_.size() * 4 + isolated_.size(); }
  /// Spheres marked isolated (for tests and logs).
  std::size_t isolated_count() const;

 private:
  const float* packed_ = nullptr;
  std::size_t count_ = 0;
  Vec3f min_{};
  float cell_ = 1.0f;
  Vec3i res_{};
  std::vector<uint32_t> start_;  ///< per cell (x fastest) + 1: offsets into items_
  std::vector<uint32_t> items_;  ///< sphere indices, grouped by cell
  /// Per sphere: 1 if every other sphere j has |c - c_j| >= r + r_j + 2 s (s = kIsolationSlack r).
  std::vector<uint8_t> isolated_;
};

}  // namespace bubbles::render
