#include "sim/levelset/level_set.h"

#include <cmath>
#include <numbers>
#include "sim/core/error.h"

namespace bubbles {

float smeared_heaviside(float phi, float eps) {
  if (phi < -eps) return 0.0f;
  if (phi > eps) return 1.0f;
  const float t = phi / eps;
  return 0.5f * (1.0f + t + std::sin(std::numbers::pi_v<float> * t) / std::numbers::pi_v<float>);
}

double smeared_delta(double phi, double eps) {
  return std::fabs(phi) < eps ? (1.0 + std::cos(std::numbers::pi * phi / eps)) / (2.0 * eps) : 0.0;
}

double level_set_volume(const GridDesc& g, const Array3f& phi, const Array3u8* exclude) {
  const float eps = kHeavisideHalfWidthCells * g.dx;
  if (exclude) BUBBLES_CHECK(exclude->size() == phi.size());
  const double inside_cells = parallel_sum(int64_t(phi.count()), [&](int64_t n) {
    if (exclude && (*exclude)[size_t(n)]) return 0.0;
    return 1.0 - double(smeared_heaviside(phi[size_t(n)], eps));
  });
  return inside_cells * double(g.cell_volume());
}

Vec3f level_set_gradient(const GridDesc& g, const Array3f& phi, int i, int j, int k) {
  const Vec3i n = phi.size();
  const Vec3i c(i, j, k);
  Vec3f grad(0.0f);
  for (int a = 0; a < 3; ++a) {
    if (!axis_active(n, a)) continue;
    const Vec3i o = axis_offset(a);
    const bool has_lo = c[a] > 0, has_hi = c[a] < n[a] - 1;
    const float lo = has_lo ? phi(c - o) : phi(c), hi = has_hi ? phi(c + o) : phi(c);
    const float span = float((has_lo ? 1 : 0) + (has_hi ? 1 : 0)) * g.dx;
    grad[a] = (hi - lo) / span;
  }
  return grad;
}

Vec3f sample_level_set_gradient(const GridDesc& g, const Array3f& phi, const Vec3f& p) {
  const Vec3i n = phi.size();
  const Vec3f c = g.to_cell_space(p);
  int base[3];
  float t[3];
  for (int a = 0; a < 3; ++a) {
    const float f = clampv(c[a], 0.0f, float(n[a] - 1));
    base[a] = std::min(int(f), std::max(n[a] - 2, 0));
    t[a] = n[a] > 1 ? f - float(base[a]) : 0.0f;
  }
  Vec3f grad(0.0f);
  for (int corner = 0; corner < 8; ++corner) {
    const int di = corner & 1, dj = (corner >> 1) & 1, dk = (corner >> 2) & 1;
    const float w = (di ? t[0] : 1.0f - t[0]) * (dj ? t[1] : 1.0f - t[1]) * (dk ? t[2] : 1.0f - t[2]);
    if (w == 0.0f) continue;
    const int i = std::min(base[0] + di, n.x - 1), j = std::min(base[1] + dj, n.y - 1),
              k = std::min(base[2] + dk, n.z - 1);
    grad += level_set_gradient(g, phi, i, j, k) * w;
  }
  return grad;
}

GradientError gradient_error(const GridDesc& g, const Array3f& phi, float band_m) {
  const Vec3i n = phi.size();
  struct Acc {
    double sum = 0, sum2 = 0, max = 0;
    int64_t cells = 0;
  };
  auto in_band = [&](int i, int j, int k) { return std::fabs(phi(i, j, k)) < band_m; };
  Acc acc = parallel_reduce<Acc>(
      int64_t(phi.count()), Acc{},
      [&](int64_t idx) {
        Acc a;
        const int i = int(idx % n.x), j = int((idx / n.x) % n.y), k = int(idx / (int64_t(n.x) * n.y));
        if (!in_band(i, j, k)) return a;
        for (int ax = 0; ax < 3; ++ax) {
          if (!axis_active(n, ax)) continue;
          const Vec3i o = axis_offset(ax);
          const Vec3i c(i, j, k);
          if (!phi.inside((c - o).x, (c - o).y, (c - o).z) || !phi.inside((c + o).x, (c + o).y, (c + o).z)) return a;
          if (!in_band((c - o).x, (c - o).y, (c - o).z) || !in_band((c + o).x, (c + o).y, (c + o).z)) return a;
        }
        const double e = std::fabs(double(length(level_set_gradient(g, phi, i, j, k))) - 1.0);
        a.sum = e;
        a.sum2 = e * e;
        a.max = e;
        a.cells = 1;
        return a;
      },
      [](const Acc& x, const Acc& y) {
        return Acc{x.sum + y.sum, x.sum2 + y.sum2, std::max(x.max, y.max), x.cells + y.cells};
      });
  GradientError out;
  out.cells = acc.cells;
  if (acc.cells > 0) {
    out.mean = acc.sum / double(acc.cells);
    out.rms = std::sqrt(acc.sum2 / double(acc.cells));
    out.max = acc.max;
  }
  return out;
}

}  // namespace bubbles
