#pragma once
/// Grid state on the device: cell fields, staggered velocity and solid masks as storage
/// buffers with the same x-fastest layout as Array3, plus the GpuGrid push-constant form
/// of a GridDesc. The simulation's state lives in these across steps; upload/download
/// are for set-up, output (once per frame) and tests.
#include <array>
#include <cstdint>
#include <vector>

#include "shaders/layout.h"
#include "sim/core/array3.h"
#include "sim/core/error.h"
#include "sim/grid/mac_grid.h"
#include "sim/vulkan/vulkan_context.h"

namespace bubbles::gpu {

/// The push-constant form of a grid description.
inline GpuGrid to_gpu(const GridDesc& g) {
  return GpuGrid{g.res.x, g.res.y, g.res.z, g.dx, g.origin.x, g.origin.y, g.origin.z, 0};
}

/// A cell- or face-centred array of T (float, uint32_t, int32_t) on the device.
template <class T>
struct DeviceArray3 {
  Vec3i res{};
  Buffer buf;

  DeviceArray3() = default;
  DeviceArray3(Context& ctx, Vec3i r) : res(r), buf(ctx, std::max<size_t>(1, count_of(r)) * sizeof(T)) {}
  static size_t count_of(Vec3i r) { return size_t(r.x) * size_t(r.y) * size_t(r.z); }
  size_t count() const { return count_of(res); }
  uint32_t count_u32() const { return uint32_t(count()); }
  /// Host array -> device (sizes must match).
  void upload(const Array3<T>& a) {
    BUBBLES_CHECK(a.size() == res);
    buf.upload(a.data(), a.count() * sizeof(T));
  }
  /// Device -> host array (resized to res).
  void download(Array3<T>& a) const {
    a.resize(res);
    buf.download(a.data(), a.count() * sizeof(T));
  }
  Array3<T> read() const {
    Array3<T> a;
    download(a);
    return a;
  }
};
using DeviceField = DeviceArray3<float>;
using DeviceMask = DeviceArray3<uint32_t>;

/// Staggered velocity on the device: comp[a] has the grid's face_res(a).
struct DeviceMac {
  std::array<DeviceField, 3> comp;
  DeviceMac() = default;
  DeviceMac(Context& ctx, const GridDesc& g) {
    for (int a = 0; a < 3; ++a) comp[size_t(a)] = DeviceField(ctx, g.face_res(a));
  }
  DeviceField& operator[](int a) { return comp[size_t(a)]; }
  const DeviceField& operator[](int a) const { return comp[size_t(a)]; }
  void upload(const MacVelocity& v) {
    for (int a = 0; a < 3; ++a) comp[size_t(a)].upload(v[a]);
  }
  void download(MacVelocity& v) const {
    for (int a = 0; a < 3; ++a) comp[size_t(a)].download(v[a]);
  }
};

/// A uint8 mask (solid cells, valid faces) widened to one uint32 per element for the
/// device (8-bit storage is an optional Vulkan feature).
inline DeviceMask upload_mask(Context& ctx, const Array3u8& m, Vec3i res) {
  DeviceMask d(ctx, res);
  std::vector<uint32_t> w(d.count(), 0u);
  if (m.count() != 0) {
    BUBBLES_CHECK(m.size() == res);
    for (size_t n = 0; n < w.size(); ++n) w[n] = m[n];
  }
  d.buf.upload(w.data(), w.size() * sizeof(uint32_t));
  return d;
}
/// Device mask -> uint8 host array.
inline void download_mask(const DeviceMask& d, Array3u8& m) {
  std::vector<uint32_t> w(d.count());
  d.buf.download(w.data(), w.size() * sizeof(uint32_t));
  m.resize(d.res);
  for (size_t n = 0; n < w.size(); ++n) m[n] = uint8_t(w[n]);
}

/// The solid boundary on the device: walls go in push constants (GpuWalls), the
/// obstacle mask (1 per solid cell; all 0 when the scene has no obstacles) in a buffer.
struct DeviceSolids {
  GpuWalls walls{};
  DeviceMask solid;
  DeviceSolids() = default;
  DeviceSolids(Context& ctx, const GridDesc& g, const SolidBoundary& s) : solid(upload_mask(ctx, s.solid, g.res)) {
    for (int w = 0; w < 6; ++w) walls.type[w] = int(s.walls[size_t(w)]);
  }
};

}  // namespace bubbles::gpu
