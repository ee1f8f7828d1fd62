#include "render/integrator/path_tracer.h"

#include <algorithm>
#include <atomic>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "render/integrator/dielectric.h"
#include "sim/core/error.h"
#include "sim/core/rng.h"
#include "sim/core/timer.h"

namespace bubbles::render {
namespace {

constexpr float kPi = 3.14159265358979f;

float max3(const Vec3f& v) { return std::max(v.x, std::max(v.y, v.z)); }

/// Offset along the normal for spawning rays off a surface at p (m): relative to the
/// point's magnitude so float hit points (Embree) clear their own surface.
float spawn_eps(const Vec3f& p) {
  return 2e-5f * std::max(1.0f, std::max(std::abs(p.x), std::max(std::abs(p.y), std::abs(p.z))));
}

/// Beer-Lambert transmittance exp(-sigma t) per channel (t may be +inf; sigma 0 -> 1).
Vec3f beer(const Vec3f& sigma, float t) {
  Vec3f T;
  for (int c = 0; c < 3; ++c) T[c] = sigma[c] > 0.0f ? std::exp(-sigma[c] * t) : 1.0f;
  return T;
}

/// Cosine-weighted direction about unit n (Malley's method); pdf cos / pi.
Vec3f sample_cosine(const Vec3f& n, float u1, float u2) {
  const float r = std::sqrt(u1), phi = 2.0f * kPi * u2;
  const float x = r * std::cos(phi), y = r * std::sin(phi), z = std::sqrt(std::max(0.0f, 1.0f - u1));
  const float s = std::copysign(1.0f, n.z);
  const float a = -1.0f / (s + n.z);
  const float b = n.x * n.y * a;
  const Vec3f t(1.0f + s * n.x * n.x * a, s * b, -s * n.x);
  const Vec3f bt(b, s + n.y * n.y * a, -n.y);
  return normalize(t * x + bt * y + n * z);
}

/// Uniform direction in the cone of half-angle acos(cos_max) about unit axis a; pdf
/// 1 / (2 pi (1 - cos_max)).
Vec3f sample_cone(const Vec3f& a, float cos_max, float u1, float u2) {
  const float c = 1.0f - u1 * (1.0f - cos_max), sn = std::sqrt(std::max(0.0f, 1.0f - c * c));
  const float phi = 2.0f * kPi * u2;
  const Vec3f t = normalize(std::abs(a.x) > 0.9f ? cross(a, Vec3f(0, 1, 0)) : cross(a, Vec3f(1, 0, 0)));
  const Vec3f b = cross(a, t);
  return normalize(t * (sn * std::cos(phi)) + b * (sn * std::sin(phi)) + a * c);
}

/// The area light as the integrator sees it.
struct AreaLight {
  bool on = false;
  Vec3f corner, eu, ev, n, radiance;
  float area = 0.0f;
  explicit AreaLight(const AreaLightSettings& s) {
    on = s.enabled;
    corner = s.corner;
    eu = s.edge_u;
    ev = s.edge_v;
    const Vec3f c = cross(eu, ev);
    area = length(c);
    n = area > 0 ? c / area : Vec3f{};
    radiance = s.radiance;
    on = on && area > 0.0f;
  }
  /// Ray / parallelogram: t in (tnear, tmax) or -1. *front: the ray arrives on the emitting side.
  float intersect(const Ray& r, float tmax, bool* front) const {
    if (!on) return -1.0f;
    const float dn = dot(r.d, n);
    if (dn == 0.0f) return -1.0f;
    const float t = dot(corner - r.o, n) / dn;
    if (!(t > r.tnear && t < tmax)) return -1.0f;
    const Vec3f q = r.o + r.d * t - corner;
    // Coordinates along the (possibly non-orthogonal) edges.
    const float uu = dot(eu, eu), uv = dot(eu, ev), vv = dot(ev, ev);
    const float qu = dot(q, eu), qv = dot(q, ev);
    const float det = uu * vv - uv * uv;
    const float s = (qu * vv - qv * uv) / det, tt = (qv * uu - qu * uv) / det;
    if (s < 0.0f || s > 1.0f || tt < 0.0f || tt > 1.0f) return -1.0f;
    *front = dn < 0.0f;
    return t;
  }
};

/// Albedo of a diffuse mesh at p with (geometric) normal n: the 2-tone checker uses the
/// two world axes least aligned with n, so a floor at y = const checks in x and z.
Vec3f mesh_albedo(const Mesh& m, const Vec3f& p, const Vec3f& n) {
  if (!m.checker) return m.albedo;
  const Vec3f a(std::abs(n.x), std::abs(n.y), std::abs(n.z));
  const int drop = (a.x >= a.y && a.x >= a.z) ? 0 : (a.y >= a.z ? 1 : 2);
  const float s = std::max(m.checker_size, 1e-6f);
  int parity = 0;
  for (int k = 0; k < 3; ++k)
    if (k != drop) parity += int(std::floor(p[k] / s));
  return (parity & 1) ? m.albedo * 0.35f : m.albedo;
}

/// Per-pixel random stream: Pcg32 seeded by the scene seed, stream = pixel index, so a
/// pixel's samples do not depend on which thread renders it or in what order.
Pcg32 pixel_rng(uint64_t seed, uint64_t pixel) {
  return Pcg32(seed * 0x9E3779B97F4A7C15ULL + 0x632BE59BD9B4E019ULL, pixel);
}

/// One camera path's radiance (the integrator's inner loop).
class PathTracer {
 public:
  PathTracer(const SceneGeometry& g, const RenderFrame& f, const RenderSettings& s, const Environment& env)
      : g_(g), frame_(f), s_(s), env_(env), light_(s.area_light),
        sigma_(s.water.absorption * s.water.absorption_scale) {
    eye_in_water_ = g.inside_water(s.camera.eye);
    has_sun_ = env.sun_disk(&sun_);
    if (has_sun_) sun_pdf_ = 1.0f / (2.0f * kPi * (1.0f - sun_.cos_max));
  }

  Vec3f trace(Ray ray, Pcg32& rng, int64_t* rays) const {
    Vec3f L(0.0f), beta(1.0f);
    float eta_scale = 1.0f;  // product of (n_t / n_i)^2 over transmissions, undoes the
                             // radiance scaling in the roulette (pbrt-v4's etaScale)
    bool in_water = eye_in_water_;
    bool prev_diffuse = false;  // last vertex was diffuse (BSDF sample eligible for MIS)
    float prev_pdf = 0.0f;      // solid-angle pdf of that BSDF sample
    for (int depth = 0; depth < s_.max_depth; ++depth) {
      const Hit h = g_.intersect(ray);
      ++*rays;
      // The area light (not part of the geometry): emission if hit first from the front.
      bool front = false;
      const float tl = light_.intersect(ray, h.kind == HitKind::None ? ray.tfar : h.t, &front);
      if (tl > 0.0f) {
        if (in_water) beta = beta * beer(sigma_, tl);
        if (front) {
          float w = 1.0f;
          if (prev_diffuse) {
            // Power heuristic against next-event estimation (Veach 1997 eq. 9.13).
            const float cos_l = std::abs(dot(ray.d, light_.n));
            const float pdf_light = tl * tl / (cos_l * light_.area);
            w = prev_pdf * prev_pdf / (prev_pdf * prev_pdf + pdf_light * pdf_light);
          }
          L += beta * light_.radiance * w;
        }
        break;  // the panel is opaque; its back is black
      }
      if (h.kind == HitKind::None) {
        if (in_water) beta = beta * beer(sigma_, std::numeric_limits<float>::infinity());
        Vec3f Le = env_.radiance(ray.d);
        if (prev_diffuse && has_sun_ && dot(ray.d, sun_.direction) >= sun_.cos_max) {
          // The sun's share of a BSDF sample is MIS-weighted against its next-event
          // estimate (power heuristic); the sky gradient keeps weight 1.
          const float w = prev_pdf * prev_pdf / (prev_pdf * prev_pdf + sun_pdf_ * sun_pdf_);
          Le = Le - sun_.radiance + sun_.radiance * w;
        }
        L += beta * Le;
        break;
      }
      // Beer-Lambert on the segment just travelled.
      if (in_water) beta = beta * beer(sigma_, h.t);
      const Vec3f p = ray.o + ray.d * h.t;
      const float eps = spawn_eps(p);
      if (h.kind == HitKind::WaterSurface || h.kind == HitKind::BubbleWall) {
        const bool bubble = h.kind == HitKind::BubbleWall;
        const float ior = bubble ? s_.water.bubble_ior : s_.water.ior;
        const float alpha = bubble ? s_.water.bubble_roughness : s_.water.roughness;
        const float u0 = rng.uniform(), u1 = rng.uniform(), u2 = rng.uniform();
        const InterfaceSample is = sample_water_interface(ray.d, h.n, ior, alpha, u0, u1, u2);
        if (!is.valid) break;
        const bool entering = dot(ray.d, h.n) < 0.0f;
        // Medium after the event: the far side if transmitted, else the incident side.
        in_water = is.transmitted ? entering : !entering;
        beta = beta * is.weight;
        if (is.transmitted) eta_scale *= entering ? ior * ior : 1.0f / (ior * ior);
        // Offset to the side the new direction lies on (n points out of the water).
        const float side = dot(is.d, h.n) > 0.0f ? 1.0f : -1.0f;
        ray = Ray{p + h.n * (side * eps), is.d, 0.0f, std::numeric_limits<float>::infinity()};
        prev_diffuse = false;
      } else {
        const Mesh& mesh = frame_.meshes[h.mesh];
        const Vec3f nf = dot(h.n, ray.d) < 0.0f ? h.n : -h.n;  // facing the incoming ray
        if (mesh.material == MeshMaterial::Glass) {
          // Thin wall: two parallel interfaces, incoherent multiple reflection between
          // them: R_slab = 2R / (1 + R); transmission keeps the direction.
          const float eta = in_water ? mesh.ior / s_.water.ior : mesh.ior;
          const float R = fresnel_dielectric(std::abs(dot(ray.d, h.n)), eta);
          const float Rs = R >= 1.0f ? 1.0f : 2.0f * R / (1.0f + R);
          Vec3f d = ray.d, o = p - nf * eps;
          if (rng.uniform() < Rs) {
            d = normalize(ray.d - nf * (2.0f * dot(ray.d, nf)));
            o = p + nf * eps;
          }
          ray = Ray{o, d, 0.0f, std::numeric_limits<float>::infinity()};
          prev_diffuse = false;
        } else {
          const Vec3f albedo = mesh_albedo(mesh, p, h.n);
          const Vec3f po = p + nf * eps;
          // Next-event estimation of the area light (MIS with the BSDF sample).
          if (light_.on) {
            const float su = rng.uniform(), sv = rng.uniform();
            const Vec3f q = light_.corner + light_.eu * su + light_.ev * sv;
            Vec3f wi = q - po;
            const float dist = length(wi);
            wi = wi / dist;
            const float cos_s = dot(wi, nf), cos_l = -dot(wi, light_.n);
            if (cos_s > 0.0f && cos_l > 0.0f) {
              Ray sh{po, wi, 0.0f, dist * (1.0f - 1e-4f)};
              ++*rays;
              if (!g_.occluded(sh)) {
                const float pdf_light = dist * dist / (cos_l * light_.area);
                const float pdf_bsdf = cos_s / kPi;
                const float w = pdf_light * pdf_light / (pdf_light * pdf_light + pdf_bsdf * pdf_bsdf);
                Vec3f c = beta * albedo * light_.radiance * (cos_s / (kPi * pdf_light) * w);
                if (in_water) c = c * beer(sigma_, dist);
                L += c;
              }
            }
          }
          // Next-event estimation of the sun disk (MIS with the BSDF sample). The shadow
          // ray is blocked by water like any other: sunlight refracted onto a surface
          // under water (a caustic) reaches it only through BSDF-sampled paths.
          if (has_sun_) {
            const Vec3f wi = sample_cone(sun_.direction, sun_.cos_max, rng.uniform(), rng.uniform());
            const float cos_s = dot(wi, nf);
            if (cos_s > 0.0f) {
              Ray sh{po, wi, 0.0f, std::numeric_limits<float>::infinity()};
              ++*rays;
              if (!light_blocks(sh) && !g_.occluded(sh)) {
                const float pdf_bsdf = cos_s / kPi;
                const float w = sun_pdf_ * sun_pdf_ / (sun_pdf_ * sun_pdf_ + pdf_bsdf * pdf_bsdf);
                Vec3f c = beta * albedo * sun_.radiance * (cos_s / (kPi * sun_pdf_) * w);
                if (in_water) c = c * beer(sigma_, std::numeric_limits<float>::infinity());
                L += c;
              }
            }
          }
          // BSDF sample: cosine-weighted, weight = albedo.
          const float u1 = rng.uniform(), u2 = rng.uniform();
          const Vec3f wo = sample_cosine(nf, u1, u2);
          beta = beta * albedo;
          prev_diffuse = true;
          prev_pdf = dot(wo, nf) / kPi;
          ray = Ray{po, wo, 0.0f, std::numeric_limits<float>::infinity()};
        }
      }
      // Russian roulette on the throughput after rr_depth vertices.
      if (depth + 1 >= s_.rr_depth) {
        const float q = std::min(1.0f, max3(beta) * eta_scale);
        if (!(q > 0.0f) || rng.uniform() >= q) break;
        beta = beta / q;
      }
    }
    return L;
  }

 private:
  const SceneGeometry& g_;
  const RenderFrame& frame_;
  const RenderSettings& s_;
  const Environment& env_;
  AreaLight light_;
  Vec3f sigma_;
  bool eye_in_water_ = false;
  bool has_sun_ = false;
  Environment::SunDisk sun_;
  float sun_pdf_ = 0.0f;  // solid-angle pdf of a uniform sample of the sun's cone

  // The opaque area-light panel also shadows the sun.
  bool light_blocks(const Ray& r) const {
    bool front = false;
    return light_.intersect(r, r.tfar, &front) > 0.0f;
  }
};

/// AOVs of one pixel from its centre ray.
void primary_aovs(const SceneGeometry& g, const CameraSettings& cam, int x, int y, Image* img) {
  const Hit h = g.intersect(camera_ray(cam, float(x) + 0.5f, float(y) + 0.5f));
  const size_t i = img->index(x, y);
  img->mask[i] = uint8_t(h.kind);
  img->depth[i] = h.kind == HitKind::None ? std::numeric_limits<float>::infinity() : h.t;
  img->normal[i] = h.kind == HitKind::None ? Vec3f{} : h.n;
}

/// Runs f(x0, y0, x1, y1) over tiles of `tile` pixels in parallel (grain 1: every tile
/// is a task; sim/core's parallel_for would keep < 1024 tiles on one thread).
template <class F>
void for_each_tile(int width, int height, int tile, F&& f) {
  tile = std::max(1, tile);
  const int tx = (width + tile - 1) / tile, ty = (height + tile - 1) / tile;
  tbb::parallel_for(tbb::blocked_range<int>(0, tx * ty, 1), [&](const tbb::blocked_range<int>& r) {
    for (int t = r.begin(); t != r.end(); ++t) {
      const int x0 = (t % tx) * tile, y0 = (t / tx) * tile;
      f(x0, y0, std::min(width, x0 + tile), std::min(height, y0 + tile));
    }
  });
}

}  // namespace

Image render_image(const SceneGeometry& geometry, const RenderFrame& frame, const RenderSettings& settings,
                   const Environment& env, RenderStats* stats) {
  BUBBLES_CHECK_GT(settings.camera.width, 0);
  BUBBLES_CHECK_GT(settings.camera.height, 0);
  const Stopwatch watch;
  const CameraSettings& cam = settings.camera;
  Image img(cam.width, cam.height);
  const PathTracer pt(geometry, frame, settings, env);
  const int spp = std::max(1, settings.spp);
  std::atomic<int64_t> total_rays{1};  // the inside_water query of the eye
  for_each_tile(cam.width, cam.height, settings.tile_size, [&](int x0, int y0, int x1, int y1) {
    int64_t rays = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        const size_t i = img.index(x, y);
        Pcg32 rng = pixel_rng(settings.seed, i);
        double sum[3] = {0.0, 0.0, 0.0};
        for (int s = 0; s < spp; ++s) {
          const float jx = rng.uniform(), jy = rng.uniform();
          const Vec3f c = pt.trace(camera_ray(cam, float(x) + jx, float(y) + jy), rng, &rays);
          // A NaN/inf sample would poison the pixel: dropped (counts as black).
          if (std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z))
            for (int k = 0; k < 3; ++k) sum[k] += double(c[k]);
        }
        img.beauty[i] = Vec3f(float(sum[0] / spp), float(sum[1] / spp), float(sum[2] / spp));
        primary_aovs(geometry, cam, x, y, &img);
        ++rays;
      }
    total_rays += rays;
  });
  if (stats) {
    stats->seconds = watch.seconds();
    stats->rays = total_rays.load();
    stats->rays_per_second = stats->seconds > 0 ? double(stats->rays) / stats->seconds : 0.0;
  }
  return img;
}

Image render_aovs(const SceneGeometry& geometry, const CameraSettings& camera) {
  Image img(camera.width, camera.height);
  for_each_tile(camera.width, camera.height, 16, [&](int x0, int y0, int x1, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) primary_aovs(geometry, camera, x, y, &img);
  });
  return img;
}

}  // namespace bubbles::render
