#include "render/geometry/embree_csg_scene.h"

#include <embree3/rtcore.h>

#include <cmath>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include "render/geometry/bubble_hash_grid.h"
#include "render/geometry/level_set_field.h"
#include "sim/core/error.h"
#include "sim/core/timer.h"

namespace bubbles::render {

namespace {

const char* embree_error_name(RTCError e) {
  switch (e) {
    case RTC_ERROR_NONE: return "RTC_ERROR_NONE";
    case RTC_ERROR_UNKNOWN: return "RTC_ERROR_UNKNOWN";
    case RTC_ERROR_INVALID_ARGUMENT: return "RTC_ERROR_INVALID_ARGUMENT";
    case RTC_ERROR_INVALID_OPERATION: return "RTC_ERROR_INVALID_OPERATION";
    case RTC_ERROR_OUT_OF_MEMORY: return "RTC_ERROR_OUT_OF_MEMORY";
    case RTC_ERROR_UNSUPPORTED_CPU: return "RTC_ERROR_UNSUPPORTED_CPU";
    case RTC_ERROR_CANCELLED: return "RTC_ERROR_CANCELLED";
  }
  return "RTC_ERROR_?";
}

enum class GeomKind : uint8_t { Water, Bubbles, Mesh };

/// Owns one reference to a new geometry until it is attached (released on any exit).
struct GeometryRef {
  RTCGeometry g = nullptr;
  ~GeometryRef() {
    if (g) rtcReleaseGeometry(g);
  }
};

/// Everything the Embree callbacks read (their user pointer); EmbreeCsgScene::Impl is it.
struct CsgState {
  const RenderFrame& frame;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  LevelSetField field;
  std::vector<LevelSetBrick> bricks;
  BubbleHashGrid hash;
  unsigned water_id = RTC_INVALID_GEOMETRY_ID;
  unsigned bubble_id = RTC_INVALID_GEOMETRY_ID;
  std::vector<GeomKind> kind_of;     // by geomID
  std::vector<uint32_t> mesh_of;     // by geomID (kind Mesh)
  std::mutex error_mutex;
  std::string last_error;            // message of Embree's error callback

  explicit CsgState(const RenderFrame& f) : frame(f) {}
  ~CsgState() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
  CsgState(const CsgState&) = delete;
  CsgState& operator=(const CsgState&) = delete;

  /// The one Embree error checker (STYLE 10): throws NumericalError naming `call`.
  void check(const char* call) {
    const RTCError e = rtcGetDeviceError(device);
    if (e == RTC_ERROR_NONE) return;
    std::string msg;
    {
      std::lock_guard<std::mutex> lock(error_mutex);
      msg = last_error;
    }
    throw NumericalError(std::string("Embree call ") + call + " failed: " + embree_error_name(e) +
                         (msg.empty() ? std::string() : ": " + msg));
  }

  void set_kind(unsigned id, GeomKind k, uint32_t mesh = 0) {
    if (kind_of.size() <= id) {
      kind_of.resize(id + 1, GeomKind::Mesh);
      mesh_of.resize(id + 1, 0);
    }
    kind_of[id] = k;
    mesh_of[id] = mesh;
  }

  /// CSG rule for a water-surface point: outside every bubble.
  bool water_point_counts(const Vec3f& p) const { return !hash.inside_any(p); }
  /// CSG rule for a point on bubble b's sphere: inside water and outside every other bubble.
  bool bubble_point_counts(const Vec3f& p, int64_t b) const { return field.in_water(p) && !hash.inside_any(p, b); }

  void attach_bubbles();
};

// ---- level-set user geometry ---------------------------------------------------------------

void water_bounds(const RTCBoundsFunctionArguments* args) {
  const auto* im = static_cast<const CsgState*>(args->geometryUserPtr);
  Vec3f lo, hi;
  im->field.brick_box(im->bricks[args->primID], lo, hi);
  // Pad by a float ulp-scale margin so rays along a face are not culled by rounding.
  const float pad = 1e-6f * std::max({std::fabs(lo.x), std::fabs(lo.y), std::fabs(lo.z), std::fabs(hi.x),
                                      std::fabs(hi.y), std::fabs(hi.z), hi.x - lo.x});
  args->bounds_o->lower_x = lo.x - pad, args->bounds_o->lower_y = lo.y - pad, args->bounds_o->lower_z = lo.z - pad;
  args->bounds_o->upper_x = hi.x + pad, args->bounds_o->upper_y = hi.y + pad, args->bounds_o->upper_z = hi.z + pad;
}

/// First accepted root of ray i of a packet in brick primID; +inf if none.
LevelSetRoot water_root(const CsgState& im, unsigned prim, const Vec3f& o, const Vec3f& d, float tnear,
                        float tfar) {
  const auto accept = [&](double t) {
    const Vec3f p(float(o.x + t * d.x), float(o.y + t * d.y), float(o.z + t * d.z));
    return im.water_point_counts(p);
  };
  return im.field.first_root(im.bricks[prim], o, d, double(tnear), double(tfar), accept);
}

void water_intersect(const RTCIntersectFunctionNArguments* args) {
  const auto& im = *static_cast<const CsgState*>(args->geometryUserPtr);
  RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, args->N);
  RTCHitN* hit = RTCRayHitN_HitN(args->rayhit, args->N);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const unsigned N = args->N;
    const Vec3f o(RTCRayN_org_x(ray, N, i), RTCRayN_org_y(ray, N, i), RTCRayN_org_z(ray, N, i));
    const Vec3f d(RTCRayN_dir_x(ray, N, i), RTCRayN_dir_y(ray, N, i), RTCRayN_dir_z(ray, N, i));
    const float tfar = RTCRayN_tfar(ray, N, i);
    const LevelSetRoot r = water_root(im, args->primID, o, d, RTCRayN_tnear(ray, N, i), tfar);
    if (!(r.t < double(tfar))) continue;
    const float t = float(r.t);
    const Vec3f p = o + d * t;
    Vec3f g;
    if (r.cap_axis >= 0) {
      g[r.cap_axis] = float(r.cap_side);  // lattice-box face: out of the water = out of the box
    } else {
      g = im.field.gradient(p);
      if (!(dot(g, g) > 0.0f)) g = -d;  // flat spot: any normal facing the ray
    }
    RTCRayN_tfar(ray, N, i) = t;
    RTCHitN_Ng_x(hit, N, i) = g.x;
    RTCHitN_Ng_y(hit, N, i) = g.y;
    RTCHitN_Ng_z(hit, N, i) = g.z;
    RTCHitN_u(hit, N, i) = 0.0f;
    RTCHitN_v(hit, N, i) = 0.0f;
    RTCHitN_primID(hit, N, i) = args->primID;
    RTCHitN_geomID(hit, N, i) = args->geomID;
    RTCHitN_instID(hit, N, i, 0) = args->context->instID[0];
  }
}

void water_occluded(const RTCOccludedFunctionNArguments* args) {
  const auto& im = *static_cast<const CsgState*>(args->geometryUserPtr);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const unsigned N = args->N;
    RTCRayN* ray = args->ray;
    const Vec3f o(RTCRayN_org_x(ray, N, i), RTCRayN_org_y(ray, N, i), RTCRayN_org_z(ray, N, i));
    const Vec3f d(RTCRayN_dir_x(ray, N, i), RTCRayN_dir_y(ray, N, i), RTCRayN_dir_z(ray, N, i));
    const float tfar = RTCRayN_tfar(ray, N, i);
    const LevelSetRoot r = water_root(im, args->primID, o, d, RTCRayN_tnear(ray, N, i), tfar);
    if (r.t < double(tfar)) RTCRayN_tfar(ray, N, i) = -std::numeric_limits<float>::infinity();
  }
}

// ---- bubble sphere filter (intersection and occlusion) ----------------------------------

/// Rejects sphere hits that are not a water/air boundary of water minus the bubbles. The
/// sphere intersector's geometric normal is Ng = p - c (unnormalised, world units), for
/// the front and the back hit alike, so the hit point is c + Ng without relying on tfar.
/// Embree 3.13's sphere intersector offers the back hit to the filter after rejecting
/// the front one, so a rejected entry does not hide an accepted exit.
void bubble_filter(const RTCFilterFunctionNArguments* args) {
  const auto& im = *static_cast<const CsgState*>(args->geometryUserPtr);
  const float* b = im.frame.bubbles.data();
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const unsigned N = args->N;
    const unsigned prim = RTCHitN_primID(args->hit, N, i);
    const float* s = b + 4 * std::size_t(prim);
    if (!(s[3] > 0.0f)) {  // degenerate spheres are no bubbles (the hash grid skips them too)
      args->valid[i] = 0;
      continue;
    }
    const Vec3f p(s[0] + RTCHitN_Ng_x(args->hit, N, i), s[1] + RTCHitN_Ng_y(args->hit, N, i),
                  s[2] + RTCHitN_Ng_z(args->hit, N, i));
    if (!im.bubble_point_counts(p, int64_t(prim))) args->valid[i] = 0;
  }
}

void error_callback(void* user, RTCError code, const char* str) {
  auto* im = static_cast<CsgState*>(user);
  std::lock_guard<std::mutex> lock(im->error_mutex);
  im->last_error = std::string(embree_error_name(code)) + (str ? std::string(" ") + str : std::string());
}

void CsgState::attach_bubbles() {
  const std::size_t n = frame.bubble_count();
  hash.build(frame.bubbles.data(), n);
  if (n == 0) return;
  GeometryRef ref{rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT)};
  RTCGeometry g = ref.g;
  check("rtcNewGeometry(RTC_GEOMETRY_TYPE_SPHERE_POINT)");
  // Shared, not copied: RenderFrame::bubbles is x, y, z, r per bubble, 16-byte stride.
  rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, frame.bubbles.data(), 0,
                             4 * sizeof(float), n);
  check("rtcSetSharedGeometryBuffer(bubbles)");
  rtcSetGeometryUserData(g, this);
  rtcSetGeometryIntersectFilterFunction(g, bubble_filter);
  rtcSetGeometryOccludedFilterFunction(g, bubble_filter);
  rtcCommitGeometry(g);
  check("rtcCommitGeometry(bubbles)");
  bubble_id = rtcAttachGeometry(scene, g);
  check("rtcAttachGeometry(bubbles)");
  set_kind(bubble_id, GeomKind::Bubbles);
}

}  // namespace

struct EmbreeCsgScene::Impl : CsgState {
  using CsgState::CsgState;
};

EmbreeCsgScene::EmbreeCsgScene(const RenderFrame& frame) : EmbreeCsgScene(frame, CsgSceneOptions{}) {}

EmbreeCsgScene::EmbreeCsgScene(const RenderFrame& frame, const CsgSceneOptions& options)
    : impl_(std::make_unique<Impl>(frame)) {
  Impl& im = *impl_;
  im.device = rtcNewDevice(nullptr);
  if (!im.device)
    throw NumericalError(std::string("Embree call rtcNewDevice failed: ") + embree_error_name(rtcGetDeviceError(nullptr)));
  rtcSetDeviceErrorFunction(im.device, error_callback, static_cast<CsgState*>(&im));
  im.scene = rtcNewScene(im.device);
  im.check("rtcNewScene");
  rtcSetSceneBuildQuality(im.scene, RTC_BUILD_QUALITY_MEDIUM);

  // Water: one user primitive per brick with a sign change.
  im.field = LevelSetField(frame.water, kBrickCells, options.interpolation);
  im.bricks = im.field.surface_bricks();
  stats_.bricks = int64_t(im.bricks.size());
  if (!im.bricks.empty()) {
    GeometryRef ref{rtcNewGeometry(im.device, RTC_GEOMETRY_TYPE_USER)};
    RTCGeometry g = ref.g;
    im.check("rtcNewGeometry(RTC_GEOMETRY_TYPE_USER)");
    rtcSetGeometryUserPrimitiveCount(g, unsigned(im.bricks.size()));
    rtcSetGeometryUserData(g, static_cast<CsgState*>(&im));
    rtcSetGeometryBoundsFunction(g, water_bounds, static_cast<CsgState*>(&im));
    rtcSetGeometryIntersectFunction(g, water_intersect);
    rtcSetGeometryOccludedFunction(g, water_occluded);
    rtcCommitGeometry(g);
    im.check("rtcCommitGeometry(water)");
    im.water_id = rtcAttachGeometry(im.scene, g);
    im.check("rtcAttachGeometry(water)");
    im.set_kind(im.water_id, GeomKind::Water);
  }

  // Meshes: triangle geometries (vertices copied into Embree's padded buffers).
  for (std::size_t m = 0; m < frame.meshes.size(); ++m) {
    const Mesh& mesh = frame.meshes[m];
    if (mesh.triangles.empty()) continue;
    for (const Vec3i& tri : mesh.triangles)
      for (int c = 0; c < 3; ++c) {
        BUBBLES_CHECK_GE(tri[c], 0);
        BUBBLES_CHECK_LT(std::size_t(tri[c]), mesh.vertices.size());
      }
    GeometryRef ref{rtcNewGeometry(im.device, RTC_GEOMETRY_TYPE_TRIANGLE)};
    RTCGeometry g = ref.g;
    im.check("rtcNewGeometry(RTC_GEOMETRY_TYPE_TRIANGLE)");
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), mesh.vertices.size()));
    im.check("rtcSetNewGeometryBuffer(mesh vertices)");
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
      v[3 * i] = mesh.vertices[i].x, v[3 * i + 1] = mesh.vertices[i].y, v[3 * i + 2] = mesh.vertices[i].z;
    auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(unsigned), mesh.triangles.size()));
    im.check("rtcSetNewGeometryBuffer(mesh triangles)");
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
      t[3 * i] = unsigned(mesh.triangles[i].x), t[3 * i + 1] = unsigned(mesh.triangles[i].y),
      t[3 * i + 2] = unsigned(mesh.triangles[i].z);
    rtcCommitGeometry(g);
    im.check("rtcCommitGeometry(mesh)");
    const unsigned id = rtcAttachGeometry(im.scene, g);
    im.check("rtcAttachGeometry(mesh)");
    im.set_kind(id, GeomKind::Mesh, uint32_t(m));
    stats_.triangles += int64_t(mesh.triangles.size());
  }

  im.attach_bubbles();
  stats_.bubbles = int64_t(frame.bubble_count());
  Stopwatch sw;
  rtcCommitScene(im.scene);
  im.check("rtcCommitScene");
  stats_.build_seconds = sw.seconds();
}

EmbreeCsgScene::~EmbreeCsgScene() = default;  // CsgState releases the scene and device

void EmbreeCsgScene::update_bubbles() {
  Impl& im = *impl_;
  if (im.bubble_id != RTC_INVALID_GEOMETRY_ID) {
    rtcDetachGeometry(im.scene, im.bubble_id);
    im.check("rtcDetachGeometry(bubbles)");
    im.bubble_id = RTC_INVALID_GEOMETRY_ID;
  }
  im.attach_bubbles();
  stats_.bubbles = int64_t(im.frame.bubble_count());
  Stopwatch sw;
  rtcCommitScene(im.scene);
  im.check("rtcCommitScene(update_bubbles)");
  stats_.build_seconds = sw.seconds();
}

Hit EmbreeCsgScene::intersect(const Ray& r) const {
  const Impl& im = *impl_;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh{};
  rh.ray.org_x = r.o.x, rh.ray.org_y = r.o.y, rh.ray.org_z = r.o.z;
  rh.ray.dir_x = r.d.x, rh.ray.dir_y = r.d.y, rh.ray.dir_z = r.d.z;
  rh.ray.tnear = r.tnear;
  rh.ray.tfar = r.tfar;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(im.scene, &ctx, &rh);
  Hit h;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return h;
  h.t = rh.ray.tfar;
  const Vec3f p = r.o + r.d * h.t;
  switch (im.kind_of[rh.hit.geomID]) {
    case GeomKind::Water:
      h.kind = HitKind::WaterSurface;
      h.n = normalize(Vec3f(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z));
      break;
    case GeomKind::Bubbles: {
      h.kind = HitKind::BubbleWall;
      h.bubble = rh.hit.primID;
      const float* s = im.frame.bubbles.data() + 4 * std::size_t(h.bubble);
      // Out of the water = into the bubble.
      h.n = normalize(Vec3f(s[0], s[1], s[2]) - p);
      break;
    }
    case GeomKind::Mesh: {
      h.kind = HitKind::Mesh;
      h.mesh = im.mesh_of[rh.hit.geomID];
      h.primitive = rh.hit.primID;
      h.u = rh.hit.u, h.v = rh.hit.v;
      const Mesh& m = im.frame.meshes[h.mesh];
      const Vec3i tri = m.triangles[h.primitive];
      h.n = normalize(cross(m.vertices[tri.y] - m.vertices[tri.x], m.vertices[tri.z] - m.vertices[tri.x]));
      break;
    }
  }
  return h;
}

bool EmbreeCsgScene::occluded(const Ray& r) const {
  const Impl& im = *impl_;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay ray{};
  ray.org_x = r.o.x, ray.org_y = r.o.y, ray.org_z = r.o.z;
  ray.dir_x = r.d.x, ray.dir_y = r.d.y, ray.dir_z = r.d.z;
  ray.tnear = r.tnear;
  ray.tfar = r.tfar;
  ray.mask = 0xFFFFFFFFu;
  ray.flags = 0;
  rtcOccluded1(im.scene, &ctx, &ray);
  return ray.tfar == -std::numeric_limits<float>::infinity();
}

bool EmbreeCsgScene::inside_water(const Vec3f& p) const {
  const Impl& im = *impl_;
  return im.field.in_water(p) && !im.hash.inside_any(p);
}

}  // namespace bubbles::render
