// Fast checks of the SPH-bubble validation cases (sim/validation/bubble_cases.cpp) at
// reduced settings: each runs the real coupled Simulation for a few seconds.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "sim/sph/bubble_forces.h"
#include "sim/validation/cases.h"

namespace bubbles {
namespace {

TEST(BubbleRiseReference, GraceCorrelationReproducesCliftTableForContaminatedWater) {
  // validation-data.md §5 was computed from the Clift/Grace/Weber correlations; the
  // implementation must give the same numbers to the table's 3 digits (0.5e-3 m/s)
  // plus the rounding of the fluid constants (1e-3 m/s).
  const FluidProps f;
  EXPECT_NEAR(grace_contaminated_rise_velocity(2e-3, f), 0.198, 1e-3);
  EXPECT_NEAR(grace_contaminated_rise_velocity(3e-3, f), 0.253, 1e-3);
  EXPECT_NEAR(grace_contaminated_rise_velocity(5e-3, f), 0.242, 1e-3);
}

TEST(BubbleRiseReference, SphericalBranchIsStokesForTinyBubbles) {
  // d = 20 um: Re = 4.3e-3, the Schiller-Naumann factor 1 + 0.15 Re^0.687 is 1.0036,
  // so the rigid-sphere balance is Stokes' drho g d^2 / (18 mu) divided by it (to the
  // bisection's 1e-12), and within 0.5 % of Stokes itself.
  const FluidProps f;
  const double d = 20e-6;
  const double g = double(length(f.gravity));  // 9.81f as stored
  const double stokes = (f.rho_w - f.rho_a) * g * d * d / (18.0 * f.mu_w);
  const double u = grace_contaminated_rise_velocity(d, f);
  EXPECT_NEAR(u, stokes, 5e-3 * stokes);
  const double re = f.rho_w * u * d / f.mu_w;
  EXPECT_NEAR(u * (1.0 + 0.15 * std::pow(re, 0.687)), stokes, 1e-9 * stokes);
}

TEST(BubbleRiseReference, TableValuesAtTabulatedDiametersAndNoneForCleanElsewhere) {
  const FluidProps f;
  EXPECT_DOUBLE_EQ(bubble_rise_reference(3e-3, WaterKind::kClean, f).velocity, 0.305);
  EXPECT_DOUBLE_EQ(bubble_rise_reference(5e-3, WaterKind::kContaminated, f).velocity, 0.242);
  EXPECT_TRUE(std::isnan(bubble_rise_reference(4e-3, WaterKind::kClean, f).velocity));
  EXPECT_DOUBLE_EQ(bubble_rise_reference(4e-3, WaterKind::kContaminated, f).velocity,
                   grace_contaminated_rise_velocity(4e-3, f));
}

TEST(LateralDominantFrequency, RecoversCircularPathOnUnevenSampling) {
  // A 7 Hz circle sampled with alternating steps of 1.8 and 2.2 ms over ~1 s: the peak
  // must lie within one DFT bin (1/T ~ 1 Hz) of 7 Hz.
  std::vector<double> t;
  std::vector<std::array<double, 2>> xz;
  double time = 0;
  for (int n = 0; n < 500; ++n) {
    t.push_back(time);
    xz.push_back({1e-3 * std::sin(2 * M_PI * 7.0 * time), 1e-3 * std::cos(2 * M_PI * 7.0 * time)});
    time += n % 2 ? 2.2e-3 : 1.8e-3;
  }
  double nyquist = 0;
  const double f = lateral_dominant_frequency(t, xz, &nyquist);
  EXPECT_NEAR(f, 7.0, 1.0 / (t.back() - t.front()));
  EXPECT_NEAR(nyquist, 250.0, 1.0);
}

TEST(TerminalVelocityCase, ThreeMillimetreBubbleRisesWithinTenPercentOfClift) {
  // Issue 4 target, contaminated water, two-way coupled, r = 0.3 dx (default settings).
  const nlohmann::json j = run_terminal_velocity(ValidateOptions{{{"diameter-mm", "3"}}});
  const double v = j["velocity_m_s"], ref = j["reference_m_s"], slip = j["slip_m_s"];
  const double uw = j["water_velocity_at_bubble_m_s"], ut = j["drag_law_terminal_m_s"];
  EXPECT_DOUBLE_EQ(ref, 0.253);
  EXPECT_LE(std::fabs(v / ref - 1.0), 0.10);
  // The drag sees the water without the bubble's own disturbance (self-induced velocity
  // correction, docs/bubbles.md §7), so in still water the LAB rise speed is the drag
  // law's U_t (oracle: bisection of drag = buoyancy). 2 %: the model ignores the
  // projection's ~10 % trim of the trail (u_self ~ 4 % of U here) and the lag of sampling
  // u after the step (measured +0.4 %).
  EXPECT_NEAR(v, ut, 0.02 * ut);
  // The water at the bubble still moves (the disturbance is real, only the drag ignores
  // it): positive, a few per cent of U at r = 0.3 dx; lab speed = slip + water speed.
  EXPECT_GT(uw, 0.0);
  EXPECT_LT(uw, 0.08 * v);
  EXPECT_NEAR(v, slip + uw, 0.01 * v);
}

TEST(TerminalVelocityCase, TenMillimetreBubbleRisesWithinTenPercentOfGrace) {
  // The largest diameter of the 1-10 mm range, where the self-induced velocity is
  // largest at r = 0.3 dx (~17 % of U uncorrected, dx = 16.7 mm) and the preset's drag
  // follows Grace's contaminated-system correlation (bubble_forces.h, ShapeDrag::kGrace).
  // Oracle for the rise: the drag law's own balance U_t within 2 % (as at 3 mm); target
  // against the reference (Grace correlation) 10 %.
  const nlohmann::json j = run_terminal_velocity(ValidateOptions{{{"diameter-mm", "10"}}});
  const double v = j["velocity_m_s"], ref = j["reference_m_s"], ut = j["drag_law_terminal_m_s"];
  EXPECT_LE(std::fabs(v / ref - 1.0), 0.10);
  EXPECT_NEAR(v, ut, 0.02 * ut);
}

TEST(TerminalVelocityCase, OneWayRiseEqualsDragLawBalance) {
  // With the water held at rest (one-way), the bubble must rise at exactly the drag =
  // buoyancy speed of the preset (bisection oracle, bubble_forces.h); the implicit drag
  // step's fixed point is that balance, so only float rounding remains (1e-4).
  const nlohmann::json j =
      run_terminal_velocity(ValidateOptions{{{"diameter-mm", "2"}, {"coupling", "one-way"}, {"depth-cells", "24"}}});
  const double v = j["velocity_m_s"], ut = j["drag_law_terminal_m_s"];
  EXPECT_NEAR(v, ut, 1e-4 * ut);
  EXPECT_DOUBLE_EQ(double(j["water_velocity_at_bubble_m_s"]), 0.0);
}

TEST(ZigzagCase, VorticityConfinementMakesThePairMeander) {
  // Paper §4.1/§4.3 claim at reduced depth: with eq. (7) on, the pair's paths move
  // clearly more sideways than with it off (disturbance on in both).
  const nlohmann::json j = run_zigzag(ValidateOptions{{{"diameter-mm", "3"}, {"depth-cells", "28"}}});
  EXPECT_GE(double(j["rms_ratio"]), 2.0);
  // Eq. (7) is antisymmetric for equal bubbles: it turns the pair about its centre and
  // leaves the centre's path alone, so the relative motion carries the difference.
  EXPECT_GT(double(j["relative_lateral_rms_m_on"]), 3.0 * double(j["relative_lateral_rms_m_off"]));
  EXPECT_GT(double(j["dominant_frequency_hz_on"]), 0.0);
}

TEST(CouplingMomentumCase, ExchangeConservesMomentumInTheInterior) {
  const nlohmann::json j = run_coupling_momentum(ValidateOptions{{{"layout", "interior"}}});
  EXPECT_EQ(int(j["steps"]), 100);
  EXPECT_LE(double(j["rel_change"]), 1e-6);
}

TEST(CouplingMomentumCase, ExchangeConservesMomentumNearWallsAndObstacle) {
  const nlohmann::json j = run_coupling_momentum(ValidateOptions{{{"layout", "walls"}}});
  EXPECT_LE(double(j["rel_change"]), 1e-6);
  EXPECT_LE(double(j["rel_change_max_any_step"]), 1e-6);
  // The exchange did move momentum (the test is not vacuous): most of the bubbles'
  // initial momentum went to the water.
  const auto& p0 = j["bubble_momentum_start"];
  const auto& ex = j["exchanged_impulse"];
  EXPECT_GT(std::hypot(double(ex[0]), double(ex[1]), double(ex[2])),
            0.5 * std::hypot(double(p0[0]), double(p0[1]), double(p0[2])));
}

TEST(CouplingMomentumCase, ClosedIncompressibleBoxHoldsNoNetGridMomentum) {
  // sum_faces u = 0 for a discretely divergence-free field with zero wall flux (sum of
  // x_c div u over cells, summed by parts); the walls' pressure takes the exchanged
  // momentum. Left: the pressure solve's tolerance (1e-6 relative).
  const nlohmann::json j = run_coupling_momentum(ValidateOptions{{{"layout", "walls"}}});
  EXPECT_LE(double(j["grid_momentum_change_rel"]), 1e-6);
}

}  // namespace
}  // namespace bubbles
