#pragma once
/// SPH bubble particles on the device: the same structure of arrays as BubbleParticles
/// (sim/sph/bubble_particles.h), one float buffer per component, with room for
/// `capacity` particles of which the first `count` are live. The buffers keep their
/// capacity across steps (grown by reserve(), which keeps the contents), so the state
/// stays on the device and only the count travels.
#include <array>
#include <cstdint>

#include "sim/sph/bubble_particles.h"
#include "sim/vulkan/vulkan_context.h"

namespace bubbles::gpu {

/// Component buffers, in this order (the binding order kernels use when they bind all).
enum class BubbleField : int { X, Y, Z, VX, VY, VZ, Radius, Mass, Density, Pressure, FX, FY, FZ, Count };
inline constexpr int kBubbleFields = int(BubbleField::Count);

struct DeviceBubbles {
  uint32_t count = 0;     ///< live particles
  uint32_t capacity = 0;  ///< particles the buffers hold
  std::array<Buffer, kBubbleFields> field;

  DeviceBubbles() = default;
  DeviceBubbles(Context& ctx, uint32_t cap) { reserve(ctx, cap); }
  Buffer& operator[](BubbleField f) { return field[size_t(f)]; }
  const Buffer& operator[](BubbleField f) const { return field[size_t(f)]; }

  /// Grows every buffer to hold at least cap particles, keeping the live ones.
  void reserve(Context& ctx, uint32_t cap) {
    if (cap <= capacity && field[0]) return;
    const uint32_t want = std::max<uint32_t>({cap, 2 * capacity, 1024u});
    for (Buffer& b : field) {
      Buffer grown(ctx, size_t(want) * sizeof(float));
      if (b && count) {
        std::vector<float> tmp(count);
        b.download(tmp.data(), tmp.size() * sizeof(float));
        grown.upload(tmp.data(), tmp.size() * sizeof(float));
      }
      b = std::move(grown);
    }
    capacity = want;
  }
  /// Host particles -> device (count = p.size()).
  void upload(Context& ctx, const BubbleParticles& p) {
    reserve(ctx, uint32_t(p.size()));
    count = uint32_t(p.size());
    if (!count) return;
    const std::vector<float>* src[kBubbleFields] = {&p.x,    &p.y,    &p.z,       &p.vx,       &p.vy,
                                                     &p.vz,   &p.radius, &p.mass, &p.density, &p.pressure,
                                                     &p.fx,   &p.fy,   &p.fz};
    for (int f = 0; f < kBubbleFields; ++f) field[size_t(f)].upload(src[f]->data(), count * sizeof(float));
  }
  /// Device -> host particles (resized to count).
  void download(BubbleParticles& p) const {
    std::vector<float>* dst[kBubbleFields] = {&p.x,  &p.y,      &p.z,    &p.vx,      &p.vy,       &p.vz, &p.radius,
                                               &p.mass, &p.density, &p.pressure, &p.fx, &p.fy, &p.fz};
    for (int f = 0; f < kBubbleFields; ++f) {
      dst[f]->resize(count);
      if (count) field[size_t(f)].download(dst[f]->data(), count * sizeof(float));
    }
  }
};

}  // namespace bubbles::gpu
