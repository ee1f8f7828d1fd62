#include "render/analytic/analytic_csg.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "sim/core/error.h"
#include "sim/core/parallel.h"

namespace bubbles::render {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Double-precision 3-vector for the exact interval arithmetic.
struct D3 {
  double x = 0, y = 0, z = 0;
};
D3 to_d(const Vec3f& v) { return {double(v.x), double(v.y), double(v.z)}; }
double comp(const D3& v, int a) { return a == 0 ? v.x : (a == 1 ? v.y : v.z); }

/// One primitive's interval [t0, t1] along the ray (a sphere or the half-space).
/// `id` >= 0: water sphere index / bubble index; -1: the half-space y < below_y.
struct Interval {
  double t0, t1;
  int64_t id;
};

/// Ray / sphere chord in double: false when the ray misses (or only grazes) the sphere.
bool sphere_interval(const D3& o, const D3& d, const D3& c, double r, double* t0, double* t1) {
  const D3 oc{o.x - c.x, o.y - c.y, o.z - c.z};
  const double a = d.x * d.x + d.y * d.y + d.z * d.z;
  const double b = oc.x * d.x + oc.y * d.y + oc.z * d.z;  // half of the linear coefficient
  // c' = |oc|^2 - r^2 evaluated as the distance of the chord's midpoint to the centre
  // (numerically stable for rays starting far away).
  const double tm = -b / a;
  const D3 pm{oc.x + tm * d.x, oc.y + tm * d.y, oc.z + tm * d.z};
  const double h2 = r * r - (pm.x * pm.x + pm.y * pm.y + pm.z * pm.z);  // half-chord^2 * a
  if (!(h2 > 0.0)) return false;
  const double h = std::sqrt(h2 / a);
  *t0 = tm - h;
  *t1 = tm + h;
  return true;
}

/// Water intervals (union parts) of the ray, any order.
void water_intervals(const AnalyticWater& w, const D3& o, const D3& d, std::vector<Interval>* out) {
  for (size_t s = 0; s < w.sphere_centers.size(); ++s) {
    double t0, t1;
    if (sphere_interval(o, d, to_d(w.sphere_centers[s]), double(w.sphere_radii[s]), &t0, &t1))
      out->push_back({t0, t1, int64_t(s)});
  }
  if (w.has_plane) {
    const double h = double(w.below_y);
    if (d.y > 0.0) {
      out->push_back({-kInf, (h - o.y) / d.y, -1});
    } else if (d.y < 0.0) {
      out->push_back({(h - o.y) / d.y, kInf, -1});
    } else if (o.y < h) {
      out->push_back({-kInf, kInf, -1});
    }
  }
}

/// An interval endpoint in the sweep: +1 opens, -1 closes.
struct Event {
  double t;
  int delta;
  bool bubble;
  int64_t id;
};

}  // namespace

WaterLevelSet sample_water_level_set(const AnalyticWater& water, const GridDesc& grid) {
  WaterLevelSet w;
  w.grid = grid;
  w.phi.resize(grid.res);
  parallel_for_3d(grid.res, [&](int i, int j, int k) { w.phi(i, j, k) = float(water.sdf(grid.cell_center(i, j, k))); });
  return w;
}

double AnalyticWater::sdf(const Vec3f& p) const {
  double s = kInf;
  const D3 q = to_d(p);
  for (size_t i = 0; i < sphere_centers.size(); ++i) {
    const D3 c = to_d(sphere_centers[i]);
    const double dist = std::sqrt(sqr(q.x - c.x) + sqr(q.y - c.y) + sqr(q.z - c.z));
    s = std::min(s, dist - double(sphere_radii[i]));
  }
  if (has_plane) s = std::min(s, q.y - double(below_y));
  return s;
}

namespace {

/// Read-only view of an AnalyticCsg's data for the helpers below.
struct CsgView {
  const AnalyticWater& water;
  const std::vector<float>& bubbles;
  Vec3f grid_min;
  float cell;
  Vec3i grid_res;
  const std::vector<uint32_t>& cell_start;
  const std::vector<uint32_t>& cell_items;
};

struct Csg {
  /// Ray sweep of W minus B: appends every crossing (at most one when first_only) with t
  /// in (lo, hi) (or (lo, hi] when include_hi) to `out`, in order. `water` and `bub` hold
  /// every interval that may touch the range.
  static void sweep(const CsgView& g, const D3& o, const D3& d, const std::vector<Interval>& water,
                    const std::vector<Interval>& bub, double lo, double hi, bool include_hi, bool first_only,
                    std::vector<AnalyticHit>* out, std::vector<Event>* ev) {
    int nw = 0, nb = 0;
    ev->clear();
    auto add = [&](const Interval& iv, bool bubble, int* count) {
      if (iv.t1 <= lo || iv.t0 > hi || (!include_hi && iv.t0 == hi)) return;
      if (iv.t0 <= lo) {
        ++*count;  // contains the point just after lo
      } else {
        ev->push_back({iv.t0, +1, bubble, iv.id});
      }
      if (iv.t1 < hi || (include_hi && iv.t1 == hi)) ev->push_back({iv.t1, -1, bubble, iv.id});
    };
    for (const Interval& iv : water) add(iv, false, &nw);
    for (const Interval& iv : bub) add(iv, true, &nb);
    std::sort(ev->begin(), ev->end(), [](const Event& a, const Event& b) { return a.t < b.t; });
    bool in = nw > 0 && nb == 0;
    for (const Event& e : *ev) {
      (e.bubble ? nb : nw) += e.delta;
      const bool now = nw > 0 && nb == 0;
      if (now == in) continue;
      in = now;
      AnalyticHit h;
      h.t = e.t;
      const D3 p{o.x + e.t * d.x, o.y + e.t * d.y, o.z + e.t * d.z};
      if (e.bubble) {
        // Bubble wall: normal out of the water = into the bubble, (c - p) / r.
        const float* b = &g.bubbles[size_t(e.id) * 4];
        const double r = double(b[3]);
        h.kind = HitKind::BubbleWall;
        h.bubble = e.id;
        h.n = Vec3f(float((double(b[0]) - p.x) / r), float((double(b[1]) - p.y) / r),
                    float((double(b[2]) - p.z) / r));
      } else {
        h.kind = HitKind::WaterSurface;
        if (e.id < 0) {
          h.n = Vec3f(0.0f, 1.0f, 0.0f);
        } else {
          const D3 c = to_d(g.water.sphere_centers[size_t(e.id)]);
          const double r = double(g.water.sphere_radii[size_t(e.id)]);
          h.n = Vec3f(float((p.x - c.x) / r), float((p.y - c.y) / r), float((p.z - c.z) / r));
        }
      }
      h.n = normalize(h.n);
      out->push_back(h);
      if (first_only) return;
    }
  }

  /// Walks the grid cells the ray crosses in t in [ta, tb] (3D DDA, Amanatides & Woo
  /// 1987), calling visit(cell_index, t_exit) in order; visit returns false to stop.
  template <class Visit>
  static void walk(const CsgView& g, const D3& o, const D3& d, double ta, double tb, Visit&& visit) {
    if (g.cell_items.empty()) return;
    const D3 lo = to_d(g.grid_min);
    const double cell = double(g.cell);
    // Clip to the grid box.
    double t_in = ta, t_out = tb;
    for (int a = 0; a < 3; ++a) {
      const double oa = comp(o, a), da = comp(d, a);
      const double bmin = comp(lo, a), bmax = bmin + cell * g.grid_res[a];
      if (da == 0.0) {
        if (oa < bmin || oa > bmax) return;
        continue;
      }
      double t0 = (bmin - oa) / da, t1 = (bmax - oa) / da;
      if (t0 > t1) std::swap(t0, t1);
      t_in = std::max(t_in, t0);
      t_out = std::min(t_out, t1);
    }
    if (!(t_in <= t_out)) return;
    int idx[3], step[3];
    double t_next[3], t_delta[3];
    for (int a = 0; a < 3; ++a) {
      const double oa = comp(o, a), da = comp(d, a);
      const double pa = oa + t_in * da;
      int i = int(std::floor((pa - comp(lo, a)) / cell));
      i = clampv(i, 0, g.grid_res[a] - 1);
      idx[a] = i;
      if (da > 0.0) {
        step[a] = 1;
        t_next[a] = (comp(lo, a) + cell * (i + 1) - oa) / da;
        t_delta[a] = cell / da;
      } else if (da < 0.0) {
        step[a] = -1;
        t_next[a] = (comp(lo, a) + cell * i - oa) / da;
        t_delta[a] = -cell / da;
      } else {
        step[a] = 0;
        t_next[a] = kInf;
        t_delta[a] = kInf;
      }
    }
    for (;;) {
      const int a = (t_next[0] <= t_next[1] && t_next[0] <= t_next[2]) ? 0 : (t_next[1] <= t_next[2] ? 1 : 2);
      const double t_exit = std::min(t_next[a], t_out);
      const size_t c = size_t(idx[0]) + size_t(g.grid_res.x) * (size_t(idx[1]) + size_t(g.grid_res.y) * size_t(idx[2]));
      if (!visit(c, t_exit)) return;
      if (t_next[a] >= t_out) return;
      idx[a] += step[a];
      if (idx[a] < 0 || idx[a] >= g.grid_res[a]) return;
      t_next[a] += t_delta[a];
    }
  }

  /// Appends the interval of bubble `b` if the ray crosses it and it is not already in `bub`.
  static void add_bubble(const CsgView& g, const D3& o, const D3& d, uint32_t b, std::vector<Interval>* bub) {
    for (const Interval& iv : *bub)
      if (iv.id == int64_t(b)) return;
    const float* p = &g.bubbles[size_t(b) * 4];
    double t0, t1;
    if (sphere_interval(o, d, D3{p[0], p[1], p[2]}, double(p[3]), &t0, &t1)) bub->push_back({t0, t1, int64_t(b)});
  }

  /// t range where the water intervals lie (bubbles matter only there).
  static std::pair<double, double> water_span(const std::vector<Interval>& water) {
    double a = kInf, b = -kInf;
    for (const Interval& iv : water) {
      a = std::min(a, iv.t0);
      b = std::max(b, iv.t1);
    }
    return {a, b};
  }
};

}  // namespace

AnalyticCsg::AnalyticCsg(AnalyticWater water, const std::vector<float>& bubbles)
    : water_(std::move(water)), bubbles_(bubbles) {
  BUBBLES_CHECK_EQ(water_.sphere_centers.size(), water_.sphere_radii.size());
  BUBBLES_CHECK_EQ(bubbles_.size() % 4, size_t(0));
  const size_t n = bubbles_.size() / 4;
  if (n == 0) return;
  // Bounds and mean radius of the bubbles.
  Vec3f lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  double mean_r = 0.0;
  for (size_t b = 0; b < n; ++b) {
    const Vec3f c(bubbles_[4 * b], bubbles_[4 * b + 1], bubbles_[4 * b + 2]);
    const float r = bubbles_[4 * b + 3];
    lo = vmin(lo, c - Vec3f(r));
    hi = vmax(hi, c + Vec3f(r));
    mean_r += r;
  }
  mean_r /= double(n);
  // Cell edge: about one bubble per cell, but not below a bubble diameter (so a bubble
  // touches few cells) and at most 256 cells per axis.
  const Vec3f ext = vmax(hi - lo, Vec3f(1e-6f));
  const double vol = double(ext.x) * ext.y * ext.z;
  double cell = std::max(std::cbrt(vol / double(n)), 2.0 * mean_r);
  cell = std::max(cell, double(std::max(ext.x, std::max(ext.y, ext.z))) / 256.0);
  cell_ = float(cell) * 1.0001f;
  grid_min_ = lo;
  for (int a = 0; a < 3; ++a) grid_res_[a] = std::max(1, int(std::ceil(double(ext[a]) / double(cell_))));
  const size_t cells = size_t(grid_res_.volume());
  // Counting sort of (cell, bubble) pairs over each bubble's bounding box.
  auto cell_range = [&](size_t b, int a, int* i0, int* i1) {
    const float c = bubbles_[4 * b + size_t(a)], r = bubbles_[4 * b + 3];
    *i0 = clampv(int(std::floor((c - r - grid_min_[a]) / cell_)), 0, grid_res_[a] - 1);
    *i1 = clampv(int(std::floor((c + r - grid_min_[a]) / cell_)), 0, grid_res_[a] - 1);
  };
  cell_start_.assign(cells + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<uint32_t> fill;
    if (pass == 1) {
      for (size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
      cell_items_.resize(cell_start_[cells]);
      fill.assign(cell_start_.begin(), cell_start_.end() - 1);
    }
    for (size_t b = 0; b < n; ++b) {
      int r0[3], r1[3];
      for (int a = 0; a < 3; ++a) cell_range(b, a, &r0[a], &r1[a]);
      for (int k = r0[2]; k <= r1[2]; ++k)
        for (int j = r0[1]; j <= r1[1]; ++j)
          for (int i = r0[0]; i <= r1[0]; ++i) {
            const size_t c = size_t(i) + size_t(grid_res_.x) * (size_t(j) + size_t(grid_res_.y) * size_t(k));
            if (pass == 0) {
              ++cell_start_[c + 1];
            } else {
              cell_items_[fill[c]++] = uint32_t(b);
            }
          }
    }
  }
}

std::vector<AnalyticHit> AnalyticCsg::all_hits(const Ray& r) const {
  const CsgView view{water_, bubbles_, grid_min_, cell_, grid_res_, cell_start_, cell_items_};
  const D3 o = to_d(r.o), d = to_d(r.d);
  const double lo = double(r.tnear), hi = double(r.tfar);
  std::vector<Interval> water, bub;
  water_intervals(water_, o, d, &water);
  std::vector<AnalyticHit> out;
  if (water.empty()) return out;
  const auto [wa, wb] = Csg::water_span(water);
  const double ta = std::max(lo, wa), tb = std::min(hi, wb);
  if (ta <= tb) {
    std::vector<uint32_t> ids;
    Csg::walk(view, o, d, ta, tb, [&](size_t c, double) {
      ids.insert(ids.end(), cell_items_.begin() + cell_start_[c], cell_items_.begin() + cell_start_[c + 1]);
      return true;
    });
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    for (uint32_t b : ids) {
      const float* p = &bubbles_[size_t(b) * 4];
      double t0, t1;
      if (sphere_interval(o, d, D3{p[0], p[1], p[2]}, double(p[3]), &t0, &t1)) bub.push_back({t0, t1, int64_t(b)});
    }
  }
  std::vector<Event> ev;
  Csg::sweep(view, o, d, water, bub, lo, hi, false, false, &out, &ev);
  return out;
}

AnalyticHit AnalyticCsg::first_hit(const Ray& r) const {
  const CsgView view{water_, bubbles_, grid_min_, cell_, grid_res_, cell_start_, cell_items_};
  const D3 o = to_d(r.o), d = to_d(r.d);
  const double lo = double(r.tnear), hi = double(r.tfar);
  std::vector<Interval> water, bub;
  water_intervals(water_, o, d, &water);
  if (water.empty()) return {};
  std::vector<AnalyticHit> out;
  std::vector<Event> ev;
  const auto [wa, wb] = Csg::water_span(water);
  const double ta = std::max(lo, wa), tb = std::min(hi, wb);
  // Crossings in (lo, h) are final once every cell the ray crosses before h is gathered:
  // a crossing at t depends only on primitives containing the point at t, which are all
  // listed in the cell holding that point. So sweep cell by cell, stopping at the first.
  double done = lo;  // crossings in (lo, done] have been searched
  bool found = false;
  if (ta <= tb) {
    Csg::walk(view, o, d, ta, tb, [&](size_t c, double t_exit) {
      for (uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k)
        Csg::add_bubble(view, o, d, cell_items_[k], &bub);
      // Drop bubbles wholly behind the searched range.
      bub.erase(std::remove_if(bub.begin(), bub.end(), [&](const Interval& iv) { return iv.t1 <= done; }), bub.end());
      const double h = std::min(t_exit, hi);
      if (h > done) {
        Csg::sweep(view, o, d, water, bub, done, h, h < hi, true, &out, &ev);
        if (!out.empty()) {
          found = true;
          return false;
        }
        done = h;
      }
      return h < hi;
    });
  }
  if (!found && done < hi) {
    // Past the grid (or no bubbles): remaining crossings, with the bubbles gathered last.
    Csg::sweep(view, o, d, water, bub, done, hi, false, true, &out, &ev);
  }
  return out.empty() ? AnalyticHit{} : out.front();
}

bool AnalyticCsg::inside(const Vec3f& p) const {
  if (!(water_.sdf(p) < 0.0)) return false;
  if (cell_items_.empty()) return true;
  int idx[3];
  for (int a = 0; a < 3; ++a) {
    const int i = int(std::floor((p[a] - grid_min_[a]) / cell_));
    if (i < 0 || i >= grid_res_[a]) return true;
    idx[a] = i;
  }
  const size_t c = size_t(idx[0]) + size_t(grid_res_.x) * (size_t(idx[1]) + size_t(grid_res_.y) * size_t(idx[2]));
  const D3 q = to_d(p);
  for (uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
    const float* b = &bubbles_[size_t(cell_items_[k]) * 4];
    if (sqr(q.x - b[0]) + sqr(q.y - b[1]) + sqr(q.z - b[2]) < sqr(double(b[3]))) return false;
  }
  return true;
}

}  // namespace bubbles::render
