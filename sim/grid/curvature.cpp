#include "sim/grid/curvature.h"

#include <algorithm>
#include <cmath>
#include "sim/core/parallel.h"

namespace bubbles {

void level_set_curvature(const GridDesc& g, const Array3f& phi, Array3f& kappa) {
  const Vec3i n = g.res;
  kappa.resize(n);
  bool active[3];
  int dims = 0;
  for (int a = 0; a < 3; ++a) dims += (active[a] = n[a] > 1) ? 1 : 0;
  const double h = g.dx;
  const float kmax = float(std::max(dims - 1, 1)) / g.dx;
  parallel_for_3d(n, [&](int i, int j, int k) {
    auto at = [&](int di, int dj, int dk) {
      return double(phi(std::clamp(i + di, 0, n.x - 1), std::clamp(j + dj, 0, n.y - 1), std::clamp(k + dk, 0, n.z - 1)));
    };
    const int off[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    double d1[3] = {0, 0, 0}, d2[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    const double c = at(0, 0, 0);
    for (int a = 0; a < 3; ++a) {
      if (!active[a]) continue;
      const int* o = off[a];
      const double p = at(o[0], o[1], o[2]), m = at(-o[0], -o[1], -o[2]);
      d1[a] = (p - m) / (2 * h);
      d2[a][a] = (p - 2 * c + m) / (h * h);
      for (int b = a + 1; b < 3; ++b) {
        if (!active[b]) continue;
        const int* q = off[b];
        const double pp = at(o[0] + q[0], o[1] + q[1], o[2] + q[2]), mm = at(-o[0] - q[0], -o[1] - q[1], -o[2] - q[2]);
        const double pm = at(o[0] - q[0], o[1] - q[1], o[2] - q[2]), mp = at(-o[0] + q[0], -o[1] + q[1], -o[2] + q[2]);
        d2[a][b] = d2[b][a] = (pp - pm - mp + mm) / (4 * h * h);
      }
    }
    const double x = d1[0], y = d1[1], z = d1[2];
    const double g2 = x * x + y * y + z * z;
    double kv = 0;
    if (g2 > 1e-12) {
      kv = (x * x * (d2[1][1] + d2[2][2]) + y * y * (d2[0][0] + d2[2][2]) + z * z * (d2[0][0] + d2[1][1]) -
            2 * x * y * d2[0][1] - 2 * x * z * d2[0][2] - 2 * y * z * d2[1][2]) /
           (g2 * std::sqrt(g2));
    }
    kappa(i, j, k) = std::clamp(float(kv), -kmax, kmax);
  });
}

}  // namespace bubbles
