#pragma once
/// The Vulkan context shared by the tests of one test binary: the best device, CPU
/// implementations (lavapipe) included. Where none exists the calling test is skipped with
/// a message saying why (never passed silently): use BUBBLES_REQUIRE_VULKAN(ctx).
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "sim/vulkan/vulkan_context.h"

namespace bubbles::gpu::testing {

/// The shared context, or nullptr with `why` set.
inline Context* shared_context(std::string* why) {
  static std::string reason;
  static std::unique_ptr<Context> ctx = [] {
    try {
      return Context::create(/*allow_cpu=*/true);
    } catch (const VulkanError& e) {
      reason = e.what();
      return std::unique_ptr<Context>();
    }
  }();
  if (!ctx && why) *why = reason;
  return ctx.get();
}

}  // namespace bubbles::gpu::testing

/// Declares `Context* name` or skips the test naming the reason.
#define BUBBLES_REQUIRE_VULKAN(name)                                                       \
  std::string bubbles_vk_why_;                                                             \
  ::bubbles::gpu::Context* name = ::bubbles::gpu::testing::shared_context(&bubbles_vk_why_); \
  if (!name) GTEST_SKIP() << "no Vulkan device: " << bubbles_vk_why_
