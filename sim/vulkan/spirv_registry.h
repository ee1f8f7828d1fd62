#pragma once
/// The compute shaders compiled from shaders/ and embedded in the binary at build time
/// (shaders/CMakeLists.txt, cmake/EmbedSpirv.cmake). No .spv file exists at run time.
#include <cstdint>
#include <span>
#include <string_view>

namespace bubbles::gpu {

/// One compiled shader: its name (the .comp file's stem) and SPIR-V words.
struct SpirvModule {
  std::string_view name;
  std::span<const uint32_t> words;
};

/// Every embedded shader, in shaders/ glob order.
std::span<const SpirvModule> embedded_spirv();

/// The SPIR-V of shader `name`; throws std::out_of_range naming it when absent.
std::span<const uint32_t> spirv(std::string_view name);

}  // namespace bubbles::gpu
