#include "sim/vulkan/pressure/device_surface_tension.h"

#include "sim/vulkan/double_words.h"

#include <cstdint>
#include <cstring>

#include "sim/core/error.h"
#include "sim/vulkan/pressure/device_multigrid.h"

namespace bubbles::gpu {

double surface_tension_scale(const ProjectionSettings& ps, float dt, float dx) {
  // PressureProjection::project's sigma_scale_, the same expression in double.
  return ps.surface_tension > 0 ? double(ps.surface_tension) * dt / (double(ps.density) * dx) : 0.0;
}

void set_surface_tension(GpuProjectionSetup& setup, double scale, float dx) {
  split_double(scale, setup.sigma_lo, setup.sigma_hi);
  setup.dx = dx;
}

DeviceCurvature::DeviceCurvature(Context& ctx) : kernel_(ctx, "pressure_curvature", 2, sizeof(GpuProjectionSetup)) {}

void DeviceCurvature::record(Stream& s, const GridDesc& g, const DeviceField& phi, DeviceField& kappa) {
  BUBBLES_CHECK(phi.res == g.res);
  BUBBLES_CHECK(kappa.res == g.res);
  GpuProjectionSetup p{};
  p.nx = g.res.x;
  p.ny = g.res.y;
  p.nz = g.res.z;
  p.dx = g.dx;
  const auto gr = groups_3d(g.res.x, g.res.y, g.res.z);
  s.dispatch(kernel_, {&phi.buf, &kappa.buf}, p, gr[0], gr[1], gr[2]);
}

}  // namespace bubbles::gpu
