#include "render/scene/frame_builder.h"

#include <algorithm>
#include <cmath>
#include "sim/core/parallel.h"
#include "sim/core/rng.h"
#include "sim/io/vdb_cache.h"
#include "sim/sph/bubble_particles.h"

namespace bubbles::render {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Tessellated obstacles deviate from their shape by less than this fraction of a cell.
constexpr float kChordErrorCells = 1.0f / 20.0f;
// Bounds on the segments of a tessellated circle (the upper one keeps a huge obstacle on a
// fine grid from producing an unbounded mesh; it binds only for radius / dx > ~10^7).
constexpr int kMinSegments = 8, kMaxSegments = 8192;
// The floor square is this many times the domain's largest extent on a side.
constexpr float kFloorExtentFactor = 50.0f;

void add_quad(Mesh& m, int a, int b, int c, int d) {
  m.triangles.emplace_back(a, b, c);
  m.triangles.emplace_back(a, c, d);
}

// The 12 triangles of the box [lo, hi], wound counter-clockwise seen from outside.
// Corner c has x = hi.x when bit 0 is set, y = hi.y for bit 1, z = hi.z for bit 2.
void append_box(Mesh& m, const Vec3f& lo, const Vec3f& hi) {
  const int base = int(m.vertices.size());
  for (int c = 0; c < 8; ++c) m.vertices.emplace_back((c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z);
  static const int faces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5},   // -x, +x
                                  {0, 1, 5, 4}, {2, 6, 7, 3},   // -y, +y
                                  {0, 2, 3, 1}, {4, 5, 7, 6}};  // -z, +z
  for (const auto& f : faces) add_quad(m, base + f[0], base + f[1], base + f[2], base + f[3]);
}

// Angular step (rad) of a polygon inscribed in a circle of radius r whose triangles stay
// within `tol` of the surface. A flat triangle with vertices on a sphere deviates from it by
// at most r - sqrt(r^2 - R^2), R its circumradius; for the near-rectangular cells of a
// latitude-longitude grid with steps <= theta, R <= sqrt(2) r sin(theta / 2), so the
// deviation is <= r theta^2 / 4 (to leading order) < r (1 - cos theta), the bound used here.
// On a cylinder the flat strip between two generators deviates by r (1 - cos(theta / 2)).
double angular_step(double r, double tol) {
  if (!(r > 0.0)) return kPi / 4;
  const double c = 1.0 - tol / r;
  return c <= -1.0 ? kPi : std::acos(std::max(-1.0, c));
}

// A sphere (a == b) or capsule (segment a-b, radius r) as a latitude-longitude mesh:
// hemispheres of `rings` latitude steps each around a and b, joined (capsule) by the
// cylinder between their equators; `segments` longitude steps. Counter-clockwise from
// outside (checked by tests/render/scene: positive signed volume, normals away from the centroid).
void append_round(Mesh& m, const Vec3f& a, const Vec3f& b, float r, float tol) {
  const Vec3f ab = b - a;
  const bool capsule = length(ab) > 0.0f;
  const Vec3f w = capsule ? normalize(ab) : Vec3f(0, 1, 0);
  // u perpendicular to w, v = w x u, so (u, v, w) is right-handed.
  const Vec3f helper = std::fabs(w.x) < 0.9f ? Vec3f(1, 0, 0) : Vec3f(0, 1, 0);
  const Vec3f u = normalize(cross(helper, w));
  const Vec3f v = cross(w, u);

  const double step = angular_step(r, tol);
  const int segments = std::clamp(int(std::ceil(2.0 * kPi / step)), kMinSegments, kMaxSegments);
  const int rings = std::clamp(int(std::ceil(0.5 * kPi / step)), 2, kMaxSegments / 4);

  // Latitude rings from the bottom (-w at a) to the top (+w at b), poles excluded. The
  // equator appears once for a sphere and twice (at a and at b) for a capsule.
  struct Ring { Vec3f centre; float h, rho; };
  std::vector<Ring> profile;
  for (int k = 1; k < 2 * rings; ++k) {
    const double theta = -0.5 * kPi + kPi * double(k) / double(2 * rings);
    const float h = float(double(r) * std::sin(theta)), rho = float(double(r) * std::cos(theta));
    if (k < rings) profile.push_back({a, h, rho});
    else if (k > rings) profile.push_back({b, h, rho});
    else {
      profile.push_back({a, 0.0f, r});
      if (capsule) profile.push_back({b, 0.0f, r});
    }
  }
  const int base = int(m.vertices.size());
  m.vertices.push_back(a - w * r);  // bottom pole
  for (const Ring& ring : profile)
    for (int j = 0; j < segments; ++j) {
      const double phi = 2.0 * kPi * double(j) / double(segments);
      const Vec3f radial = u * float(std::cos(phi)) + v * float(std::sin(phi));
      m.vertices.push_back(ring.centre + w * ring.h + radial * ring.rho);
    }
  m.vertices.push_back(b + w * r);  // top pole
  const int top = int(m.vertices.size()) - 1;
  const int nrings = int(profile.size());
  auto at = [&](int ring, int j) { return base + 1 + ring * segments + (j % segments); };
  for (int j = 0; j < segments; ++j) {
    m.triangles.emplace_back(base, at(0, j + 1), at(0, j));
    for (int q = 0; q + 1 < nrings; ++q) add_quad(m, at(q, j), at(q, j + 1), at(q + 1, j + 1), at(q + 1, j));
    m.triangles.emplace_back(top, at(nrings - 1, j), at(nrings - 1, j + 1));
  }
}

Mesh shape_mesh(const Shape& s, float tol) {
  Mesh m;
  switch (s.kind) {
    case Shape::Kind::Box: append_box(m, s.a, s.b); break;
    case Shape::Kind::Sphere: append_round(m, s.a, s.a, s.radius, tol); break;
    case Shape::Kind::Capsule: append_round(m, s.a, s.b, s.radius, tol); break;
  }
  return m;
}

// The floor: a square of two triangles at y = floor_y, facing +y, centred under the domain.
Mesh floor_mesh(const Scene& scene) {
  const StillFrameSettings& st = scene.still;
  const DomainDesc& d = scene.domain;
  const Vec3f e = d.max - d.min;
  const float half = 0.5f * kFloorExtentFactor * std::max({e.x, e.y, e.z});
  const float cx = 0.5f * (d.min.x + d.max.x), cz = 0.5f * (d.min.z + d.max.z);
  Mesh m;
  m.name = "floor";
  const float y = st.floor_y;
  m.vertices = {{cx - half, y, cz - half}, {cx - half, y, cz + half}, {cx + half, y, cz + half}, {cx + half, y, cz - half}};
  add_quad(m, 0, 1, 2, 3);  // (0,0,2h) x (2h,0,2h) = +y
  m.material = MeshMaterial::Diffuse;
  m.albedo = st.floor_albedo;
  m.checker = st.floor_checker;
  m.checker_size = st.floor_checker_size;
  return m;
}

// Appends the bubbles of one [[bubble_cloud]]: per bubble x, y, z then r, from `rng`.
void append_cloud(RenderFrame& f, const StillBubbleCloud& c, Pcg32& rng, float scale) {
  for (int64_t n = 0; n < c.count; ++n) {
    const float x = rng.uniform(c.min.x, c.max.x);
    const float y = rng.uniform(c.min.y, c.max.y);
    const float z = rng.uniform(c.min.z, c.max.z);
    const float r = rng.uniform(c.radius_min, c.radius_max);
    f.add_bubble(Vec3f(x, y, z), r * scale);
  }
}

}  // namespace

std::vector<Mesh> scene_meshes(const Scene& scene) {
  std::vector<Mesh> meshes;
  if (scene.still.obstacles) {
    const float tol = kChordErrorCells * scene.domain.dx;
    for (size_t n = 0; n < scene.obstacles.size(); ++n) {
      Mesh m = shape_mesh(scene.obstacles[n], tol);
      m.name = "obstacle " + std::to_string(n);
      meshes.push_back(std::move(m));
    }
  }
  if (scene.still.floor) meshes.push_back(floor_mesh(scene));
  return meshes;
}

RenderFrame still_frame(const Scene& scene) {
  RenderFrame f;
  f.frame = 1;
  f.time = 0.0;
  f.water.grid = scene.domain.grid();
  if (!scene.water.empty()) {
    const GridDesc g = f.water.grid;
    f.water.phi.resize(g.res);
    parallel_for_3d(g.res, [&](int i, int j, int k) {
      f.water.phi(i, j, k) = initial_water_sdf(scene.water, scene.air, g.cell_center(i, j, k));
    });
  }
  const float scale = scene.render.bubble_radius_scale;
  int64_t total = int64_t(scene.still.bubbles.size());
  for (const StillBubbleCloud& c : scene.still.clouds) total += c.count;
  f.bubbles.reserve(size_t(total) * 4);
  for (const StillBubble& b : scene.still.bubbles) f.add_bubble(b.center, b.radius * scale);
  // Cloud n draws from PCG32 stream n of the scene seed (docs/scenes.md [[bubble_cloud]]).
  for (size_t n = 0; n < scene.still.clouds.size(); ++n) {
    Pcg32 rng(scene.seed, uint64_t(n));
    append_cloud(f, scene.still.clouds[n], rng, scale);
  }
  f.meshes = scene_meshes(scene);
  return f;
}

RenderFrame frame_from_state(const Scene& scene, const GridDesc& grid, const Array3f& phi,
                             const BubbleParticles* bubbles, int frame, double time) {
  RenderFrame f;
  f.frame = frame;
  f.time = time;
  f.water.grid = grid;
  f.water.phi = phi;
  if (bubbles) {
    const size_t n = bubbles->size();
    const float scale = scene.render.bubble_radius_scale;
    f.bubbles.resize(4 * n);
    float* out = f.bubbles.data();
    parallel_for(int64_t(n), [&](int64_t i) {
      const size_t s = size_t(i);
      out[4 * s + 0] = bubbles->x[s];
      out[4 * s + 1] = bubbles->y[s];
      out[4 * s + 2] = bubbles->z[s];
      out[4 * s + 3] = bubbles->radius[s] * scale;
    });
  }
  f.meshes = scene_meshes(scene);
  return f;
}

RenderFrame frame_from_cache(SurfaceFrame cached, const Scene* scene) {
  RenderFrame f;
  f.frame = cached.meta.frame;
  f.time = cached.meta.time;
  f.water.grid = cached.grid;
  f.water.phi = std::move(cached.phi);
  // The cached bubbles as frame_from_state packs simulation bubbles: x, y, z, radius
  // (m), radii scaled by the scene's bubble_radius_scale when the scene is known.
  const float scale = scene ? scene->render.bubble_radius_scale : 1.0f;
  f.bubbles.reserve(4 * cached.bubbles.size());
  for (const CachedBubble& b : cached.bubbles) f.add_bubble(b.position, b.radius * scale);
  if (scene) f.meshes = scene_meshes(*scene);
  return f;
}

}  // namespace bubbles::render
