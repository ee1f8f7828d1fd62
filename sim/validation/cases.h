#pragma once
/// Runners of the registered validation cases (one per published benchmark).
#include <array>
#include <vector>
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

// ---- SPH bubbles (issue 4; bubble_cases.cpp) --------------------------------------------

/// Terminal rise velocity (m/s) of an air bubble of diameter d (m) in contaminated water,
/// Clift, Grace & Weber 1978 eqs. (7-4)-(7-6) (Grace et al. 1976 ellipsoidal-regime
/// correlation, mu_ref = 0.0009 Pa s; valid Eo < 40, i.e. d < ~17 mm in water), with the
/// solid-sphere (Schiller-Naumann) drag balance below H = 2 (d < ~0.55 mm). Fluid
/// constants from f (rho_w, rho_a, mu_w, sigma, |gravity|).
double grace_contaminated_rise_velocity(double d, const FluidProps& f);

/// Published rise velocity of a bubble used by `terminal-velocity`.
struct BubbleRiseReference {
  double velocity = 0;  ///< m/s; NaN when no published value applies
  const char* source = "";  ///< where it comes from
};
/// validation-data.md §5 table at d = 2, 3, 5 mm (clean and contaminated); elsewhere
/// grace_contaminated_rise_velocity for contaminated water, NaN for clean water. d in m.
BubbleRiseReference bubble_rise_reference(double d, WaterKind water, const FluidProps& f);

/// Dominant frequency (Hz) of a lateral path xz[n] = (x, z) displacement (m) sampled at
/// times t[n] (s, increasing, possibly uneven): linear resampling onto N = t.size()
/// uniform points, mean removed, Hann window, peak of |DFT_x|^2 + |DFT_z|^2 over bins
/// 1..N/2. NaN for fewer than 8 samples. *nyquist (if given) receives 1/(2 dt) (Hz).
double lateral_dominant_frequency(const std::vector<double>& t, const std::vector<std::array<double, 2>>& xz,
                                  double* nyquist);

/// Single bubble rising in still water (3D free-surface tank, two-way coupled):
/// options diameter-mm, water, radius-cells, width-cells, depth-cells, coupling, offset-cells.
nlohmann::json run_terminal_velocity(const ValidateOptions& o);
/// Bubble pair released side by side, SPH vorticity confinement (eq. 7) on vs off;
/// options diameter-mm, radius-cells, vorticity-fraction, disturbance-fraction,
/// width-cells, depth-cells, max-dt, release centred|generic, axis-angle-deg, trace.
nlohmann::json run_zigzag(const ValidateOptions& o);
/// Momentum of bubbles + grid exchange over N grid steps, gravity and buoyancy off;
/// options res, steps, layout interior|walls.
nlohmann::json run_coupling_momentum(const ValidateOptions& o);

/// The hard-case matrix (issue 8; stress_cases.cpp): extreme scenes (density ratio 1000,
/// max CFL, 100 000 bubbles in one cell, corners and obstacles, empty domain, full of
/// water, strong cohesion, radii at both ends of the allowed range) each stepped in the
/// full Simulation. Per case: finished, nan_seen, max_kinetic_energy (J, water + bubbles),
/// volume_drift_percent (null without water), steps, seconds, pass; "res" is the per-axis
/// largest grid (cells) of the cases run. Options case (one case only; InputError naming
/// the cases otherwise), steps (grid steps of every case run, in [1, 10000]; default per case).
nlohmann::json run_stress(const ValidateOptions& o);

/// cpu vs vulkan backend after K grid steps of a scene (issue 6); options scene, steps.
nlohmann::json run_parity(const ValidateOptions& o);

}  // namespace bubbles
