#include "render/validation/render_cases.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "render/analytic/analytic_csg.h"
#include "render/camera.h"
#include "render/geometry/embree_csg_scene.h"
#include "render/scene/render_frame.h"
#include "sim/core/parallel.h"
#include "sim/core/rng.h"
#include "sim/core/timer.h"

namespace bubbles::render {

namespace {

constexpr float kSphereRadius = 0.35f;  // m, water sphere of the case, centred in [0,1]^3

/// The case's water: one sphere in the unit domain box.
AnalyticWater csg_water() {
  AnalyticWater w;
  w.sphere_centers = {Vec3f(0.5f, 0.5f, 0.5f)};
  w.sphere_radii = {kSphereRadius};
  return w;
}

/// Bubbles: a surface-crossing one, an overlapping surface-crossing pair (one merged
/// opening), an overlapping triple and isolated ones inside (seen by the straight-through
/// crossings), one entirely in air in front of the sphere (must be invisible), and a
/// seeded shell of small bubbles around the surface (crossing, just inside, just outside).
std::vector<float> csg_bubbles() {
  RenderFrame f;
  const Vec3f c(0.5f, 0.5f, 0.5f);
  const float R = kSphereRadius;
  f.add_bubble(c + normalize(Vec3f(0.1f, 0.3f, 1.0f)) * R, 0.06f);
  f.add_bubble(c + normalize(Vec3f(-0.4f, 0.1f, 1.0f)) * (0.98f * R), 0.05f);
  f.add_bubble(c + normalize(Vec3f(-0.3f, 0.16f, 1.0f)) * R, 0.045f);
  f.add_bubble(c + Vec3f(0.10f, -0.10f, 0.10f), 0.05f);
  f.add_bubble(c + Vec3f(0.14f, -0.08f, 0.12f), 0.04f);
  f.add_bubble(c + Vec3f(0.12f, -0.13f, 0.15f), 0.045f);
  f.add_bubble(c + Vec3f(-0.10f, 0.12f, 0.0f), 0.03f);
  f.add_bubble(c + Vec3f(0.15f, 0.0f, -0.10f), 0.04f);
  f.add_bubble(c + Vec3f(0.0f, -0.05f, R + 0.09f), 0.05f);  // in air, in front: invisible
  Pcg32 rng(2008);
  for (int i = 0; i < 300; ++i) {
    Vec3f d;
    do {
      d = Vec3f(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    } while (dot(d, d) > 1.0f || dot(d, d) < 1e-3f);
    f.add_bubble(c + normalize(d) * (R + rng.uniform(-0.03f, 0.03f)), rng.uniform(0.004f, 0.025f));
  }
  return f.bubbles;
}

/// 99.9th percentile (nearest rank) of v (modified).
double percentile(std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  const std::size_t k = std::min(v.size() - 1, std::size_t(std::ceil(q * double(v.size()))) - 1);
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
  return v[k];
}

double rel_error(double t, double ref) {
  return std::fabs(t - ref) / std::max(ref, 1e-12);
}

}  // namespace

nlohmann::json run_render_csg(const ValidateOptions& o) {
  Stopwatch total;
  const int res = o.get_int("res", 128, 8, 1024);
  const std::string interp = o.get_choice("interp", "tricubic", {"tricubic", "trilinear"});
  CsgSceneOptions opts;
  opts.interpolation = interp == "trilinear" ? SurfaceInterpolation::Trilinear : SurfaceInterpolation::Tricubic;
  CameraSettings cam;  // render_settings defaults, raised and turned to see the openings
  cam.width = o.get_int("width", 640, 8, 8192);
  cam.height = o.get_int("height", 360, 8, 8192);
  cam.eye = Vec3f(0.62f, 0.78f, 1.85f);
  cam.target = Vec3f(0.5f, 0.5f, 0.5f);

  // Level set: the sphere's sdf at the cell centres of res^3 cells over [0, 1]^3.
  const AnalyticWater water = csg_water();
  RenderFrame frame;
  frame.water = sample_water_level_set(water, GridDesc{Vec3i(res, res, res), 1.0f / float(res), Vec3f(0.0f)});
  frame.bubbles = csg_bubbles();

  Stopwatch scene_watch;
  const EmbreeCsgScene scene(frame, opts);
  const double scene_seconds = scene_watch.seconds();
  const AnalyticCsg oracle(water, frame.bubbles);

  const int W = cam.width, H = cam.height;
  const std::size_t npix = std::size_t(W) * H;
  // Cost: primary rays alone (closest hit through every pixel centre, all threads).
  Stopwatch primary;
  std::vector<int64_t> row_hits(static_cast<std::size_t>(H), 0);
  parallel_for(int64_t(H), [&](int64_t y) {
    for (int x = 0; x < W; ++x)
      row_hits[std::size_t(y)] += scene.intersect(camera_ray(cam, float(x) + 0.5f, float(y) + 0.5f)).kind != HitKind::None;
  });
  const double primary_seconds = primary.seconds();

  // Primary rays through every pixel centre; first hit and every straight-through crossing.
  std::vector<uint8_t> kind_e(npix), kind_a(npix);
  std::vector<double> depth_err(npix, 0.0);
  std::vector<uint8_t> frontal(npix, 1);  // analytic first hit at |cos| >= 0.2 (or none)
  std::vector<int> cross_total(npix, 0), cross_bad(npix, 0);
  std::vector<std::vector<double>> cross_err(static_cast<std::size_t>(H));
  parallel_for(int64_t(H), [&](int64_t y) {
    for (int x = 0; x < W; ++x) {
      const std::size_t p = std::size_t(y) * W + x;
      Ray r = camera_ray(cam, float(x) + 0.5f, float(y) + 0.5f);
      const Hit e = scene.intersect(r);
      const AnalyticHit a = oracle.first_hit(r);
      kind_e[p] = uint8_t(e.kind);
      kind_a[p] = uint8_t(a.kind);
      if (a.kind != HitKind::None) frontal[p] = std::fabs(dot(a.n, r.d)) >= 0.2f;
      if (e.kind != HitKind::None && a.kind != HitKind::None) depth_err[p] = rel_error(e.t, a.t);
      else if (e.kind != a.kind) depth_err[p] = std::numeric_limits<double>::infinity();
      // Straight-through crossings (no refraction): sees the bubbles inside the water.
      const std::vector<AnalyticHit> all = oracle.all_hits(r);
      std::size_t k = 0;
      for (; k < 64; ++k) {
        const Hit h = scene.intersect(r);
        if (h.kind == HitKind::None) break;
        if (k < all.size() && all[k].kind == h.kind) cross_err[std::size_t(y)].push_back(rel_error(h.t, all[k].t));
        else ++cross_bad[p];
        r.tnear = h.t + 1e-6f * std::max(1.0f, h.t);
      }
      cross_total[p] = int(std::max(k, all.size()));
      if (all.size() > k) cross_bad[p] += int(all.size() - k);
    }
  });

  // Mask mismatches, and those off the silhouettes (pixels whose 3x3 neighbourhood in the
  // analytic mask holds one kind only).
  int64_t mismatch = 0, off_silhouette = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const std::size_t p = std::size_t(y) * W + x;
      if (kind_e[p] == kind_a[p]) continue;
      ++mismatch;
      bool edge = false;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int xx = clampv(x + dx, 0, W - 1), yy = clampv(y + dy, 0, H - 1);
          edge |= kind_a[std::size_t(yy) * W + xx] != kind_a[p];
        }
      off_silhouette += edge ? 0 : 1;
    }
  int64_t hits_water = 0, hits_bubble = 0, ncross = 0, nbad = 0;
  for (std::size_t p = 0; p < npix; ++p) {
    hits_water += kind_a[p] == uint8_t(HitKind::WaterSurface);
    hits_bubble += kind_a[p] == uint8_t(HitKind::BubbleWall);
    ncross += cross_total[p];
    nbad += cross_bad[p];
  }
  std::vector<double> cerr;
  for (auto& v : cross_err) cerr.insert(cerr.end(), v.begin(), v.end());
  std::vector<double> derr = depth_err, derr_frontal, derr_hit;
  for (std::size_t p = 0; p < npix; ++p) {
    if (frontal[p]) derr_frontal.push_back(depth_err[p]);
    if (kind_a[p] != 0) derr_hit.push_back(depth_err[p]);
  }
  const double dmax = *std::max_element(depth_err.begin(), depth_err.end());
  const double p999 = percentile(derr, 0.999);

  nlohmann::json j;
  j["case"] = "render-csg";
  j["res"] = res;
  j["interp"] = interp;
  j["width"] = W;
  j["height"] = H;
  j["pixels"] = int64_t(npix);
  j["depth_rel_error_p999"] = p999;
  j["depth_rel_error_p999_frontal"] = percentile(derr_frontal, 0.999);
  j["depth_rel_error_p50_hit"] = percentile(derr_hit, 0.5);
  j["depth_rel_error_p99_hit"] = percentile(derr_hit, 0.99);
  j["depth_rel_error_max"] = std::isfinite(dmax) ? nlohmann::json(dmax) : nlohmann::json("inf");
  j["mask_mismatch_fraction"] = double(mismatch) / double(npix);
  j["mask_mismatch_off_silhouette"] = double(off_silhouette) / double(npix);
  j["mask_mismatch_pixels"] = mismatch;
  j["pixels_water_surface"] = hits_water;
  j["pixels_bubble_wall"] = hits_bubble;
  j["crossings"] = ncross;
  j["crossing_mismatch_fraction"] = ncross ? double(nbad) / double(ncross) : 0.0;
  j["crossing_rel_error_p999"] = percentile(cerr, 0.999);
  j["bubbles"] = scene.stats().bubbles;
  j["bricks"] = scene.stats().bricks;
  j["build_seconds"] = scene.stats().build_seconds;
  j["scene_seconds"] = scene_seconds;  // whole EmbreeCsgScene construction (bricks, masks, BVH)
  j["target_depth_rel_error_p999"] = 1e-4;
  j["target_mask_mismatch_fraction"] = 1e-3;
  j["pass"] = p999 <= 1e-4 && double(mismatch) / double(npix) <= 1e-3 && off_silhouette == 0;
  j["primary_seconds"] = primary_seconds;
  j["primary_rays_per_second"] = primary_seconds > 0.0 ? double(npix) / primary_seconds : 0.0;
  j["seconds"] = total.seconds();
  return j;
}

const std::vector<ValidationCase>& render_validation_cases() {
  static const std::vector<ValidationCase> cases = {
      {"render-csg",
       "Water sphere minus overlapping, surface-crossing and isolated bubbles on Embree: depth and mask per pixel "
       "against the exact interval CSG (interp=tricubic|trilinear level set)",
       {"res", "width", "height", "interp"}, &run_render_csg},
  };
  return cases;
}

}  // namespace bubbles::render
