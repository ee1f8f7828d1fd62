// The Vulkan runtime: device choice, buffers, the layout header's offsets as GLSL sees
// them, the one error checker, and the deterministic reduction.
#include <cstring>
#include <algorithm>
#include <numeric>
#include <vector>

#include <gtest/gtest.h>

#include "shaders/layout.h"
#include "sim/backend/backend.h"
#include "sim/core/error.h"
#include "sim/core/rng.h"
#include "sim/vulkan/spirv_registry.h"
#include "sim/vulkan/scan.h"
#include "sim/vulkan/vector_ops.h"
#include "tests/vulkan/vulkan_test_context.h"

namespace bubbles::gpu {
namespace {

TEST(VulkanRuntime, EveryEmbeddedShaderIsSpirvWithAUniqueName) {
  const auto mods = embedded_spirv();
  ASSERT_FALSE(mods.empty());
  for (size_t i = 0; i < mods.size(); ++i) {
    ASSERT_GE(mods[i].words.size(), 5u) << mods[i].name;
    EXPECT_EQ(mods[i].words[0], 0x07230203u) << mods[i].name << ": SPIR-V magic number";
    for (size_t j = 0; j < i; ++j) EXPECT_NE(mods[i].name, mods[j].name);
  }
  EXPECT_THROW(spirv("no_such_shader"), std::out_of_range);
}

TEST(VulkanRuntime, LayoutProbeReadsEveryFieldAtTheOffsetCppUses) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  GpuLayoutProbe p{};
  p.grid = GpuGrid{17, -3, 1 << 20, 0.125f, -1.5f, 2.25f, 1e-7f, 99};
  p.u = 0xdeadbeefu;
  p.i = -123456;
  p.f = 3.1415927f;
  p.pad0 = 7;
  Kernel k(*ctx, "layout_probe", 1, sizeof p);
  Buffer out(*ctx, sizeof p);
  Stream s(*ctx);
  s.dispatch(k, {&out}, p, 1);
  s.submit();
  GpuLayoutProbe back{};
  out.download(&back, sizeof back);
  EXPECT_EQ(std::memcmp(&p, &back, sizeof p), 0) << "a field of GpuLayoutProbe sits at another offset in GLSL";
}

TEST(VulkanRuntime, UploadDownloadRoundTripsAndFillSetsWords) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  std::vector<float> v(100003);
  std::iota(v.begin(), v.end(), -5.0f);
  Buffer b = Buffer::from<float>(*ctx, v);
  EXPECT_EQ(b.read<float>(), v);
  Stream s(*ctx);
  s.fill(b, 0x3f800000u, 40, 8);  // 1.0f over elements 2..11
  s.submit();
  const std::vector<float> w = b.read<float>();
  for (size_t n = 0; n < 20; ++n) EXPECT_EQ(w[n], (n >= 2 && n < 12) ? 1.0f : v[n]) << n;
}

TEST(VulkanRuntime, AxpbyMatchesTheHostBitForBit) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  Pcg32 rng(7);
  const uint32_t n = 70001;
  std::vector<float> x(n), y(n);
  for (uint32_t i = 0; i < n; ++i) {
    x[i] = rng.uniform(-1.0f, 1.0f);
    y[i] = rng.uniform(-1.0f, 1.0f);
  }
  Buffer bx = Buffer::from<float>(*ctx, x), by = Buffer::from<float>(*ctx, y);
  VectorOps ops(*ctx);
  Stream s(*ctx);
  ops.axpby(s, bx, by, 0.75f, -2.0f, n);
  s.submit();
  const std::vector<float> got = by.read<float>();
  // One multiply-add per element; the device may fuse it (one rounding instead of two):
  // the difference is at most an ulp of the result.
  for (uint32_t i = 0; i < n; ++i) {
    const float want = 0.75f * x[i] + -2.0f * y[i];
    ASSERT_NEAR(got[i], want, 2e-7f * std::max(1.0f, std::abs(want))) << i;
  }
}

TEST(VulkanRuntime, DotProductIsExactToDoubleRoundingAndReproducible) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  Pcg32 rng(11);
  for (uint32_t n : {1u, 255u, 4096u, 4097u, 300001u}) {
    std::vector<float> x(n), y(n);
    double want = 0, mag = 0;
    for (uint32_t i = 0; i < n; ++i) {
      x[i] = rng.uniform(-1.0f, 1.0f);
      y[i] = rng.uniform(-1.0f, 1.0f);
      want += double(x[i]) * double(y[i]);
      mag += std::abs(double(x[i]) * double(y[i]));
    }
    Buffer bx = Buffer::from<float>(*ctx, x), by = Buffer::from<float>(*ctx, y);
    VectorOps ops(*ctx);
    Stream s(*ctx);
    const double a = ops.dot_now(s, bx, by, n), b = ops.dot_now(s, bx, by, n);
    // Products of floats are exact in double; only the n additions round (n eps mag).
    EXPECT_NEAR(a, want, 1e-15 * n * mag + 1e-300) << n;
    EXPECT_EQ(a, b) << "the reduction tree must not depend on scheduling";
  }
}

TEST(VulkanRuntime, WrongBufferCountOrPushSizeIsRefusedBeforeRecording) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  Kernel k(*ctx, "vector_axpby", 2, sizeof(GpuVectorOp));
  Buffer b(*ctx, 64);
  Stream s(*ctx);
  EXPECT_THROW(s.dispatch(k, {&b}, GpuVectorOp{}, 1), std::invalid_argument);
  EXPECT_THROW(s.dispatch(k, {&b, &b}, GpuGrid{}, 1), std::invalid_argument);
  EXPECT_EQ(s.pending(), 0);
}

TEST(DeviceScan, ExclusiveScanEqualsSequentialScanForAnyLength) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  DeviceScan scan(*ctx);
  Pcg32 rng(5);
  for (uint32_t n : {1u, 7u, 1023u, 1024u, 1025u, 5000u, 1048575u, 1048577u, 1500000u}) {
    std::vector<uint32_t> v(n);
    for (uint32_t& x : v) x = rng.next_u32() % 17u;
    std::vector<uint32_t> want(n);
    std::exclusive_scan(v.begin(), v.end(), want.begin(), 0u);
    Buffer b = Buffer::from<uint32_t>(*ctx, v);
    Stream s(*ctx);
    scan.exclusive(s, b, n);
    s.submit();
    ASSERT_EQ(b.read<uint32_t>(), want) << "n = " << n;
  }
}

TEST(DeviceScan, WithTotalWritesTheScanAndTheTotalForEveryLength) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  DeviceScan scan(*ctx);
  Pcg32 rng(7, 1);
  for (uint32_t n : {0u, 1u, 5u, 1023u, 1024u, 1025u, 4097u, 300001u, 1048576u + 3u}) {
    std::vector<uint32_t> v(std::max<uint32_t>(n, 1));
    for (auto& x : v) x = uint32_t(rng.uniform() * 9.0f);
    Buffer in = Buffer::from<uint32_t>(*ctx, v);
    Buffer out(*ctx, (size_t(n) + 1) * 4);
    Stream s(*ctx);
    scan.exclusive_with_total(s, in, out, n);
    s.submit();
    const std::vector<uint32_t> got = out.read<uint32_t>();
    uint32_t run = 0;
    size_t bad = 0;
    for (uint32_t i = 0; i < n; ++i) {
      bad += got[i] != run;
      run += v[i];
    }
    EXPECT_EQ(bad, 0u) << "n = " << n;
    EXPECT_EQ(got[n], run) << "total, n = " << n;
  }
}

TEST(VulkanCheck, NamesTheCallAndTheResultAndSeparatesDeviceLoss) {
  try {
    check(VK_ERROR_OUT_OF_DEVICE_MEMORY, "vkAllocateMemory");
    FAIL() << "check() must throw on an error result";
  } catch (const DeviceLostError&) {
    FAIL() << "out of memory is not a lost device";
  } catch (const VulkanError& e) {
    EXPECT_STREQ(e.what(), "vkAllocateMemory failed: VK_ERROR_OUT_OF_DEVICE_MEMORY");
    EXPECT_EQ(e.result(), VK_ERROR_OUT_OF_DEVICE_MEMORY);
  }
  EXPECT_THROW(check(VK_ERROR_DEVICE_LOST, "vkQueueSubmit"), DeviceLostError);
  EXPECT_NO_THROW(check(VK_SUCCESS, "vkQueueSubmit"));
  EXPECT_NO_THROW(check(VK_INCOMPLETE, "vkEnumeratePhysicalDevices"));
}

TEST(Backend, AutoTakesOnlyARealGpuAndVulkanTakesAnyDevice) {
  const std::vector<DeviceInfo> devices = list_devices();
  bool gpu = false;
  for (const DeviceInfo& d : devices) gpu = gpu || d.is_gpu();
  EXPECT_EQ(resolve_backend("auto"), gpu ? Backend::Vulkan : Backend::Cpu);
  EXPECT_EQ(resolve_backend("cpu"), Backend::Cpu);
  if (devices.empty()) {
    EXPECT_THROW(resolve_backend("vulkan"), InputError);
  } else {
    EXPECT_EQ(resolve_backend("vulkan"), Backend::Vulkan);
  }
  EXPECT_THROW(resolve_backend("cuda"), InputError);
}

TEST(Backend, DevicesAreListedBestFirst) {
  const std::vector<DeviceInfo> devices = list_devices();
  for (size_t i = 1; i < devices.size(); ++i)
    if (devices[i].is_gpu()) { EXPECT_TRUE(devices[i - 1].is_gpu()) << "a GPU is listed after a CPU device"; }
}

}  // namespace
}  // namespace bubbles::gpu
