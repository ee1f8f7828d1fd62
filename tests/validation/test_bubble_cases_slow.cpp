// Heavier sweeps of the SPH-bubble validation cases (label `slow`): terminal velocity over
// 1-7 mm, the self-induced velocity's scaling with r/dx, and the zigzag claim at 2 and 5 mm.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "sim/validation/cases.h"

namespace bubbles {
namespace {

class TerminalVelocitySweep : public ::testing::TestWithParam<const char*> {};

TEST_P(TerminalVelocitySweep, TwoWayRiseWithinTenPercentOfClift) {
  // Issue 4 target, contaminated water, r = 0.3 dx, the listed diameters and unlisted ones
  // (1.5, 4, 8 mm). Measured with the self-induced velocity correction and the Grace shape
  // branch: -4.3 / -0.4 / +0.7 / +0.3 / +0.4 / +0.3 / +0.2 / -0.0 / -0.7 % (docs/validation-cases.md).
  const nlohmann::json j = run_terminal_velocity(ValidateOptions{{{"diameter-mm", GetParam()}}});
  EXPECT_LE(std::fabs(double(j["rel_error"])), 0.10) << j.dump();
  // And the lab rise equals the drag law's own balance (self-induced velocity removed): 2 %.
  EXPECT_NEAR(double(j["velocity_m_s"]), double(j["drag_law_terminal_m_s"]), 0.02 * double(j["drag_law_terminal_m_s"]))
      << j.dump();
}

INSTANTIATE_TEST_SUITE_P(Diameters, TerminalVelocitySweep,
                         ::testing::Values("1", "1.5", "2", "3", "4", "5", "7", "8", "10"));

TEST(TerminalVelocitySelfInduction, GrowsAsTheSquareOfRadiusOverDx) {
  // The reaction of one cell crossing is F_b dx / U over a water mass rho dx^3, so at fixed
  // r the water velocity it induces scales as (r/dx)^3 dx ~ (r/dx)^2: from r/dx = 0.3 to
  // 0.6 a factor 4. The trilinear spreading and the projection's smoothing change with
  // r/dx too; 25 % allowed (measured 0.3 -> 0.5: 2.62 against 2.78).
  const nlohmann::json a = run_terminal_velocity(ValidateOptions{{{"diameter-mm", "3"}, {"radius-cells", "0.3"}}});
  const nlohmann::json b = run_terminal_velocity(ValidateOptions{{{"diameter-mm", "3"}, {"radius-cells", "0.6"}}});
  const double ratio = double(b["water_velocity_at_bubble_m_s"]) / double(a["water_velocity_at_bubble_m_s"]);
  EXPECT_NEAR(ratio, 4.0, 1.0);
}

class ZigzagSweep : public ::testing::TestWithParam<const char*> {};

TEST_P(ZigzagSweep, VorticityConfinementMakesThePairMeander) {
  const nlohmann::json j = run_zigzag(ValidateOptions{{{"diameter-mm", GetParam()}}});
  EXPECT_GE(double(j["rms_ratio"]), 2.0) << j.dump();
  EXPECT_GT(double(j["relative_lateral_rms_m_on"]), 3.0 * double(j["relative_lateral_rms_m_off"])) << j.dump();
}

INSTANTIATE_TEST_SUITE_P(Diameters, ZigzagSweep, ::testing::Values("2", "3", "5"));

}  // namespace
}  // namespace bubbles
