#include "sim/scene/scene_schema.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include "sim/scene/scene.h"
#include "sim/scene/scene_sections.h"

namespace bubbles {

bool Range::contains(double v) const {
  if (std::isnan(v)) return false;
  if (std::isinf(v) && !(allow_inf && v > 0)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

std::string format_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (v == std::trunc(v) && std::fabs(v) < 1e15) return std::to_string(int64_t(v));  // 100000, not 1e+05
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A float default as the shortest decimal that reads back to the same float, so 1e-5f is
// documented as 1e-05 and not 9.99999974737875e-06.
double from_float(float f) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), f);
  return std::strtod(std::string(buf, r.ptr).c_str(), nullptr);
}

Range between(double lo, double hi) { return Range{lo, hi, false, false, false}; }
Range above_upto(double lo, double hi) { return Range{lo, hi, true, false, false}; }
Range at_least(double lo) { return Range{lo, kInf, false, false, false}; }

KeySpec key_bool(std::string name, bool def, std::string desc) {
  KeySpec k;
  k.name = std::move(name);
  k.type = KeyType::Bool;
  k.default_value.b = def;
  k.description = std::move(desc);
  return k;
}

KeySpec key_int(std::string name, Presence p, int64_t def, Range range, std::string desc) {
  KeySpec k;
  k.name = std::move(name);
  k.type = KeyType::Int;
  k.presence = p;
  k.default_value.i = def;
  k.range = range;
  k.description = std::move(desc);
  return k;
}

KeySpec key_float(std::string name, std::string unit, Presence p, double def, Range range, std::string desc) {
  KeySpec k;
  k.name = std::move(name);
  k.type = KeyType::Float;
  k.unit = std::move(unit);
  k.presence = p;
  k.default_value.f = def;
  k.range = range;
  k.description = std::move(desc);
  return k;
}

KeySpec key_vec3(std::string name, std::string unit, Presence p, Vec3f def, Range range, std::string desc) {
  KeySpec k;
  k.name = std::move(name);
  k.type = KeyType::Vec3;
  k.unit = std::move(unit);
  k.presence = p;
  k.default_value.v = {from_float(def.x), from_float(def.y), from_float(def.z)};
  k.range = range;
  k.description = std::move(desc);
  return k;
}

KeySpec key_choice(std::string name, Presence p, std::vector<std::string> choices, std::string def, std::string desc) {
  KeySpec k;
  k.name = std::move(name);
  k.type = KeyType::Choice;
  k.presence = p;
  k.choices = std::move(choices);
  k.default_value.s = std::move(def);
  k.description = std::move(desc);
  return k;
}

KeySpec key_string(std::string name, std::string default_doc, std::string desc) {
  KeySpec k;
  k.name = std::move(name);
  k.type = KeyType::String;
  k.default_doc = std::move(default_doc);
  k.description = std::move(desc);
  return k;
}

KeySpec key_table(std::string name, std::string subsection, std::string desc) {
  KeySpec k;
  k.name = std::move(name);
  k.type = KeyType::Table;
  k.subsection = std::move(subsection);
  k.description = std::move(desc);
  return k;
}

// Positions (m) anywhere within +-10 km: wide enough for any scene, narrow enough that
// float coordinates keep sub-millimetre precision.
const Range kPosition = between(-1e4, 1e4);

std::vector<KeySpec> shape_keys(const std::string& what) {
  return {
      key_choice("shape", Presence::Required, {"box", "sphere", "capsule"}, "",
                 "Kind of " + what + "; selects which of the keys below apply."),
      key_vec3("min", "m", Presence::Conditional, {}, kPosition, "box: min corner (required for a box)."),
      key_vec3("max", "m", Presence::Conditional, {}, kPosition,
               "box: max corner, each component > min's (required for a box)."),
      key_vec3("center", "m", Presence::Conditional, {}, kPosition, "sphere: centre (required for a sphere)."),
      key_float("radius", "m", Presence::Conditional, 0.0, above_upto(0.0, 1e4),
                "sphere, capsule: radius (required for both)."),
      key_vec3("a", "m", Presence::Conditional, {}, kPosition, "capsule: first end of the axis (required)."),
      key_vec3("b", "m", Presence::Conditional, {}, kPosition, "capsule: second end of the axis (required)."),
  };
}

// Colours and radiances: linear RGB, non-negative.
const Range kColor = between(0, 1e6);
const Range kRadiance = between(0, 1e9);
const Range kAlbedo = between(0, 1);
const Range kDirection = between(-1e4, 1e4);
const Range kIor = between(1, 4);

// The sections that decide how a frame looks ([render], [camera], [environment], [light])
// and the still-frame content ([floor], [[bubble]], [[bubble_cloud]]); defaults from the
// default-constructed RenderSettings / StillFrameSettings (render_settings.h).
void add_render_sections(std::vector<SectionSpec>& s) {
  const RenderSettings rs{};
  const CameraSettings& cam = rs.camera;
  const EnvironmentSettings& env = rs.environment;
  const AreaLightSettings& light = rs.area_light;
  const WaterLook& look = rs.water;
  const StillFrameSettings still{};

  KeySpec bubble_ior = key_float("bubble_ior", "", Presence::Conditional, 0.0, kIor,
                                 "IOR used at bubble walls (lookdev); physically equal to ior.");
  bubble_ior.default_doc = "ior";
  s.push_back({"render", false, false, false,
               "How frames are sampled and what the water looks like. Writing this table turns rendering on "
               "(`bubbles run` renders its frames). The water and bubbles are one dielectric solid, water minus "
               "the bubbles (Hong et al. 2008, section 5), with exact Fresnel at every water/air interface and "
               "Beer-Lambert absorption inside the water. The render seed is [scene] seed: same seed and "
               "settings, same image. width * height must be at most 67108864 pixels (64 Mpixel).",
               {key_bool("enabled", true, "Rendering on or off (default: on when [render] is written, else off)."),
                key_int("width", Presence::Defaulted, cam.width, between(1, 16384), "Image width in pixels."),
                key_int("height", Presence::Defaulted, cam.height, between(1, 16384), "Image height in pixels."),
                key_int("spp", Presence::Defaulted, rs.spp, between(1, 1000000), "Samples per pixel."),
                key_int("max_depth", Presence::Defaulted, rs.max_depth, between(1, 1024),
                        "Path vertices before a path is terminated."),
                key_int("rr_depth", Presence::Defaulted, rs.rr_depth, between(0, 1024),
                        "Russian roulette starts after this many vertices (>= max_depth: never)."),
                key_float("exposure", "stops", Presence::Defaulted, from_float(rs.exposure), between(-20, 20),
                          "PNG = tonemap(2^exposure * radiance); the EXR stays linear and unscaled."),
                key_float("bubble_radius_scale", "", Presence::Defaulted, from_float(rs.bubble_radius_scale),
                          above_upto(0, 100), "Multiplies every bubble radius when a frame is built (lookdev)."),
                key_int("tile_size", Presence::Defaulted, rs.tile_size, between(1, 4096),
                        "Pixels per tile edge; tiles render in parallel."),
                key_float("ior", "", Presence::Defaulted, from_float(look.ior), kIor,
                          "Index of refraction of water relative to air, at every water/air interface."),
                bubble_ior,
                key_vec3("absorption", "1/m", Presence::Defaulted, look.absorption, kColor,
                         "Absorption coefficient sigma_a of water per RGB channel (default: pure water, Pope & "
                         "Fry 1997 at 650, 550, 450 nm)."),
                key_float("absorption_scale", "", Presence::Defaulted, from_float(look.absorption_scale),
                          between(0, 1e6), "Multiplies absorption (0: clear water)."),
                key_float("roughness", "", Presence::Defaulted, from_float(look.roughness), kAlbedo,
                          "GGX alpha of the water surface; 0 is a smooth surface with exact Fresnel."),
                key_float("bubble_roughness", "", Presence::Defaulted, from_float(look.bubble_roughness), kAlbedo,
                          "GGX alpha of the bubble walls."),
                key_bool("obstacles", still.obstacles, "Draw the scene's [[obstacle]]s as diffuse meshes.")},
               &apply_render_section});

  KeySpec eye = key_vec3("eye", "m", Presence::Conditional, {}, kPosition,
                         "Camera position; absent: auto-framed (see the rule above).");
  eye.default_doc = "auto";
  KeySpec target = key_vec3("target", "m", Presence::Conditional, {}, kPosition,
                            "Point the camera looks at (view direction target - eye); absent: the domain's centre.");
  target.default_doc = "domain centre";
  s.push_back({"camera", false, false, false,
               "Pinhole camera. eye must differ from target and up must not be parallel to the view direction. "
               "Auto-framing (eye absent, or no [camera] at all): the camera looks at target (default the domain's "
               "centre) along -z from slightly above, from the direction (0, sin 15 deg, cos 15 deg), at the "
               "smallest distance at which all 8 corners of the domain box lie within 95 % of the vertical fov "
               "and of the horizontal fov (tan of the half-angle times width / height). Image row 0 is the top.",
               {eye, target,
                key_vec3("up", "", Presence::Defaulted, cam.up, kDirection,
                         "Approximate up direction (re-orthogonalised against the view direction)."),
                key_float("fov", "deg", Presence::Defaulted, from_float(cam.fov_y_deg), Range{0, 180, true, true, false},
                          "Full vertical field of view.")},
               &apply_camera_section});

  const char* kind_names[] = {"sky", "uniform", "hdr"};
  KeySpec file = key_string("file", "-",
                            "kind = \"hdr\": equirectangular image (Radiance .hdr or any float image stb_image "
                            "reads), relative to the scene file's folder; must exist. Only with kind = \"hdr\".");
  file.presence = Presence::Conditional;
  s.push_back({"environment", false, false, false,
               "Light from everything outside the scene, seen by rays that leave it: a procedural sky (zenith to "
               "horizon gradient above the horizon, ground colour below, optional sun disk), a uniform colour, or "
               "an equirectangular HDR image. Radiances are linear RGB.",
               {key_choice("kind", Presence::Defaulted, {"sky", "uniform", "hdr"}, kind_names[int(env.kind)],
                           "Which environment."),
                key_vec3("color", "", Presence::Defaulted, env.color, kColor, "kind = \"uniform\": radiance."),
                file,
                key_float("intensity", "", Presence::Defaulted, from_float(env.intensity), between(0, 1e6),
                          "Multiplies the environment's radiance."),
                key_float("rotation", "deg", Presence::Defaulted, from_float(env.rotation_deg), between(-360, 360),
                          "Rotation of the environment about +y."),
                key_vec3("zenith", "", Presence::Defaulted, env.sky_zenith, kColor, "Sky: radiance straight up."),
                key_vec3("horizon", "", Presence::Defaulted, env.sky_horizon, kColor, "Sky: radiance at the horizon."),
                key_vec3("ground", "", Presence::Defaulted, env.ground, kColor, "Sky: radiance below the horizon."),
                key_vec3("sun_direction", "", Presence::Defaulted, env.sun_direction, kDirection,
                         "Sky: direction towards the sun (normalised; non-zero when sun_angular_radius > 0)."),
                key_float("sun_angular_radius", "deg", Presence::Defaulted, from_float(env.sun_angular_radius_deg),
                          between(0, 90), "Sky: angular radius of the sun disk; 0: no sun."),
                key_vec3("sun_radiance", "", Presence::Defaulted, env.sun_radiance, kRadiance,
                         "Sky: radiance of the sun disk.")},
               &apply_environment_section});

  s.push_back({"light", false, false, false,
               "An optional one-sided parallelogram area light: points corner + s edge_u + t edge_v, s and t in "
               "[0, 1], emitting on the side of cross(edge_u, edge_v). Writing this table turns it on. The edges "
               "must be non-zero and not parallel.",
               {key_bool("enabled", true, "Light on or off (default: on when [light] is written, else off)."),
                key_vec3("corner", "m", Presence::Defaulted, light.corner, kPosition, "One corner."),
                key_vec3("edge_u", "m", Presence::Defaulted, light.edge_u, kDirection, "First edge from the corner."),
                key_vec3("edge_v", "m", Presence::Defaulted, light.edge_v, kDirection, "Second edge from the corner."),
                key_vec3("radiance", "", Presence::Defaulted, light.radiance, kRadiance,
                         "Emitted radiance (linear RGB).")},
               &apply_light_section});

  KeySpec floor_y = key_float("y", "m", Presence::Conditional, 0.0, kPosition,
                              "Height of the floor; at most domain min.y (the floor lies under the domain).");
  floor_y.default_doc = "domain min.y";
  s.push_back({"floor", false, false, false,
               "A diffuse floor drawn under the domain: a horizontal square of two triangles, centred under the "
               "domain and 50 times its largest extent wide. Writing this table turns it on.",
               {key_bool("enabled", true, "Floor on or off (default: on when [floor] is written, else off)."),
                floor_y,
                key_vec3("albedo", "", Presence::Defaulted, still.floor_albedo, kAlbedo,
                         "Diffuse reflectance (linear RGB)."),
                key_bool("checker", still.floor_checker,
                         "Modulate the albedo with a two-tone checker of checker_size squares."),
                key_float("checker_size", "m", Presence::Defaulted, from_float(still.floor_checker_size),
                          above_upto(0, 1e4), "Edge of one checker square.")},
               &apply_floor_section});

  s.push_back({"bubble", true, false, false,
               "Bubbles of the still frame (`bubbles render SCENE` renders the initial water with them, without "
               "simulating). Overlapping bubbles render as one merged cavity; a bubble crossing the water surface "
               "opens it. The radius is at most the domain's largest extent.",
               {key_vec3("center", "m", Presence::Required, {}, kPosition, "Centre."),
                key_float("radius", "m", Presence::Required, 0.0, above_upto(0.0, 1e4), "Radius.")},
               &apply_bubble_section});

  s.push_back({"bubble_cloud", true, false, false,
               "Random bubbles of the still frame: `count` bubbles with centres uniform in the box [min, max) and "
               "radii uniform in [radius_min, radius_max), drawn from [scene] seed (same seed, same cloud; cloud n "
               "uses PCG32 stream n, so a cloud does not change when another one does). radius_min <= radius_max "
               "<= the domain's largest extent.",
               {key_vec3("min", "m", Presence::Required, {}, kPosition, "Min corner of the box."),
                key_vec3("max", "m", Presence::Required, {}, kPosition,
                         "Max corner of the box, each component > min's."),
                key_int("count", Presence::Required, 0, between(1, 10000000), "Number of bubbles."),
                key_float("radius_min", "m", Presence::Required, 0.0, above_upto(0.0, 1e4), "Smallest radius."),
                key_float("radius_max", "m", Presence::Required, 0.0, above_upto(0.0, 1e4),
                          "Largest radius, >= radius_min.")},
               &apply_bubble_cloud_section});
}

std::vector<SectionSpec> build_schema() {
  const Scene scene_defaults{};
  const SolverSettings solver{};
  const OutputSettings output{};
  std::vector<SectionSpec> s;

  s.push_back({"scene", false, false, false, "Identity of the scene.",
               {key_string("name", "file stem",
                           "Name used in output and stats; defaults to the file name without extension."),
                key_int("seed", Presence::Defaulted, int64_t(scene_defaults.seed), at_least(0),
                        "Seed of every random choice in the run (particle seeding); same seed, same run.")},
               &apply_scene_section});

  s.push_back({"domain", false, true, false,
               "The simulation box and its grid. Cells are cubic: dx = (max.x - min.x) / cells, "
               "ny = round((max.y - min.y) / dx), nz = round((max.z - min.z) / dx). The y and z "
               "extents must be whole numbers of cells (within 1e-3 of a cell); the error names the "
               "max to use. Gravity usually points along -y, so y is up.",
               {key_vec3("min", "m", Presence::Required, {}, kPosition, "Min corner of the box."),
                key_vec3("max", "m", Presence::Required, {}, kPosition,
                         "Max corner of the box, each component > min's."),
                key_int("cells", Presence::Required, 0, between(4, 65536),
                        "Cells along x; sets dx. The estimated memory of the run must fit the machine "
                        "(see Memory below)."),
                key_bool("slab", false,
                         "2D case: nz = 1 and the z extent becomes one cell (dx) centred on "
                         "(min.z + max.z) / 2; z walls must be solid (closed or no-slip, the same there: a slab "
                         "has no shear along z)."),
                key_table("walls", "domain.walls",
                          "Which box faces are solid; an inline table or a [domain.walls] table.")},
               &apply_domain_section});

  SectionSpec walls{"domain.walls", false, false, true,
                    "Boundary type of each face of the box: \"closed\" is a free-slip solid wall (no flow "
                    "through it, no shear stress), \"no-slip\" a solid wall that also holds the tangential "
                    "velocity at 0 (it differs from \"closed\" only when [physics] viscosity or "
                    "air_viscosity is > 0), \"open\" is open to air (pressure 0 outside; water may leave).",
                    {},
                    nullptr};
  const char* wall_names[6] = {"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"};
  for (int w = 0; w < 6; ++w) {
    const bool open_top = w == 3;
    walls.keys.push_back(key_choice(wall_names[w], Presence::Defaulted, {"closed", "open", "no-slip"},
                                    open_top ? "open" : "closed",
                                    std::string("Face at ") + (w % 2 ? "max." : "min.") + "xyz"[w / 2] + "."));
  }
  s.push_back(walls);

  s.push_back({"physics", false, false, false,
               "Body force, materials and the fluid model. Physical water and air (about 20 C): density 1000 "
               "and 1.2 kg/m^3, viscosity 1.0e-3 and 1.8e-5 Pa s, surface tension 0.0728 N/m.",
               {key_vec3("gravity", "m/s^2", Presence::Defaulted, scene_defaults.gravity, between(-1000, 1000),
                         "Gravitational acceleration."),
                key_choice("model", Presence::Defaulted, {"free-surface", "two-phase"},
                           solver.model == FluidModel::TwoPhase ? "two-phase" : "free-surface",
                           "What the grid solves: \"free-surface\" solves the water only (air is a void at "
                           "pressure 0, velocity extrapolated into it); \"two-phase\" solves water and air "
                           "together with the density jump across the level set (air pockets, bubbles)."),
                key_float("density", "kg/m^3", Presence::Defaulted, from_float(solver.density),
                          between(1, 1e5), "Water density."),
                key_float("air_density", "kg/m^3", Presence::Defaulted, from_float(solver.air_density),
                          above_upto(0, 1e5),
                          "Air density; used only by the two-phase model, where it must be < density."),
                key_float("viscosity", "Pa s", Presence::Defaulted, from_float(solver.viscosity), between(0, 1e4),
                          "Dynamic viscosity of the water. With viscosity = 0 and air_viscosity = 0 the "
                          "implicit viscosity solve is off (inviscid)."),
                key_float("air_viscosity", "Pa s", Presence::Defaulted, from_float(solver.air_viscosity),
                          between(0, 1e4),
                          "Dynamic viscosity of the air; used only by the two-phase model. 0 together with "
                          "viscosity = 0 turns the implicit viscosity solve off."),
                key_float("surface_tension", "N/m", Presence::Defaulted, from_float(solver.surface_tension),
                          between(0, 100),
                          "Water/air surface tension sigma (pressure jump sigma * curvature across the "
                          "interface); 0 turns it off. Works in both models.")},
               &apply_physics_section});

  s.push_back({"solver", false, false, false, "Grid solver settings.",
               {key_float("cfl", "", Presence::Defaulted, from_float(solver.cfl), above_upto(0, 10),
                          "Largest number of cells a fluid element may cross in one step."),
                key_float("max_dt", "s", Presence::Defaulted, from_float(solver.max_dt), above_upto(0, 1),
                          "Upper bound on the step size."),
                key_choice("advection", Presence::Defaulted, {"semi-lagrangian", "maccormack"},
                           solver.advection == AdvectionScheme::MacCormack ? "maccormack" : "semi-lagrangian",
                           "Advection scheme: first-order semi-Lagrangian (Stam 1999) or MacCormack with "
                           "the min/max clamp (Selle et al. 2008)."),
                key_float("pressure_tolerance", "", Presence::Defaulted, from_float(solver.pressure_tolerance),
                          between(1e-10, 0.1), "Relative residual at which the pressure solve stops."),
                key_int("pressure_max_iterations", Presence::Defaulted, solver.pressure_max_iterations,
                        between(1, 100000), "Iteration cap of the pressure solve."),
                key_bool("particle_level_set", solver.particle_level_set,
                         "Particle level set correction (Enright et al. 2002) on or off."),
                key_int("pls_particles_per_cell", Presence::Defaulted, solver.pls_particles_per_cell,
                        between(1, 128), "PLS particles per sign seeded in each band cell."),
                key_int("reinit_every", Presence::Defaulted, solver.reinit_every, between(1, 1000),
                        "Reinitialise the level set every N steps."),
                key_int("extrapolation_layers", Presence::Defaulted, solver.extrapolation_layers,
                        between(1, 64), "Cells of velocity extended into the air."),
                key_bool("volume_correction", solver.volume_correction,
                         "After every step shift the level set by (V - V0) / interface area so the water "
                         "volume stays at its start value V0 (a global correction; it hides, not removes, "
                         "the solver's own volume error). Only for a closed domain without [[source]]s.")},
               &apply_solver_section});

  s.push_back({"output", false, false, false, "What a run produces.",
               {key_int("frames", Presence::Defaulted, output.frames, between(1, 1000000),
                        "Number of frames to simulate."),
                key_float("fps", "1/s", Presence::Defaulted, from_float(output.fps), above_upto(0, 1000),
                          "Frames per second of simulated time."),
                key_bool("write_vdb", output.write_vdb, "Write the level set of each frame as DIR/cache/NNNN.vdb."),
                key_int("checkpoint_every", Presence::Defaulted, output.checkpoint_every, between(0, 1000000),
                        "Write the full solver state every N frames to DIR/checkpoint/NNNN.ckpt (the latest "
                        "one is kept), so `bubbles run SCENE -o DIR --resume` continues a killed run; 0: never.")},
               &apply_output_section});

  s.push_back({"water", true, false, false,
               "Initial water: the union of all [[water]] shapes. Each must overlap the domain.",
               shape_keys("water body"), &apply_water_section});

  s.push_back({"air", true, false, false,
               "Air pockets cut out of the initial water: initial phi = max(phi_water, -phi_air), where "
               "phi_water is the signed distance of the union of [[water]] and phi_air that of the union of "
               "[[air]] (negative inside). Each must overlap the domain. With the two-phase model a pocket "
               "under water rises as a bubble; with the free-surface model it is an empty void at pressure "
               "0 that the water falls into.",
               shape_keys("air pocket"), &apply_air_section});

  SectionSpec source{"source", true, false, false,
                     "Inflow regions (pouring): inside the shape, water is added and its velocity set "
                     "while start <= t < end. Each must overlap the domain.",
                     shape_keys("inflow region"), &apply_source_section};
  source.keys.push_back(key_vec3("velocity", "m/s", Presence::Defaulted, {}, between(-100, 100),
                                 "Velocity imposed inside the region."));
  source.keys.push_back(key_float("start", "s", Presence::Defaulted, 0.0, Range{0, kInf, false, true, false},
                                  "Time the inflow starts."));
  KeySpec end = key_float("end", "s", Presence::Defaulted, kInf, Range{0, kInf, true, false, true},
                          "Time the inflow stops; must be > start; inf or omitted: never stops.");
  end.default_doc = "inf";
  source.keys.push_back(end);
  s.push_back(source);

  s.push_back({"obstacle", true, false, false,
               "Static solids, voxelised at cell centres (no flow through them). Each must overlap the domain.",
               shape_keys("obstacle"), &apply_obstacle_section});

  // [bubbles]: defaults from the driver's own settings, so the reference cannot drift.
  const BubbleSystemSettings bs{};
  const BubblePreset& pr = bs.preset;
  const SphForceParams& sp = bs.sph;
  const BubbleScene bscene{};
  s.push_back({"bubbles", false, false, false,
               "SPH bubbles too small for the grid (Hong et al. 2008, sections 3.2-4), coupled both ways to "
               "the water: drag (eq. 5) and lift (eq. 6) act on the bubbles and their reactions on the grid, "
               "once per grid step. Writing this table (or any [[emitter]]) turns bubbles on. Each force "
               "has its own switch and coefficient. The defaults are the physical preset of docs/bubbles.md "
               "(tap water: rise speeds within 10 % of measured ones for 1-10 mm bubbles). Water and air "
               "densities and gravity come from [physics].",
               {key_bool("enabled", true,
                         "Bubbles on or off (default: on when [bubbles] or [[emitter]] is written, else off)."),
                key_int("max_bubbles", Presence::Defaulted, int64_t(bs.max_bubbles), between(1, 100000000),
                        "Cap on live bubbles. Once reached, new bubbles (emitters, escaped air) are refused "
                        "and counted in stats.jsonl (bubbles_refused); existing ones are never culled."),
                key_float("radius_min", "m", Presence::Conditional, 0.0, above_upto(0.0, 1e4),
                          "Smallest emitted radius; default 0.3 dx (paper section 5). Emitters without radii "
                          "use radius_min and radius_max; allowed 0.01 dx to 2 dx."),
                key_float("radius_max", "m", Presence::Conditional, 0.0, above_upto(0.0, 1e4),
                          "Largest emitted radius; default 0.8 dx; >= radius_min, <= 2 dx."),
                key_bool("escaped_air", true,
                         "Air particles of the particle level set that escape into the water become bubbles "
                         "of their own radius (paper section 3). Needs [solver] particle_level_set."),
                key_float("cfl", "", Presence::Defaulted, from_float(bs.cfl), above_upto(0, 10),
                          "A substep moves no bubble more than cfl times the smallest radius."),
                key_int("min_substeps", Presence::Defaulted, bs.min_substeps, between(1, 10000),
                        "At least this many SPH substeps per grid step."),
                key_int("max_substeps", Presence::Defaulted, bs.max_substeps, between(1, 10000),
                        "At most this many SPH substeps per grid step (>= min_substeps); the substep grows "
                        "to fit when the CFL would need more."),
                key_choice("water", Presence::Defaulted, {"contaminated", "clean"},
                           pr.water == WaterKind::kClean ? "clean" : "contaminated",
                           "Drag law of Tomiyama et al. 1998: \"contaminated\" (tap water, rigid bubble "
                           "surface) or \"clean\" (pure water, mobile surface)."),
                key_float("water_viscosity", "Pa s", Presence::Defaulted, pr.fluid.mu_w, above_upto(0, 1e4),
                          "Water viscosity in the drag law's Reynolds number (independent of the grid's "
                          "[physics] viscosity, which may stay 0)."),
                key_float("surface_tension", "N/m", Presence::Defaulted, pr.fluid.sigma, above_upto(0, 100),
                          "Surface tension in the drag law's Eotvos number."),
                key_choice("drag", Presence::Defaulted, {"tomiyama", "constant", "off"}, "tomiyama",
                           "Drag, eq. (5): k_drag from Tomiyama's C_D (k = C_D rho_w pi / 2), a constant "
                           "drag_k, or off."),
                key_choice("shape_drag", Presence::Defaulted, {"grace", "tomiyama"},
                           pr.shape_drag == ShapeDrag::kGrace ? "grace" : "tomiyama",
                           "Drag coefficient of deformed bubbles (Tomiyama's Eo branch): \"grace\" = Grace 1976's "
                           "correlation recast as C_D (within 10 % of published rise speeds for 1-10 mm, "
                           "docs/bubbles.md §3.1) or \"tomiyama\" = 8/3 Eo/(Eo + 4) (Mendelson's speed)."),
                key_float("drag_k", "kg/m^3", Presence::Defaulted, from_float(pr.drag_k), between(0, 1e9),
                          "k_drag of eq. (5) when drag = \"constant\"."),
                key_bool("lift", pr.lift_on, "Lift, eq. (6), on or off."),
                key_float("lift_coefficient", "", Presence::Defaulted, from_float(pr.lift_cl), between(0, 100),
                          "C_L of eq. (6): k_lift = C_L rho_w (0.5: Auton 1987)."),
                key_float("added_mass", "", Presence::Defaulted, from_float(pr.added_mass_cm), between(0, 100),
                          "Added-mass coefficient C_m: bubble inertia (rho_air + C_m rho_water) V."),
                key_choice("buoyancy", Presence::Defaulted, {"volume", "terminal", "off"}, "volume",
                           "Buoyancy (section 4.4): proportional to volume, driven towards a terminal rise "
                           "speed (the paper's alternative), or off."),
                key_choice("terminal_model", Presence::Defaulted, {"drag-law", "linear"}, "drag-law",
                           "buoyancy = \"terminal\": U_t from the drag law's steady rise, or U_t = "
                           "terminal_slope * r."),
                key_float("terminal_slope", "1/s", Presence::Defaulted, from_float(pr.terminal_slope),
                          above_upto(0, 1e6), "U_t / r for terminal_model = \"linear\"."),
                key_float("terminal_rate", "1/s", Presence::Defaulted, from_float(pr.terminal_rate),
                          above_upto(0, 1e6), "Relaxation rate towards U_t for buoyancy = \"terminal\"."),
                key_bool("disturbance", pr.disturbance_on,
                         "Random disturbance of lone bubbles (section 4.3), seeded from [scene] seed."),
                key_float("disturbance_accel", "m/s^2", Presence::Defaulted, from_float(pr.disturbance_accel),
                          between(0, 1e4), "Amplitude of the disturbance per component."),
                key_bool("pressure", sp.pressure_on, "SPH pressure between bubbles, eq. (4), on or off."),
                key_float("pressure_k", "m^2/s^2", Presence::Defaulted, from_float(sp.pressure_k),
                          between(0, 1e9), "k of P = k rho, eq. (4)."),
                key_bool("cohesion", sp.cohesion_on, "Cohesive attraction, eq. (8), on or off."),
                key_float("cohesion_k", "N m^6/kg", Presence::Defaulted, from_float(sp.cohesion_k),
                          between(0, 1e9), "k_attraction of eq. (8)."),
                key_bool("vorticity_confinement", sp.vorticity_on,
                         "SPH vorticity confinement, eq. (7), on or off (the meandering paths of the paper)."),
                key_float("vorticity_epsilon", "N m^3/kg", Presence::Defaulted, from_float(sp.vorticity_eps),
                          between(0, 1e9), "epsilon of eq. (7)."),
                key_float("support_scale", "", Presence::Defaulted, from_float(sp.support_scale),
                          between(1, 10), "SPH support h = support_scale * r (adaptive radius)."),
                key_int("max_neighbors", Presence::Defaulted, sp.max_neighbors, between(1, 100000),
                        "Cap on the neighbours one bubble interacts with (the first ones in the neighbour "
                        "grid's fixed order); bounds the cost when bubbles are crammed together. Normal "
                        "scenes have about 10-30; stats.jsonl counts capped bubbles (bubbles_neighbor_capped)."),
                key_float("max_slip_speed", "m/s", Presence::Defaulted, from_float(bs.max_slip_speed),
                          between(0, 1e4),
                          "Cap on a bubble's speed relative to the water after each substep; the removed "
                          "momentum goes to the water. 0 turns it off. Default 2 m/s, 3-6 times any steady "
                          "bubble slip (stats.jsonl: bubbles_slip_capped)."),
                key_float("max_reaction_accel", "m/s^2", Presence::Defaulted,
                          from_float(bscene.max_reaction_accel), above_upto(0, 1e6),
                          "Cap on each grid face's reaction acceleration (drag and lift on the water, once "
                          "per grid step); the momentum reported is the capped one. In the dilute model a "
                          "cell's water gets about its bubbles' buoyancy rho_w g V_air, i.e. g times the "
                          "cell's air fraction per unit water mass, which means nothing past a fraction of 1; "
                          "default 2 g = 19.62 m/s^2 (stats.jsonl: bubbles_reactions_capped)."),
                key_bool("self_induced_correction", bs.self_induced_correction,
                         "Drag and lift see the water without the bubble's own reaction (the self-induced "
                         "velocity of point-particle two-way coupling, docs/bubbles.md §7). Off: bubbles "
                         "heavier than ~0.1 of their cell's water rise too fast."),
                key_bool("water_feedback", bs.water_feedback,
                         "Substeps see the water's answer to the reactions already given in the grid step, "
                         "with drag implicit in both bubble and water (stable for bubbles heavier than "
                         "their cell's water). Off: the water is frozen through the grid step.")},
               &apply_bubbles_section});

  SectionSpec emitter{"emitter", true, false, false,
                      "Box sources of bubbles (e.g. seeded at the bottom of calm water, Fig. 3): while start <= "
                      "t < end, `rate` bubbles per second appear at uniform positions in [min, max) with radii "
                      "uniform in [radius_min, radius_max). Each must overlap the domain; positions in "
                      "obstacles are refused.",
                      {key_vec3("min", "m", Presence::Required, {}, kPosition, "Min corner of the box."),
                       key_vec3("max", "m", Presence::Required, {}, kPosition,
                                "Max corner of the box, each component > min's."),
                       key_float("rate", "1/s", Presence::Required, 0.0, between(0, 1e9), "Bubbles per second."),
                       key_float("radius_min", "m", Presence::Conditional, 0.0, above_upto(0.0, 1e4),
                                 "Smallest radius; default [bubbles] radius_min."),
                       key_float("radius_max", "m", Presence::Conditional, 0.0, above_upto(0.0, 1e4),
                                 "Largest radius; default [bubbles] radius_max."),
                       key_vec3("velocity", "m/s", Presence::Defaulted, {}, between(-100, 100),
                                "Initial velocity of the new bubbles.")},
                      &apply_emitter_section};
  emitter.keys.push_back(key_float("start", "s", Presence::Defaulted, 0.0, Range{0, kInf, false, true, false},
                                   "Time the emitter starts."));
  KeySpec em_end = key_float("end", "s", Presence::Defaulted, kInf, Range{0, kInf, true, false, true},
                             "Time the emitter stops; must be > start; inf or omitted: never stops.");
  em_end.default_doc = "inf";
  emitter.keys.push_back(em_end);
  s.push_back(emitter);

  add_render_sections(s);
  return s;
}

}  // namespace

const std::vector<SectionSpec>& scene_schema() {
  static const std::vector<SectionSpec> schema = build_schema();
  return schema;
}

const SectionSpec* find_section(std::string_view name) {
  for (const SectionSpec& s : scene_schema())
    if (s.name == name) return &s;
  return nullptr;
}

const KeySpec* find_key(const SectionSpec& s, std::string_view name) {
  for (const KeySpec& k : s.keys)
    if (k.name == name) return &k;
  return nullptr;
}

namespace {

std::string range_text(const Range& r, const std::string& unit) {
  std::string t;
  const bool has_lo = std::isfinite(r.lo), has_hi = std::isfinite(r.hi);
  if (has_lo && has_hi && !r.lo_open && !r.hi_open) {
    t = format_number(r.lo) + " to " + format_number(r.hi);
  } else {
    if (has_lo) t += (r.lo_open ? "> " : ">= ") + format_number(r.lo);
    if (has_lo && has_hi) t += " and ";
    if (has_hi) t += (r.hi_open ? "< " : "<= ") + format_number(r.hi);
    if (!has_lo && !has_hi) t = "any finite number";
  }
  if (!unit.empty() && (has_lo || has_hi)) t += " " + unit;
  if (r.allow_inf) t += " (or inf)";
  return t;
}

std::string quoted_list(const std::vector<std::string>& items) {
  std::string t;
  for (size_t n = 0; n < items.size(); ++n) {
    if (n > 0) t += n + 1 == items.size() ? " or " : ", ";
    t += "\"" + items[n] + "\"";
  }
  return t;
}

}  // namespace

std::string allowed_text(const KeySpec& k) {
  switch (k.type) {
    case KeyType::Bool: return "true or false";
    case KeyType::Int: return "integer " + range_text(k.range, k.unit);
    case KeyType::Float: return range_text(k.range, k.unit);
    case KeyType::String: return "a non-empty string";
    case KeyType::Choice: return quoted_list(k.choices);
    case KeyType::Vec3: return "[x, y, z], each " + range_text(k.range, k.unit);
    case KeyType::Table: return "a table of the keys of [" + k.subsection + "]";
  }
  return {};
}

std::string default_text(const KeySpec& k) {
  if (!k.default_doc.empty()) return k.default_doc;
  if (k.presence == Presence::Required) return "required";
  if (k.presence == Presence::Conditional) return "-";
  const KeyValue& d = k.default_value;
  switch (k.type) {
    case KeyType::Bool: return d.b ? "true" : "false";
    case KeyType::Int: return std::to_string(d.i);
    case KeyType::Float: return format_number(d.f);
    case KeyType::String:
    case KeyType::Choice: return "\"" + d.s + "\"";
    case KeyType::Vec3:
      return "[" + format_number(d.v[0]) + ", " + format_number(d.v[1]) + ", " + format_number(d.v[2]) + "]";
    case KeyType::Table: return "see [" + k.subsection + "]";
  }
  return {};
}

std::string type_text(const KeySpec& k) {
  switch (k.type) {
    case KeyType::Bool: return "bool";
    case KeyType::Int: return "integer";
    case KeyType::Float: return "float";
    case KeyType::String: return "string";
    case KeyType::Choice: return "string";
    case KeyType::Vec3: return "[x, y, z]";
    case KeyType::Table: return "table";
  }
  return {};
}

}  // namespace bubbles
