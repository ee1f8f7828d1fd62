// The Vulkan backend's whole step (sim/solver/device_stepper.h) against the CPU backend:
// issue 6's target, bubbles validate parity on the small rising-bubbles scene, <= 1e-4
// after 10 grid steps, with every phase on the device and no state copied between steps.
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "sim/validation/cases.h"
#include "tests/vulkan/vulkan_test_context.h"

namespace bubbles {
namespace {

TEST(DeviceStepper, SmallRisingBubblesSceneMatchesTheCpuAfterTenStepsWithAllPhasesOnTheDevice) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  ValidateOptions o;
  o.values["scene"] = std::string(BUBBLES_SOURCE_DIR) + "/scenes/rising_bubbles_small.toml";
  o.values["steps"] = "10";
  const nlohmann::json j = run_parity(o);
  EXPECT_LE(j.at("max_rel_diff").get<double>(), 1e-4) << j.dump(2);
  EXPECT_EQ(j.at("bubbles_cpu"), j.at("bubbles_vulkan"));
  EXPECT_GT(j.at("bubbles_cpu").get<int>(), 0) << "the scene must have bubbles by step 10";
  // Every phase the scene uses ran on the device, so nothing crossed the bus per step.
  EXPECT_EQ(j.at("transfer_bytes_per_step").get<double>(), 0.0) << j.dump(2);
  for (const char* phase : {"bubbles", "advect", "forces", "project", "extrapolate", "levelset", "pls", "reinit"}) {
    bool found = false;
    for (const auto& p : j.at("device_phases")) found = found || p.get<std::string>() == phase;
    EXPECT_TRUE(found) << phase << " did not run on the device";
  }
}

}  // namespace
}  // namespace bubbles
