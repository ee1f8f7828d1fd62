// The scene of `bubbles bench render` (see bench_scene.h).
#include "render/bench/bench_scene.h"

#include <algorithm>
#include <limits>
#include "render/camera.h"
#include "sim/core/parallel.h"
#include "sim/core/rng.h"

namespace bubbles::render {

BenchScene make_bench_scene(const BenchSceneOptions& o) {
  BenchScene s;
  const int n = std::max(8, o.cells);
  s.dx = 1.0f / float(n);
  s.surface_y = 0.6f;
  const GridDesc g{{n, (3 * n) / 4, n}, s.dx, Vec3f{}};
  // The trilinear field is defined between the outermost cell centres.
  s.box_min = g.cell_center(0, 0, 0);
  s.box_max = g.cell_center(g.res.x - 1, g.res.y - 1, g.res.z - 1);

  // Water: the plane's signed distance at cell centres (exact under trilinear interpolation).
  s.water.has_plane = true;
  s.water.below_y = s.surface_y;
  s.frame.water = sample_water_level_set(s.water, g);

  s.above.eye = {0.5f, 1.15f, 1.55f};
  s.above.target = {0.5f, 0.45f, 0.45f};
  s.above.fov_y_deg = 45.0f;
  s.under.eye = {0.5f, 0.3f, 1.0f - 1.5f * s.dx};
  s.under.target = {0.5f, 0.36f, 0.0f};
  s.under.fov_y_deg = 60.0f;

  // Bubbles: rejection only around the under camera's eye.
  const float m = 2.0f * s.dx;
  const Vec3f lo{m, m, m}, hi{1.0f - m, s.surface_y, 1.0f - m};
  Pcg32 rng(o.seed, 5);
  s.frame.bubbles.reserve(std::size_t(std::max<int64_t>(0, o.bubbles)) * 4);
  for (int64_t b = 0; b < o.bubbles;) {
    const Vec3f c{rng.uniform(lo.x, hi.x), rng.uniform(lo.y, hi.y), rng.uniform(lo.z, hi.z)};
    const float r = rng.uniform(o.radius_min_dx, o.radius_max_dx) * s.dx;
    if (length(c - s.under.eye) < r + 2.0f * s.dx) continue;
    s.frame.add_bubble(c, r);
    ++b;
  }
  return s;
}

std::vector<Ray> bench_camera_rays(const BenchScene& s, const CameraSettings& c) {
  std::vector<Ray> rays(size_t(c.width) * size_t(c.height));
  parallel_for(int64_t(rays.size()), [&](int64_t n) {
    Ray r = camera_ray(c, float(n % c.width) + 0.5f, float(n / c.width) + 0.5f);
    // Slab test: [t0, t1] inside the box; a ray that misses it gets an empty interval.
    float t0 = 0.0f, t1 = std::numeric_limits<float>::infinity();
    for (int a = 0; a < 3; ++a) {
      if (r.d[a] == 0.0f) continue;
      float ta = (s.box_min[a] - r.o[a]) / r.d[a], tb = (s.box_max[a] - r.o[a]) / r.d[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    // Stop 0.01 dx short of the faces: the sampled field ends there (a scene geometry may
    // close the water on them), the analytic water does not.
    const float stop = t1 - 0.01f * s.dx;
    r.tfar = stop > t0 ? stop : 0.0f;
    rays[size_t(n)] = r;
  });
  return rays;
}

}  // namespace bubbles::render
