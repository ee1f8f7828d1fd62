#pragma once
/// A validated scene: everything a run needs, in SI units. Built only by the loader
/// (scene_loader.h), which checks every key once; the solver trusts it (STYLE 11).
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>
#include "sim/core/vec.h"
#include "sim/grid/mac_grid.h"
#include "sim/scene/render_settings.h"
#include "sim/scene/shapes.h"
#include "sim/sph/bubble_settings.h"

namespace bubbles {

/// Advection scheme for velocity and level set.
enum class AdvectionScheme {
  SemiLagrangian,  ///< first order, unconditionally stable (Stam 1999)
  MacCormack       ///< second order with the min/max clamp (Selle et al. 2008)
};

/// What the grid solves (paper §1, §3: "model only what a scene needs").
enum class FluidModel {
  FreeSurface,  ///< water only; air is a pressure-free void, velocity extrapolated into it
  TwoPhase      ///< water and air both solved, variable density across the level set
};

/// Grid domain: a box in metres split into cubic cells.
struct DomainDesc {
  Vec3f min{}, max{};                 ///< world box (m); max - min == res * dx
  Vec3i res{};                        ///< cells per axis; res.z == 1 for a 2D slab
  float dx = 0.0f;                    ///< cell size (m)
  std::array<WallType, 6> walls{};    ///< -x, +x, -y, +y, -z, +z
  GridDesc grid() const { return GridDesc{res, dx, min}; }
  bool slab() const { return res.z == 1; }
};

/// An inflow region: inside `region`, water is added and its velocity set to `velocity`
/// while start <= t < end.
struct Source {
  Shape region;
  Vec3f velocity{};  ///< m/s
  float start = 0.0f;                                   ///< s
  float end = std::numeric_limits<float>::infinity();   ///< s
};

/// Grid solver settings.
struct SolverSettings {
  float cfl = 1.0f;               ///< max cells a fluid element may cross per step
  float max_dt = 1.0f / 60.0f;    ///< upper bound on the step (s)
  AdvectionScheme advection = AdvectionScheme::MacCormack;
  FluidModel model = FluidModel::FreeSurface;
  float density = 1000.0f;        ///< water density (kg/m^3)
  float air_density = 1.2f;       ///< air density (kg/m^3); used by the two-phase model
  float viscosity = 0.0f;         ///< water dynamic viscosity (Pa s); 0 with air 0: off
  float air_viscosity = 0.0f;     ///< air dynamic viscosity (Pa s); two-phase model only
  float surface_tension = 0.0f;   ///< water/air surface tension sigma (N/m); 0: off
  float pressure_tolerance = 1e-5f;   ///< relative residual of the pressure solve
  int pressure_max_iterations = 200;
  bool particle_level_set = true;     ///< Enright et al. 2002 correction on/off
  int pls_particles_per_cell = 16;    ///< per sign, seeded in the band
  int reinit_every = 1;               ///< reinitialise every N steps
  int extrapolation_layers = 4;       ///< cells of velocity extended into air
  /// Global volume correction: after each step the level set is shifted so the water
  /// volume stays at its start value (closed domains without sources only).
  bool volume_correction = false;
};

/// Frame output.
struct OutputSettings {
  int frames = 48;        ///< number of frames to produce
  float fps = 24.0f;      ///< frames per second of simulated time
  bool write_vdb = true;  ///< write DIR/cache/NNNN.vdb
  int checkpoint_every = 10;  ///< frames between checkpoints DIR/checkpoint/NNNN.ckpt (0: none)
};

/// SPH bubbles ([bubbles] and [[emitter]]; Hong et al. 2008 §3.2-§4). Off unless the
/// scene asks for them. The preset's fluid (densities, gravity) is filled from [physics].
struct BubbleScene {
  bool enabled = false;        ///< [bubbles] or [[emitter]] present (or bubbles.enabled)
  bool escaped_air = true;     ///< escaped air particles of the particle level set become bubbles
  float radius_min = 0.0f;     ///< default emitter radii (m); 0.3 dx unless given
  float radius_max = 0.0f;     ///< m; 0.8 dx unless given
  /// Cap (m/s^2) on each face's reaction acceleration in the force phase (the external
  /// hook, Simulation::phase_forces; sim/solver/face_forces.h): about g times the cell's
  /// air fraction in the dilute model, which means nothing past a fraction of 1. 2 g.
  float max_reaction_accel = 2.0f * 9.81f;
  BubbleSystemSettings system; ///< everything the bubble driver takes (seed = scene seed)
};

/// A complete, validated scene.
struct Scene {
  std::string name;           ///< from the file name or [scene] name
  std::string source_file;    ///< path it was loaded from ("<builtin>" for the default)
  std::string hash;           ///< hex hash of the file text (cache identity)
  std::string source_text;    ///< the file text the scene was parsed from (hash input; run folders keep a copy)
  uint64_t seed = 1;
  DomainDesc domain;
  std::vector<Shape> water;       ///< union of shapes = initial water
  std::vector<Shape> air;         ///< union of shapes cut out of the initial water (air pockets)
  std::vector<Source> sources;
  std::vector<Shape> obstacles;   ///< static solids, voxelised at cell centres
  Vec3f gravity{0.0f, -9.81f, 0.0f};  ///< m/s^2
  SolverSettings solver;
  OutputSettings output;
  BubbleScene bubbles;
  RenderSettings render;          ///< [render], [camera], [environment], [light]; seed = scene seed
  StillFrameSettings still;       ///< [floor], [[bubble]], [[bubble_cloud]], render.obstacles
};

}  // namespace bubbles
