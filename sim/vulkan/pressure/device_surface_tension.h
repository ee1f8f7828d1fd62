#pragma once
/// Surface tension in the device pressure projections (PressureProjection with
/// ProjectionSettings::surface_tension > 0; Kang, Fedkiw & Liu 2000): the curvature of the
/// level set on the device (a mirror of level_set_curvature, sim/grid/curvature.h) and the
/// scale sigma dt / (rho_water dx) the assembly and velocity kernels read from
/// GpuProjectionSetup (shaders/pressure/surface_tension.glsl).
#include "shaders/layout.h"
#include "sim/grid/mac_grid.h"
#include "sim/grid/pressure_projection.h"
#include "sim/vulkan/device_grid.h"
#include "sim/vulkan/vulkan_context.h"

namespace bubbles::gpu {

/// sigma dt / (rho_water dx) (m/s of scaled pressure per 1/m of curvature) exactly as
/// PressureProjection::project computes it in double; 0 when ps.surface_tension <= 0.
double surface_tension_scale(const ProjectionSettings& ps, float dt, float dx);

/// Stores `scale` (surface_tension_scale) as the two 32-bit halves of its double and the
/// cell width dx (m) in a kernel push block.
void set_surface_tension(GpuProjectionSetup& setup, double scale, float dx);

/// The curvature kernel (shaders/pressure/pressure_curvature.comp).
class DeviceCurvature {
 public:
  explicit DeviceCurvature(Context& ctx);
  /// Records kappa = div(grad phi / |grad phi|) (1/m) per cell centre of grid g, with the
  /// CPU's central differences in double, index clamping at the border, inactive slab axes
  /// and clamp to +-max(d - 1, 1) / dx. phi: level set (m); both cell arrays of g.res.
  void record(Stream& s, const GridDesc& g, const DeviceField& phi, DeviceField& kappa);

 private:
  Kernel kernel_;
};

}  // namespace bubbles::gpu
