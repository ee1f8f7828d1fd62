#pragma once
/// Device twins of the grid phases of Simulation::step (free-surface model): velocity and
/// cell-field advection (sim/grid/advection.h), the solid-wall condition and the velocity
/// and level-set extensions (sim/grid/extrapolation.h), the force phase, and the step's
/// reductions (max speed, finiteness check, level_set_volume). Each wrapper records into
/// a Stream and does not submit; reductions write their result into a device buffer the
/// caller reads when it needs the value. Shaders: shaders/grid/, layouts:
/// shaders/layout/grid.h. Index spaces as on the CPU (cells, faces of axis a).
#include <array>
#include <memory>
#include <cstdint>

#include "shaders/layout.h"
#include "sim/grid/advection.h"
#include "sim/scene/scene.h"
#include "sim/scene/shapes.h"
#include "sim/vulkan/device_grid.h"
#include "sim/vulkan/vulkan_context.h"

namespace bubbles::gpu {

class GridKernels {
 public:
  /// Builds the family's pipelines and scratch buffers (partials, ring masks) for grid g;
  /// every array passed later must have g's cell or face sizes.
  GridKernels(Context& ctx, const GridDesc& g);
  ~GridKernels();

  /// Mirrors advect_velocity (sim/grid/advection.h): `in` advected through `vel` for
  /// dt (s) into `out`; MacCormack uses `scratch` for the forward step, clamps to the
  /// stencil extrema and, with liquid_phi (cells), keeps the semi-Lagrangian value
  /// within kMacCormackSurfaceBand cells of the surface. vel and in may be the same.
  void advect_velocity(Stream& s, const DeviceMac& vel, float dt, AdvectionScheme scheme, const DeviceMac& in,
                       DeviceMac& out, DeviceMac& scratch, const DeviceField* liquid_phi);
  /// Mirrors advect_cell_field: cell-centred `in` through `vel` for dt (s) into `out`
  /// (`scratch`: MacCormack's forward step); with `outside`, departure points beyond an
  /// open wall take outside->value.
  void advect_cell_field(Stream& s, const DeviceMac& vel, float dt, AdvectionScheme scheme, const DeviceField& in,
                         DeviceField& out, DeviceField& scratch, const OpenBoundaryValue* outside);
  /// Simulation::advect_two_phase_velocity (two-phase model): per phase, water then air,
  /// the velocity extended kTwoPhaseSideLayers rings across the interface and advected
  /// through `vel` (MacCormack's surface fallback seen from that phase: phi for water,
  /// -phi for air), kept on that phase's faces, into `out`. Scratch is owned here.
  void advect_two_phase_velocity(Stream& s, const DeviceMac& vel, float dt, AdvectionScheme scheme,
                                 const DeviceField& phi, const DeviceSolids& solids, DeviceMac& out);
  /// Rings the two-phase advection extends each phase by (MacCormack's stencil reaches 2
  /// cells beyond the face), as Simulation::advect_two_phase_velocity.
  static constexpr int kTwoPhaseSideLayers = 3;
  /// Mirrors enforce_solid_velocity: blocked faces (solid walls, faces next to obstacle
  /// cells) of u set to 0 m/s.
  void enforce_solid_velocity(Stream& s, const DeviceSolids& solids, DeviceMac& u);
  /// Mirrors extrapolate_velocity: `layers` breadth-first rings (one dispatch each) from
  /// the faces with valid != 0, then unreached faces set to 0; valid[a] ends as the CPU
  /// leaves it (1 on reached faces, original values on faces valid before).
  void extrapolate_velocity(Stream& s, DeviceMac& u, std::array<DeviceMask, 3>& valid, int layers);
  /// Mirrors extrapolate_into_solids: for `layers` rings, obstacle cells next to known
  /// cells take the mean of their known 6-neighbours (field: cells).
  void extrapolate_into_solids(Stream& s, const DeviceSolids& solids, DeviceField& field, int layers);
  /// The force phase of Simulation::step (eq. 1, f term; apply_face_forces):
  /// u_a += dt (g_a + cap(ext_a)), cap = clamp to [-max_accel, max_accel] (m/s^2, > 0),
  /// ext_a = 0; impulse3[a] (3 doubles, N s) = sum over faces of face_mass (kg) dt cap(ext_a),
  /// summed in double by a fixed tree (deterministic); capped[0] (a uint32, zeroed here)
  /// = the number of clamped faces (exact).
  void apply_forces(Stream& s, DeviceMac& u, DeviceMac& ext, Vec3f gravity, float dt, double face_mass,
                    float max_accel, Buffer& impulse3, Buffer& capped);
  /// Simulation::max_speed: max over cells with phi < near (m; +inf: all cells) of
  /// |cell_velocity| (m/s), as a double into out[0]. Exact (max is order-independent).
  void max_speed(Stream& s, const DeviceMac& u, const DeviceField& phi, float near, Buffer& out);
  /// The number of NaN or infinite values of f as a uint32 into out[0] (check_finite).
  void count_nonfinite(Stream& s, const DeviceField& f, Buffer& out);
  /// The same over the three components of u (check_finite("velocity")), one uint32 total.
  void count_nonfinite(Stream& s, const DeviceMac& u, Buffer& out);
  /// Mirrors level_set_volume (sim/levelset/level_set.h): volume (m^3) of phi < 0 by the
  /// smeared Heaviside, cells with solid != 0 counting nothing; a double into out[0].
  void level_set_volume(Stream& s, const DeviceField& phi, const DeviceMask* solid, Buffer& out, uint32_t slot = 0);
  /// The interface area (m^2) of Simulation::correct_volume: sum over cells of
  /// smeared_delta(phi, 1.5 dx) dx^3, cells with solid != 0 counting nothing; a double
  /// into out[slot]. The cosine is float on the device (double on the CPU).
  void interface_area(Stream& s, const DeviceField& phi, const DeviceMask* solid, Buffer& out, uint32_t slot);
  /// f += shift on every element (the level-set shift of correct_volume).
  void add_scalar(Stream& s, DeviceField& f, float shift);
  /// Simulation::apply_sources for one region: phi = min(phi, region SDF) at cell centres,
  /// u_a = velocity_a on faces whose centre is inside the region.
  void apply_source(Stream& s, const Shape& region, Vec3f velocity, DeviceField& phi, DeviceMac& u);

  const GridDesc& grid() const { return grid_; }

 private:
  void advect_one(Stream& s, const DeviceMac& vel, float dt, AdvectionScheme scheme, int axis, const DeviceField& in,
                  DeviceField& out, DeviceField& scratch, const DeviceField* liquid_phi,
                  const OpenBoundaryValue* outside);
  void extend_rings(Stream& s, DeviceField& f, Buffer& known, Buffer& other, int layers, bool zero_unreached,
                    bool result_in_known);
  void sum_final(Stream& s, uint32_t partials, uint32_t offset, uint32_t slot, double scale, Buffer& out,
                 uint32_t flags = 0);
  Context& ctx_;
  GridDesc grid_;
  GpuGrid gg_;
  Kernel sl_, mac_, enforce_, ring_, known_, forces_, sum_final_, max_speed_, max_final_, nonfinite_, volume_;
  Kernel add_scalar_, source_, phase_faces_, select_;
  struct TwoPhaseScratch;
  std::unique_ptr<TwoPhaseScratch> two_phase_;
  Buffer partials_;                // doubles (or floats): 3 reductions of the largest array
  uint32_t partial_stride_ = 0;    // partials per reduction slot
  Buffer ring_tmp_, cell_known_a_, cell_known_b_;
};

}  // namespace bubbles::gpu
