// `bubbles validate stress` (sim/validation/stress_cases.cpp, issue 8): the JSON contract
// of the hard-case matrix, on three cheap cases at a few grid steps each.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sim/core/error.h"
#include "sim/validation/cases.h"
#include "sim/validation/validation.h"

namespace bubbles {
namespace {

nlohmann::json run_stress_case(const std::string& name, int steps) {
  const ValidationCase* c = find_validation_case("stress");
  EXPECT_NE(c, nullptr);
  if (!c) return {};
  ValidateOptions o;
  o.values["case"] = name;
  o.values["steps"] = std::to_string(steps);
  return c->run(o);
}

/// The fields every case entry carries, their types, and finiteness.
void expect_case_entry(const nlohmann::json& e, const std::string& name, int steps, bool has_water) {
  ASSERT_TRUE(e.is_object());
  EXPECT_EQ(e.at("name"), name);
  EXPECT_TRUE(e.at("summary").is_string());
  EXPECT_FALSE(e.at("summary").get<std::string>().empty());
  EXPECT_TRUE(e.at("finished").get<bool>()) << e.dump();
  EXPECT_FALSE(e.at("nan_seen").get<bool>()) << e.dump();
  const double ke = e.at("max_kinetic_energy").get<double>();
  EXPECT_TRUE(std::isfinite(ke));
  EXPECT_GE(ke, 0.0);
  if (has_water) {
    const double drift = e.at("volume_drift_percent").get<double>();
    EXPECT_TRUE(std::isfinite(drift));
    // The pass criterion of the case (brief, issue 8): <= 1 % over its steps.
    EXPECT_LE(drift, 1.0);
  } else {
    EXPECT_TRUE(e.at("volume_drift_percent").is_null()) << "no water: drift is undefined";
  }
  EXPECT_EQ(e.at("steps").get<int>(), steps);
  EXPECT_TRUE(std::isfinite(e.at("seconds").get<double>()));
  EXPECT_TRUE(e.at("pass").get<bool>()) << e.dump();
}

TEST(StressCase, OneNamedCaseReportsFiniteFieldsAndPasses) {
  // A closed box full of water with 60 bubbles: nothing can pop or spill, so the water
  // volume is that of the box throughout (drift 0 up to the level set's rounding).
  const nlohmann::json j = run_stress_case("full-of-water", 12);
  EXPECT_EQ(j.at("case"), "stress");
  EXPECT_TRUE(j.at("res").is_array());
  EXPECT_TRUE(std::isfinite(j.at("seconds").get<double>()));
  ASSERT_EQ(j.at("cases").size(), 1u) << "--case runs exactly that case";
  expect_case_entry(j.at("cases")[0], "full-of-water", 12, true);
  EXPECT_TRUE(j.at("pass").get<bool>());
}

TEST(StressCase, EmptyDomainHasNoVolumeDriftAndDoesNotCrash) {
  const nlohmann::json j = run_stress_case("empty-domain", 6);
  ASSERT_EQ(j.at("cases").size(), 1u);
  const nlohmann::json& e = j.at("cases")[0];
  expect_case_entry(e, "empty-domain", 6, false);
  // No water anywhere: no cell holds water (grid KE 0), the 10 bubbles start at rest
  // (KE 0) and every bubble, added or emitted, has phi > 0 at its first move and pops
  // within the step it lives in, so no sample after a step sees one: exactly 0 J.
  EXPECT_EQ(e.at("max_kinetic_energy").get<double>(), 0.0);
  EXPECT_EQ(e.at("bubbles_end").get<int>(), 0);
}

TEST(StressCase, CornersAndObstacleStayFinite) {
  const nlohmann::json j = run_stress_case("corners-and-obstacles", 12);
  ASSERT_EQ(j.at("cases").size(), 1u);
  expect_case_entry(j.at("cases")[0], "corners-and-obstacles", 12, true);
}

TEST(StressCase, UnknownCaseNameIsAnInputErrorListingTheCases) {
  const ValidationCase* c = find_validation_case("stress");
  ASSERT_NE(c, nullptr);
  ValidateOptions o;
  o.values["case"] = "no-such-case";
  try {
    c->run(o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "--case");
    EXPECT_NE(e.allowed().find("crowd-one-cell"), std::string::npos) << e.allowed();
    EXPECT_NE(e.allowed().find("density-ratio-1000"), std::string::npos) << e.allowed();
  }
}

}  // namespace
}  // namespace bubbles
