#pragma once
/// A double handed to a shader as two 32-bit push-constant words (GLSL's
/// packDouble2x32(uvec2(lo, hi)) rebuilds it bit for bit): push-constant structs in
/// shaders/layout/ keep 4-byte alignment, so doubles travel as their words.
#include <cstdint>
#include <cstring>

namespace bubbles::gpu {

/// The low and high 32-bit words of v's IEEE-754 bits.
inline void split_double(double v, std::uint32_t& lo, std::uint32_t& hi) {
  std::uint64_t bits;
  static_assert(sizeof bits == sizeof v);
  std::memcpy(&bits, &v, sizeof bits);
  lo = std::uint32_t(bits & 0xffffffffu);
  hi = std::uint32_t(bits >> 32);
}

}  // namespace bubbles::gpu
