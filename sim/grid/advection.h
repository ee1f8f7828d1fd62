#pragma once
/// Advection of cell-centred scalars and of the staggered velocity on the MAC grid:
/// semi-Lagrangian (Stam 1999) and MacCormack with the extrema clamp (Selle, Fedkiw,
/// Kim, Liu & Rossignac 2008, "An unconditionally stable MacCormack method").
#include "sim/grid/mac_grid.h"
#include "sim/scene/scene.h"

namespace bubbles {

/// Departure point (world, m) of the particle that arrives at p after dt (s): a
/// second-order (midpoint) back-trace through `vel`.
Vec3f trace_back(const GridDesc& g, const MacVelocity& vel, const Vec3f& p, float dt);

/// What a cell-centred field holds beyond the domain's open walls. Behind a closed wall
/// samples extend the field constantly; behind an open wall they take `value` (for the
/// water level set: air), so inflow through an open wall brings air, not copies of the
/// boundary cells.
struct OpenBoundaryValue {
  std::array<WallType, 6> walls{};  ///< -x, +x, -y, +y, -z, +z
  float value = 0.0f;               ///< the field's value outside an open wall
};

/// Advects a cell-centred scalar `in` through `vel` for dt (s) into `out` (same size).
/// MacCormack uses `scratch` (resized as needed) for the forward/backward estimates.
/// With `outside`, departure points beyond an open wall take outside->value.
void advect_cell_field(const GridDesc& g, const MacVelocity& vel, float dt, AdvectionScheme scheme,
                       const Array3f& in, Array3f& out, Array3f& scratch,
                       const OpenBoundaryValue* outside = nullptr);

/// Advects the staggered velocity `in` through `vel` (usually the same field) for dt (s)
/// into `out`; `scratch` holds MacCormack's intermediate field. With `liquid_phi`, a
/// MacCormack face whose forward stencil reaches within `kMacCormackSurfaceBand` cells of
/// the free surface (or into air, where velocities are only extrapolated) takes the
/// semi-Lagrangian value instead.
void advect_velocity(const GridDesc& g, const MacVelocity& vel, float dt, AdvectionScheme scheme,
                     const MacVelocity& in, MacVelocity& out, MacVelocity& scratch,
                     const Array3f* liquid_phi = nullptr);

/// sample_velocity(g, vel, p) (sim/grid/mac_grid.h), bitwise equal, without
/// TrilinearStencil's libm fmin/fmax calls: velocity (m/s) at world point p (m), each
/// component trilinear from its faces, clamped to the grid. For per-particle loops.
Vec3f sample_velocity_fast(const GridDesc& g, const MacVelocity& vel, const Vec3f& p);

/// sample_cell(g, f, p) (sim/grid/mac_grid.h), bitwise equal, without the libm calls:
/// trilinear value of the cell-centred field f at world point p (m), clamped to the grid.
float sample_cell_fast(const GridDesc& g, const Array3f& f, const Vec3f& p);

/// Distance (cells) from the free surface inside which MacCormack velocity advection
/// reverts to semi-Lagrangian when a level set is given.
inline constexpr float kMacCormackSurfaceBand = 1.0f;

}  // namespace bubbles
