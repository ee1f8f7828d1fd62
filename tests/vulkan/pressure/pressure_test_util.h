#pragma once
// Helpers of the pressure parity tests: comparisons of padded device arrays with CPU
// arrays and a projection run that fills the device fine level.
#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/core/rng.h"
#include "sim/vulkan/device_grid.h"
#include "sim/vulkan/pressure/device_projection.h"
#include "sim/vulkan/pressure/pressure_scene.h"

namespace bubbles::gpu::testing {

/// max |a - b| and max |b| over the interior cells of a padded layout.
struct Diff {
  double max_abs = 0, ref_max = 0;
};
template <class A, class B>
Diff padded_diff(const PaddedLayout& l, const A& a, const B& b) {
  Diff d;
  for (int k = 0; k < l.res.z; ++k)
    for (int j = 0; j < l.res.y; ++j)
      for (int i = 0; i < l.res.x; ++i) {
        const size_t c = size_t(l.index(i, j, k));
        d.max_abs = std::max(d.max_abs, std::abs(double(a[c]) - double(b[c])));
        d.ref_max = std::max(d.ref_max, std::abs(double(b[c])));
      }
  return d;
}

/// Uniform random values in [-1, 1] on fluid cells (diag != 0), 0 elsewhere (padded).
inline std::vector<float> random_on_fluid(const std::vector<float>& diag, uint64_t seed) {
  Pcg32 rng(seed);
  std::vector<float> v(diag.size(), 0.0f);
  for (size_t c = 0; c < v.size(); ++c) {
    const float r = rng.uniform(-1.0f, 1.0f);
    if (diag[c] != 0.0f) v[c] = r;
  }
  return v;
}

/// The device scene of a SloshTank.
struct DeviceTank {
  DeviceSolids solids;
  DeviceField phi;
  DeviceMac u;
  DeviceTank(Context& ctx, const SloshTank& t) : solids(ctx, t.g, t.solids), phi(ctx, t.g.res), u(ctx, t.g) {
    phi.upload(t.phi);
    u.upload(t.u);
  }
};

}  // namespace bubbles::gpu::testing
