#pragma once
/// Test scene geometry without Embree: the exact AnalyticCsg (water spheres / pool minus
/// bubble spheres) plus the frame's triangle meshes intersected by brute force
/// (Moller-Trumbore in double). Answers SceneGeometry's queries exactly, so integrator
/// tests measure light transport alone and filter tests have an oracle scene.
#include <cmath>
#include <utility>
#include <vector>

#include "render/analytic/analytic_csg.h"
#include "render/geometry/scene_geometry.h"
#include "render/scene/render_frame.h"

namespace bubbles::render::testing {

class AnalyticGeometry : public SceneGeometry {
 public:
  /// Water `water` minus the spheres `bubbles` (packed x, y, z, r), plus `meshes`.
  AnalyticGeometry(AnalyticWater water, const std::vector<float>& bubbles, std::vector<Mesh> meshes = {})
      : csg_(std::move(water), bubbles), meshes_(std::move(meshes)) {}
  /// Water `water` minus the frame's bubbles, plus the frame's meshes.
  AnalyticGeometry(AnalyticWater water, const RenderFrame& frame)
      : AnalyticGeometry(std::move(water), frame.bubbles, frame.meshes) {}

  const AnalyticCsg& csg() const { return csg_; }

  Hit intersect(const Ray& r) const override {
    Hit best;
    const AnalyticHit a = csg_.first_hit(r);
    if (a.kind != HitKind::None) {
      best.kind = a.kind;
      best.t = float(a.t);
      best.n = a.n;
      best.bubble = a.bubble >= 0 ? uint32_t(a.bubble) : 0u;
    }
    double tmax = a.kind != HitKind::None ? a.t : double(r.tfar);
    for (uint32_t m = 0; m < meshes_.size(); ++m) {
      const Mesh& mesh = meshes_[m];
      for (uint32_t k = 0; k < mesh.triangles.size(); ++k) {
        double t, u, v;
        if (triangle(r, mesh, k, tmax, &t, &u, &v)) {
          tmax = t;
          best.kind = HitKind::Mesh;
          best.t = float(t);
          best.mesh = m;
          best.primitive = k;
          best.u = float(u);
          best.v = float(v);
          const Vec3i tri = mesh.triangles[k];
          best.n = normalize(cross(mesh.vertices[size_t(tri.y)] - mesh.vertices[size_t(tri.x)],
                                   mesh.vertices[size_t(tri.z)] - mesh.vertices[size_t(tri.x)]));
        }
      }
    }
    return best;
  }

  bool occluded(const Ray& r) const override { return intersect(r).kind != HitKind::None; }

  bool inside_water(const Vec3f& p) const override { return csg_.inside(p); }

 private:
  /// Moller-Trumbore in double: hit with t in (r.tnear, tmax).
  static bool triangle(const Ray& r, const Mesh& mesh, uint32_t k, double tmax, double* t, double* u, double* v) {
    const Vec3i tri = mesh.triangles[k];
    const Vec3f p0 = mesh.vertices[size_t(tri.x)], p1 = mesh.vertices[size_t(tri.y)], p2 = mesh.vertices[size_t(tri.z)];
    const double e1[3] = {double(p1.x) - p0.x, double(p1.y) - p0.y, double(p1.z) - p0.z};
    const double e2[3] = {double(p2.x) - p0.x, double(p2.y) - p0.y, double(p2.z) - p0.z};
    const double d[3] = {r.d.x, r.d.y, r.d.z};
    const double s[3] = {double(r.o.x) - p0.x, double(r.o.y) - p0.y, double(r.o.z) - p0.z};
    auto crs = [](const double* a, const double* b, double* c) {
      c[0] = a[1] * b[2] - a[2] * b[1];
      c[1] = a[2] * b[0] - a[0] * b[2];
      c[2] = a[0] * b[1] - a[1] * b[0];
    };
    auto dt = [](const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
    double pv[3], qv[3];
    crs(d, e2, pv);
    const double det = dt(e1, pv);
    if (det == 0.0) return false;
    const double inv = 1.0 / det;
    *u = dt(s, pv) * inv;
    if (*u < 0.0 || *u > 1.0) return false;
    crs(s, e1, qv);
    *v = dt(d, qv) * inv;
    if (*v < 0.0 || *u + *v > 1.0) return false;
    *t = dt(e2, qv) * inv;
    return *t > double(r.tnear) && *t < tmax;
  }

  AnalyticCsg csg_;
  std::vector<Mesh> meshes_;
};

}  // namespace bubbles::render::testing
