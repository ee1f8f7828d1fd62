#pragma once
/// Runners of the registered validation cases (one per published benchmark).
#include <nlohmann/json.hpp>
#include "sim/scene/scene.h"
#include "sim/validation/validation.h"

namespace bubbles {

/// A 2D slab scene (res.z = 1) over [0,lx]x[0,ly] m with `nx` cells along x, closed walls
/// and an open top, gravity -9.81 m/s^2 along y; callers set water and solver options.
Scene validation_slab_scene(float lx, float ly, int nx);

/// The --scheme option (sl | maccormack; default maccormack).
AdvectionScheme scheme_option(const ValidateOptions& o);
/// "sl" or "maccormack".
const char* scheme_name(AdvectionScheme s);

/// Zalesak's disk (validation-data.md §1); options res, method ls|pls, scheme.
nlohmann::json run_zalesak(const ValidateOptions& o);
/// LeVeque's 3D deformation test (§2); options res, method ls|pls, scheme.
nlohmann::json run_deformation(const ValidateOptions& o);
/// Martin & Moyce dam break (§4); options res (cells along x), scheme, time-shift auto|none|T.
nlohmann::json run_dambreak(const ValidateOptions& o);
/// Hydrostatic tank (§9); options res, scheme.
nlohmann::json run_hydrostatic(const ValidateOptions& o);
/// Hysing et al. 2009 rising bubble (§3), test case 1 or 2; options case, res (cells
/// across the width), scheme, t-end.
nlohmann::json run_hysing(const ValidateOptions& o);
/// Two-phase column at rest (§9): max spurious velocity after 1 s; options ratio, res.
nlohmann::json run_still_column(const ValidateOptions& o);

/// Shape metrics of the gas region (phi > 0) of a slab level set, Hysing et al. 2009 §4:
/// area (m^2) and centroid from the smeared Heaviside, perimeter (m) from the
/// marching-squares polyline of phi = 0 through the cell centres, circularity
/// = 2 sqrt(pi area) / perimeter, and the area-weighted mean vertical velocity (m/s)
/// when a velocity field is given.
struct BubbleShape2D {
  double area = 0, centroid_x = 0, centroid_y = 0, perimeter = 0, circularity = 0, rise_velocity = 0;
};
BubbleShape2D measure_bubble_2d(const GridDesc& g, const Array3f& phi, const MacVelocity* u = nullptr);

/// Advection order on a smooth field (§9, Selle et al. 2008); options scheme, res (coarsest).
nlohmann::json run_advection_order(const ValidateOptions& o);

}  // namespace bubbles
