// The Vulkan backend's whole step (sim/solver/device_stepper.h) against the CPU backend:
// issue 6's target, bubbles validate parity on the small rising-bubbles scene, <= 1e-4
// after 10 grid steps, with every phase on the device and no state copied between steps.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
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

// A copy of a scene from scenes/ with `extra` appended to its [physics] section (a new
// [physics] table when it has none) and, if given, its "cells = N" line replaced by
// `cells`, written under the test's temp folder.
std::string scene_with_physics(const std::string& name, const std::string& extra, const std::string& cells = "") {
  std::ifstream in(std::string(BUBBLES_SOURCE_DIR) + "/scenes/" + name);
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  if (!cells.empty()) {
    const size_t c = s.find("\ncells = ");
    EXPECT_NE(c, std::string::npos) << name << " has no cells line";
    if (c != std::string::npos) s.replace(c + 1, s.find('\n', c + 1) - c - 1, "cells = " + cells);
  }
  const size_t at = s.find("[physics]\n");
  if (at == std::string::npos) s += "\n[physics]\n" + extra + "\n";
  else s.insert(at + 10, extra + "\n");
  const std::filesystem::path out = std::filesystem::temp_directory_path() / ("bubbles_stepper_" + name);
  std::ofstream(out) << s;
  return out.string();
}

bool ran_on_device(const nlohmann::json& j, const std::string& phase) {
  for (const auto& p : j.at("device_phases"))
    if (p.get<std::string>() == phase) return true;
  return false;
}

// Viscosity, surface tension and the PLS reseeding (step 20) on the device too: the free
// surface scene with water's viscosity and surface tension, 21 steps, nothing copied.
TEST(DeviceStepper, ViscosityAndSurfaceTensionAndReseedingRunOnTheDeviceAndMatchTheCpu) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  ValidateOptions o;
  o.values["scene"] =
      scene_with_physics("rising_bubbles_small.toml", "viscosity = 1.0e-3\nsurface_tension = 0.0728");
  o.values["steps"] = "21";
  const nlohmann::json j = run_parity(o);
  std::printf("[ measured ] max_rel_diff %.3g, transfer %.0f B/step\n", j.at("max_rel_diff").get<double>(),
              j.at("transfer_bytes_per_step").get<double>());
  EXPECT_LE(j.at("max_rel_diff").get<double>(), 1e-4) << j.dump(2);
  EXPECT_EQ(j.at("bubbles_cpu"), j.at("bubbles_vulkan"));
  EXPECT_EQ(j.at("transfer_bytes_per_step").get<double>(), 0.0) << j.dump(2);
  for (const char* phase : {"viscosity", "project", "reinit", "pls"}) EXPECT_TRUE(ran_on_device(j, phase)) << phase;
}

// The two-phase model with both viscosities and surface tension: the air pocket at half
// resolution (16 x 24 x 16), 21 steps
// (one reseeding, after which escaped particles leave the set as on the CPU). Only the
// short list of escaped particles may come back.
TEST(DeviceStepper, TwoPhaseViscousAirPocketWithSurfaceTensionMatchesTheCpu) {
  BUBBLES_REQUIRE_VULKAN(ctx);
  ValidateOptions o;
  o.values["scene"] = scene_with_physics("air_pocket.toml",
                                         "viscosity = 1.0e-3\nair_viscosity = 1.8e-5\nsurface_tension = 0.0728", "16");
  o.values["steps"] = "21";
  const nlohmann::json j = run_parity(o);
  const double du = j.at("fields").at("velocity").at("max_rel_diff").get<double>();
  const double dphi = j.at("fields").at("level_set").at("max_rel_diff").get<double>();
  std::printf("[ measured ] velocity %.3g of max |u|, level set %.3g dx, transfer %.0f B/step\n", du, dphi,
              j.at("transfer_bytes_per_step").get<double>());
  EXPECT_LE(du, 1e-4) << j.dump(2);
  // Two-phase PLS correction is discrete: a particle escaping on one backend and not the
  // other (float rounding) moves phi locally until the next reinitialisation. The plain
  // air pocket at this size (no viscosity, no surface tension) differs by 0.008, 0.015 and
  // 1.1e-5 dx after 5, 10 and 21 steps; one flip moves phi by under r_max = 0.5 dx.
  EXPECT_LE(dphi, 0.05) << j.dump(2);
  // A handful of 20-byte escaped-particle records at most, against ~0.5 MB for the fields.
  EXPECT_LE(j.at("transfer_bytes_per_step").get<double>(), 1000.0) << j.dump(2);
  for (const char* phase : {"viscosity", "project", "reinit", "pls"}) EXPECT_TRUE(ran_on_device(j, phase)) << phase;
}

}  // namespace
}  // namespace bubbles
