#include "render/geometry/bubble_hash_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/core/parallel.h"


namespace bubbles::render {

namespace {
/// Cell edge in mean radii.
constexpr double kCellRadii = 4.0;
/// Isolation slack in radii: a query point within (1 + slack) r of an isolated sphere's
/// centre lies outside every other sphere by >= slack r (far above float hit rounding,
/// and the double distance test's ~1e-16 relative error).
constexpr double kIsolationSlack = 1e-3;
/// Expected neighbours per sphere above which isolation is not computed.
constexpr double kMaxIsolationNeighbours = 2.0;

struct CellRange {
  int lo[3], hi[3];  // inclusive
};
}  // namespace

void BubbleHashGrid::build(const float* packed, std::size_t count) {
  packed_ = packed;
  count_ = count;
  start_.clear();
  items_.clear();
  isolated_.clear();
  res_ = {};
  // Bounds and mean radius of the valid spheres (double accumulation).
  Vec3f lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  double rsum = 0.0;
  std::size_t valid = 0;
  for (std::size_t b = 0; b < count; ++b) {
    const float* s = packed + 4 * b;
    if (!(s[3] > 0.0f)) continue;
    const Vec3f c(s[0], s[1], s[2]);
    lo = vmin(lo, c - Vec3f(s[3]));
    hi = vmax(hi, c + Vec3f(s[3]));
    rsum += s[3];
    ++valid;
  }
  if (valid == 0) return;
  const Vec3f ext = vmax(hi - lo, Vec3f(1e-6f));
  // Cell edge: four mean radii (a typical sphere overlaps ~3 cells, a query scans ~8
  // spheres; smaller cells make the build memory-bound on random access), but no more
  // than ~4 cells per sphere over the bounds, and at most 2^26 cells in all.
  const double mean_r = rsum / double(valid);
  const double vol = double(ext.x) * ext.y * ext.z;
  double h = std::max(kCellRadii * mean_r, std::cbrt(vol / (4.0 * double(valid))));
  h = std::max(h, std::cbrt(vol / double(1 << 26)));
  cell_ = float(h);
  min_ = lo;
  for (int a = 0; a < 3; ++a) res_[a] = std::max(1, int(std::ceil(double(ext[a]) / h)));
  const auto range = [&](const float* s) {
    CellRange r;
    for (int a = 0; a < 3; ++a) {
      r.lo[a] = clampv(int(std::floor((s[a] - s[3] - min_[a]) / cell_)), 0, res_[a] - 1);
      r.hi[a] = clampv(int(std::floor((s[a] + s[3] - min_[a]) / cell_)), 0, res_[a] - 1);
    }
    return r;
  };
  const std::size_t ncells = std::size_t(res_.volume());
  start_.assign(ncells + 1, 0);
  const auto cell_index = [&](int i, int j, int k) {
    return std::size_t(i) + std::size_t(res_.x) * (std::size_t(j) + std::size_t(res_.y) * std::size_t(k));
  };
  // Pass 1: count entries per cell. Serial: the passes are bound by random access to the
  // cell arrays, which a second core does not speed up; serial order is deterministic.
  // Calls f(sphere, cell) for every cell a sphere's box overlaps, spheres in order.
  auto for_each_entry = [&](auto&& f) {
    for (std::size_t b = 0; b < count; ++b) {
      const float* s = packed + 4 * b;
      if (!(s[3] > 0.0f)) continue;
      const CellRange r = range(s);
      for (int k = r.lo[2]; k <= r.hi[2]; ++k)
        for (int j = r.lo[1]; j <= r.hi[1]; ++j)
          for (int i = r.lo[0]; i <= r.hi[0]; ++i) f(b, cell_index(i, j, k));
    }
  };
  for_each_entry([&](std::size_t, std::size_t c) { ++start_[c + 1]; });
  for (std::size_t c = 0; c < ncells; ++c) start_[c + 1] += start_[c];
  items_.resize(start_[ncells]);
  // Pass 2: scatter, in sphere order within a cell.
  std::vector<uint32_t> fill(start_.begin(), start_.end() - 1);
  for_each_entry([&](std::size_t b, std::size_t c) { items_[fill[c]++] = uint32_t(b); });
  // Isolation: every sphere j within r + r_j + 2 s of sphere b overlaps b's box grown by
  // 2 s, so it is listed in a cell of that box's range (grown by 1e-3 cells more, beyond
  // the float rounding of the cell coordinates).
  // Skipped (no sphere marked) when the spheres are so dense that few would be isolated:
  // expected neighbours within 2 mean radii lambda = N (4/3) pi (2 r)^3 / V > 2, i.e. an
  // isolated share e^-lambda < 14 % (the pass then costs more than it saves).
  isolated_.assign(count, 0);
  const double lambda = double(valid) * (4.0 / 3.0) * 3.141592653589793 * std::pow(2.0 * mean_r, 3.0) / vol;
  if (lambda > kMaxIsolationNeighbours) return;
  parallel_for(int64_t(count), [&](int64_t q) {
    const std::size_t b = std::size_t(q);
    const float* s = packed + 4 * b;
    if (!(s[3] > 0.0f)) return;
    const double slack = kIsolationSlack * double(s[3]);
    const double grow = double(s[3]) + 2.0 * slack + 1e-3 * double(cell_);
    int clo[3], chi[3];
    for (int a = 0; a < 3; ++a) {
      clo[a] = clampv(int(std::floor((double(s[a]) - grow - double(min_[a])) / double(cell_))), 0, res_[a] - 1);
      chi[a] = clampv(int(std::floor((double(s[a]) + grow - double(min_[a])) / double(cell_))), 0, res_[a] - 1);
    }
    for (int k = clo[2]; k <= chi[2]; ++k)
      for (int j = clo[1]; j <= chi[1]; ++j)
        for (int i = clo[0]; i <= chi[0]; ++i) {
          const std::size_t c = cell_index(i, j, k);
          for (uint32_t n = start_[c]; n < start_[c + 1]; ++n) {
            if (items_[n] == uint32_t(b)) continue;
            const float* o = packed + 4 * std::size_t(items_[n]);
            const double dx = double(o[0]) - s[0], dy = double(o[1]) - s[1], dz = double(o[2]) - s[2];
            const double reach = double(s[3]) + double(o[3]) + 2.0 * slack;
            if (dx * dx + dy * dy + dz * dz < reach * reach) return;  // a neighbour: not isolated
          }
        }
    isolated_[b] = 1;
  });
}

std::size_t BubbleHashGrid::isolated_count() const {
  std::size_t n = 0;
  for (const uint8_t f : isolated_) n += f;
  return n;
}

int64_t BubbleHashGrid::find_containing(const Vec3f& p, int64_t exclude) const {
  if (items_.empty()) return -1;
  if (exclude >= 0 && std::size_t(exclude) < count_ && isolated_[std::size_t(exclude)]) {
    // Near an isolated sphere's wall: no other sphere reaches p (see kIsolationSlack).
    const float* s = packed_ + 4 * std::size_t(exclude);
    const double dx = double(p.x) - s[0], dy = double(p.y) - s[1], dz = double(p.z) - s[2];
    const double reach = double(s[3]) * (1.0 + kIsolationSlack);
    if (dx * dx + dy * dy + dz * dz <= reach * reach) return -1;
  }
  int c[3];
  for (int a = 0; a < 3; ++a) {
    const float f = std::floor((p[a] - min_[a]) / cell_);
    if (!(f >= 0.0f) || f >= float(res_[a])) return -1;  // outside the bounds (or NaN)
    c[a] = int(f);
  }
  const std::size_t cell = std::size_t(c[0]) + std::size_t(res_.x) * (std::size_t(c[1]) + std::size_t(res_.y) * std::size_t(c[2]));
  const uint32_t end = start_[cell + 1];
  for (uint32_t n = start_[cell]; n < end; ++n) {
    const float* s = packed_ + 4 * std::size_t(items_[n]);
    // Double: the test decides CSG membership of points that lie on another sphere.
    const double dx = double(p.x) - s[0], dy = double(p.y) - s[1], dz = double(p.z) - s[2];
    if (!(dx * dx + dy * dy + dz * dz < double(s[3]) * double(s[3]))) continue;
    const uint32_t b = items_[n];
    if (int64_t(b) != exclude) return int64_t(b);
  }
  return -1;
}

}  // namespace bubbles::render
