// The voxel baseline of `bubbles bench render` (see voxel_baseline.h).
#include "render/bench/voxel_baseline.h"

#include <openvdb/openvdb.h>
#include <openvdb/math/Ray.h>
#include <openvdb/tools/Composite.h>
#include <openvdb/tools/ParticlesToLevelSet.h>
#include <openvdb/tools/RayIntersector.h>
#include <openvdb/tools/SignedFloodFill.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include "sim/core/error.h"
#include "sim/core/timer.h"

namespace bubbles::render {
namespace {

// The particle list ParticlesToLevelSet reads (its documented interface): bubbles packed
// x, y, z, r as RenderFrame::bubbles, read in place.
class BubbleParticleList {
 public:
  using PosType = openvdb::Vec3R;
  explicit BubbleParticleList(const std::vector<float>& b) : b_(b) {}
  size_t size() const { return b_.size() / 4; }
  void getPos(size_t n, openvdb::Vec3R& p) const { p = openvdb::Vec3R(b_[4 * n], b_[4 * n + 1], b_[4 * n + 2]); }
  void getPosRad(size_t n, openvdb::Vec3R& p, openvdb::Real& r) const {
    getPos(n, p);
    r = b_[4 * n + 3];
  }

 private:
  const std::vector<float>& b_;
};

openvdb::FloatGrid::Ptr make_level_set(double voxel_size, float half_width_voxels) {
  openvdb::FloatGrid::Ptr g = openvdb::FloatGrid::create(float(half_width_voxels * voxel_size));
  g->setTransform(openvdb::math::Transform::createLinearTransform(voxel_size));
  g->setGridClass(openvdb::GRID_LEVEL_SET);
  return g;
}

// Water SDF at every voxel centre of the box inside the narrow band, parallel over z
// slabs into per-slab grids merged at the end; then the inside is sign-flooded.
openvdb::FloatGrid::Ptr sample_water(const AnalyticWater& water, const Vec3f& lo, const Vec3f& hi, double vs,
                                     float half_width_voxels) {
  openvdb::FloatGrid::Ptr grid = make_level_set(vs, half_width_voxels);
  const float band = grid->background();
  const openvdb::Coord c0(int(std::floor(lo.x / vs)), int(std::floor(lo.y / vs)), int(std::floor(lo.z / vs)));
  const openvdb::Coord c1(int(std::ceil(hi.x / vs)), int(std::ceil(hi.y / vs)), int(std::ceil(hi.z / vs)));
  // Tasks over z blocks aligned to leaf nodes (8 voxels), so the parts share no leaf.
  const auto block_of = [](int k) { return k >= 0 ? k / 8 : -((7 - k) / 8); };
  const int b0 = block_of(c0.z()), blocks = block_of(c1.z()) - b0 + 1;
  std::vector<openvdb::FloatGrid::Ptr> parts(size_t(std::max(1, blocks)));
  tbb::parallel_for(tbb::blocked_range<int>(0, blocks, 1), [&](const tbb::blocked_range<int>& r) {
    for (int b = r.begin(); b != r.end(); ++b) {
      openvdb::FloatGrid::Ptr part = make_level_set(vs, half_width_voxels);
      openvdb::FloatGrid::Accessor acc = part->getAccessor();
      const int k_lo = std::max(c0.z(), 8 * (b0 + b)), k_hi = std::min(c1.z(), 8 * (b0 + b) + 7);
      for (int k = k_lo; k <= k_hi; ++k)
        for (int j = c0.y(); j <= c1.y(); ++j)
          for (int i = c0.x(); i <= c1.x(); ++i) {
            const float d = float(water.sdf(Vec3f(float(i * vs), float(j * vs), float(k * vs))));
            if (std::abs(d) < band) acc.setValue(openvdb::Coord(i, j, k), d);
          }
      parts[size_t(b)] = part;
    }
  });
  for (auto& p : parts)
    if (p) grid->tree().merge(p->tree());
  openvdb::tools::signedFloodFill(grid->tree());
  return grid;
}

}  // namespace

VoxelBaselineResult run_voxel_baseline(const AnalyticWater& water, const Vec3f& box_min, const Vec3f& box_max,
                                       const std::vector<float>& bubbles, const std::vector<Ray>& rays,
                                       const VoxelBaselineOptions& o) {
  BUBBLES_CHECK_GT(o.voxel_size, 0.0f);
  openvdb::initialize();
  VoxelBaselineResult res;
  const double vs = o.voxel_size;
  res.voxel_size = vs;
  res.rmin_voxels = o.rmin_voxels;
  res.bubbles = int64_t(bubbles.size() / 4);

  // Water.
  Stopwatch w;
  openvdb::FloatGrid::Ptr grid = sample_water(water, box_min, box_max, vs, o.half_width_voxels);
  res.water_seconds = w.seconds();

  // Bubbles: ParticlesToLevelSet (CSG union of spheres), with its radius cut-off.
  w.reset();
  openvdb::FloatGrid::Ptr air = make_level_set(vs, o.half_width_voxels);
  {
    openvdb::tools::ParticlesToLevelSet<openvdb::FloatGrid> raster(*air);
    raster.setRmin(o.rmin_voxels);
    raster.rasterizeSpheres(BubbleParticleList(bubbles));
    raster.finalize(/*prune=*/true);
    res.openvdb_min_count = int64_t(raster.getMinCount());
  }
  res.rasterize_seconds = w.seconds();
  // The same test ParticlesToLevelSet applies (R = radius / dx in voxels, ignored if R < Rmin),
  // counted here: its own counter is not summed over threads.
  const double inv = 1.0 / vs;
  for (size_t n = 0; n < bubbles.size() / 4; ++n)
    if (inv * double(bubbles[4 * n + 3]) < std::max(0.0, o.rmin_voxels)) ++res.dropped_below_rmin;

  // Water minus bubbles.
  w.reset();
  openvdb::tools::csgDifference(*grid, *air);
  res.csg_seconds = w.seconds();
  res.active_voxels = int64_t(grid->activeVoxelCount());
  res.memory_mib = double(grid->memUsage()) / (1024.0 * 1024.0);

  // Primary rays; one intersector (it holds a value accessor) per task.
  res.depth.assign(rays.size(), std::numeric_limits<float>::infinity());
  w.reset();
  if (!grid->empty()) {
    using Intersector = openvdb::tools::LevelSetRayIntersector<openvdb::FloatGrid>;
    const Intersector proto(*grid);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, rays.size(), 256), [&](const tbb::blocked_range<size_t>& r) {
      Intersector isect(proto);
      for (size_t n = r.begin(); n != r.end(); ++n) {
        const Ray& ray = rays[n];
        const openvdb::Vec3R o3(ray.o.x, ray.o.y, ray.o.z), d3(ray.d.x, ray.d.y, ray.d.z);
        const double t0 = std::max(double(ray.tnear), 1e-9);
        const double t1 = std::isfinite(ray.tfar) ? double(ray.tfar) : std::numeric_limits<double>::max();
        if (!(t1 > t0)) continue;
        openvdb::math::Ray<double> vr(o3, d3, t0, t1);
        openvdb::Vec3R hit;
        // intersectsWS(ray, world) and t from the hit point: the (ray, time) overloads
        // read the time before the search runs.
        if (isect.intersectsWS(vr, hit)) res.depth[n] = float((hit - o3).dot(d3) / d3.lengthSqr());
      }
    });
  }
  res.trace_seconds = w.seconds();
  return res;
}

DepthError depth_error(const std::vector<float>& depth, const std::vector<double>& reference) {
  BUBBLES_CHECK_EQ(depth.size(), reference.size());
  DepthError e;
  std::vector<double> err;
  err.reserve(depth.size());
  for (size_t n = 0; n < depth.size(); ++n) {
    const bool a = std::isfinite(depth[n]), b = std::isfinite(reference[n]);
    if (!a && !b) continue;
    if (a != b) {
      ++e.hit_mismatch;
      err.push_back(1.0);
    } else {
      err.push_back(std::abs(double(depth[n]) - reference[n]) / std::max(reference[n], 1e-12));
    }
  }
  e.compared = int64_t(err.size());
  if (err.empty()) return e;
  e.hit_mismatch_fraction = double(e.hit_mismatch) / double(e.compared);
  std::sort(err.begin(), err.end());
  const auto rank = [&](double q) {
    const size_t k = size_t(std::ceil(q * double(err.size())));
    return err[std::min(err.size() - 1, k == 0 ? 0 : k - 1)];
  };
  e.p50 = rank(0.5);
  e.p99 = rank(0.99);
  e.p999 = rank(0.999);
  e.max = err.back();
  return e;
}

}  // namespace bubbles::render
