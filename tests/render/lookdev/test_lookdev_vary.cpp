// --vary parsing, the lookdev keys and ranges, and the variant product.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include <unistd.h>

#include "render/lookdev/lookdev.h"
#include "sim/core/error.h"

namespace bubbles::render {
namespace {

// The InputError message of `f`, or "" if it does not throw one.
template <class F>
std::string input_error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ParseVary, SplitsKeyAndTrimmedValues) {
  const LookdevVary v = parse_vary("ior=1.2,1.333, 1.5");
  EXPECT_EQ(v.key, "ior");
  EXPECT_EQ(v.values, (std::vector<std::string>{"1.2", "1.333", "1.5"}));
}

TEST(ParseVary, RejectsTextWithoutEquals) {
  const std::string m = input_error_of([] { parse_vary("ior"); });
  EXPECT_NE(m.find("--vary"), std::string::npos) << m;
  EXPECT_NE(m.find("no '='"), std::string::npos) << m;
}

TEST(ParseVary, RejectsEmptyValueList) {
  const std::string m = input_error_of([] { parse_vary("exposure="); });
  EXPECT_NE(m.find("no values"), std::string::npos) << m;
  EXPECT_NE(m.find("exposure"), std::string::npos) << m;
}

TEST(ParseVary, RejectsEmptyValueNamingItsPosition) {
  const std::string m = input_error_of([] { parse_vary("exposure=0,,1"); });
  EXPECT_NE(m.find("empty value (value 2)"), std::string::npos) << m;
  EXPECT_NE(input_error_of([] { parse_vary("exposure=0,1,"); }).find("empty value (value 3)"), std::string::npos);
}

TEST(ParseVary, RejectsMissingKey) {
  EXPECT_NE(input_error_of([] { parse_vary("=1,2"); }).find("no key"), std::string::npos);
}

TEST(ParseVary, UnknownKeySuggestsTheClosestKnownKey) {
  const std::string m = input_error_of([] { parse_vary("iro=1.2"); });
  EXPECT_NE(m.find("unknown key 'iro'"), std::string::npos) << m;
  EXPECT_NE(m.find("did you mean 'ior'"), std::string::npos) << m;
  const std::string m2 = input_error_of([] { parse_vary("bubble_raduis_scale=1,2"); });
  EXPECT_NE(m2.find("did you mean 'bubble_radius_scale'"), std::string::npos) << m2;
  // The allowed list names every key.
  for (const auto& [k, help] : lookdev_keys()) EXPECT_NE(m.find(k), std::string::npos) << k;
}

TEST(ParseVary, UnknownKeyFarFromEveryKeyHasNoSuggestion) {
  const std::string m = input_error_of([] { parse_vary("qqqqqqqqqq=1"); });
  EXPECT_NE(m.find("unknown key"), std::string::npos) << m;
  EXPECT_EQ(m.find("did you mean"), std::string::npos) << m;
}

TEST(ParseVary, RejectsOutOfRangeValueBeforeRendering) {
  const std::string m = input_error_of([] { parse_vary("roughness=0.5,2"); });
  EXPECT_NE(m.find("roughness"), std::string::npos) << m;
  EXPECT_NE(m.find("'2'"), std::string::npos) << m;
  EXPECT_NE(m.find("[0, 1]"), std::string::npos) << m;
}

TEST(ParseVary, RejectsRepeatedValue) {
  EXPECT_NE(input_error_of([] { parse_vary("spp=4,8,4"); }).find("'4' twice"), std::string::npos);
}

TEST(CheckVaryKeysUnique, RejectsSameKeyInTwoFlags) {
  const std::vector<LookdevVary> vary = {parse_vary("ior=1.3,1.4"), parse_vary("spp=2"), parse_vary("ior=1.5")};
  const std::string m = input_error_of([&] { check_vary_keys_unique(vary); });
  EXPECT_NE(m.find("'ior'"), std::string::npos) << m;
  EXPECT_NE(m.find("more than one"), std::string::npos) << m;
  EXPECT_NO_THROW(check_vary_keys_unique({parse_vary("ior=1.3"), parse_vary("spp=2")}));
}

TEST(LookdevKeys, ListsEveryKeyTheIssueNames) {
  std::set<std::string> keys;
  for (const auto& [k, help] : lookdev_keys()) {
    keys.insert(k);
    EXPECT_FALSE(help.empty()) << k;
  }
  for (const char* k : {"ior", "bubble_ior", "absorption_scale", "roughness", "bubble_roughness", "environment",
                        "env_intensity", "env_rotation", "exposure", "bubble_radius_scale", "spp", "max_depth"})
    EXPECT_EQ(keys.count(k), 1u) << k;
}

TEST(ApplyLookdevValue, SetsTheNamedField) {
  RenderSettings s;
  apply_lookdev_value(s, "absorption_scale", "2.5");
  apply_lookdev_value(s, "roughness", "0.1");
  apply_lookdev_value(s, "bubble_roughness", "0.2");
  apply_lookdev_value(s, "env_intensity", "3");
  apply_lookdev_value(s, "env_rotation", "-90");
  apply_lookdev_value(s, "exposure", "-1.5");
  apply_lookdev_value(s, "bubble_radius_scale", "2");
  apply_lookdev_value(s, "spp", "64");
  apply_lookdev_value(s, "max_depth", "5");
  EXPECT_EQ(s.water.absorption_scale, 2.5f);
  EXPECT_EQ(s.water.roughness, 0.1f);
  EXPECT_EQ(s.water.bubble_roughness, 0.2f);
  EXPECT_EQ(s.environment.intensity, 3.0f);
  EXPECT_EQ(s.environment.rotation_deg, -90.0f);
  EXPECT_EQ(s.exposure, -1.5f);
  EXPECT_EQ(s.bubble_radius_scale, 2.0f);
  EXPECT_EQ(s.spp, 64);
  EXPECT_EQ(s.max_depth, 5);
}

// Each numeric key: both ends of its documented range accepted, just outside rejected
// with a message naming key, value and range.
TEST(ApplyLookdevValue, AcceptsRangeEndsAndRejectsJustOutside) {
  struct Case {
    const char* key;
    const char *lo_ok, *hi_ok, *lo_bad, *hi_bad, *range;
  };
  const Case cases[] = {
      {"ior", "1", "3", "0.999", "3.001", "[1, 3]"},
      {"bubble_ior", "1", "3", "0.5", "3.5", "[1, 3]"},
      {"absorption_scale", "0", "1000", "-0.001", "1000.5", "[0, 1000]"},
      {"roughness", "0", "1", "-0.1", "1.1", "[0, 1]"},
      {"bubble_roughness", "0", "1", "-0.1", "1.01", "[0, 1]"},
      {"env_intensity", "0", "1000", "-1", "1001", "[0, 1000]"},
      {"env_rotation", "-360", "360", "-361", "360.5", "[-360, 360]"},
      {"exposure", "-20", "20", "-20.5", "21", "[-20, 20]"},
      {"bubble_radius_scale", "0.001", "10", "0", "10.1", "(0, 10]"},
      {"spp", "1", "65536", "0", "65537", "integer in [1, 65536]"},
      {"max_depth", "1", "1024", "0", "1025", "integer in [1, 1024]"},
  };
  for (const Case& c : cases) {
    RenderSettings s;
    EXPECT_NO_THROW(apply_lookdev_value(s, c.key, c.lo_ok)) << c.key;
    EXPECT_NO_THROW(apply_lookdev_value(s, c.key, c.hi_ok)) << c.key;
    for (const char* bad : {c.lo_bad, c.hi_bad}) {
      const std::string m = input_error_of([&] { apply_lookdev_value(s, c.key, bad); });
      EXPECT_NE(m.find(c.key), std::string::npos) << m;
      EXPECT_NE(m.find(std::string("'") + bad + "'"), std::string::npos) << m;
      EXPECT_NE(m.find(c.range), std::string::npos) << m;
    }
  }
}

TEST(ApplyLookdevValue, RejectsTextThatIsNotAFiniteNumber) {
  RenderSettings s;
  for (const char* bad : {"abc", "1.5x", "nan", "inf", "", "1,5"})
    EXPECT_NE(input_error_of([&] { apply_lookdev_value(s, "exposure", bad); }).find("not a finite number"),
              std::string::npos)
        << bad;
  EXPECT_NE(input_error_of([&] { apply_lookdev_value(s, "spp", "2.5"); }).find("not an integer"), std::string::npos);
}

TEST(ApplyLookdevValue, EnvironmentAcceptsSkyUniformAndAnExistingHdr) {
  RenderSettings s;
  apply_lookdev_value(s, "environment", "uniform");
  EXPECT_EQ(s.environment.kind, EnvironmentSettings::Kind::Uniform);
  apply_lookdev_value(s, "environment", "sky");
  EXPECT_EQ(s.environment.kind, EnvironmentSettings::Kind::Sky);

  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                     ("bubbles_lookdev_env_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string hdr = (dir / "studio.hdr").string();
  std::ofstream(hdr) << "#?RADIANCE\n";
  apply_lookdev_value(s, "environment", hdr);
  EXPECT_EQ(s.environment.kind, EnvironmentSettings::Kind::Hdr);
  EXPECT_EQ(s.environment.hdr_path, hdr);

  const std::string missing = (dir / "missing.hdr").string();
  const std::string m = input_error_of([&] { apply_lookdev_value(s, "environment", missing); });
  EXPECT_NE(m.find("does not exist"), std::string::npos) << m;
  EXPECT_NE(m.find(missing), std::string::npos) << m;
  EXPECT_NE(input_error_of([&] { apply_lookdev_value(s, "environment", "studio.png"); }).find("sky | uniform"),
            std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(ApplyLookdevValue, BubbleWallsFollowIorOnlyWhenTheyMatched) {
  RenderSettings s;  // defaults: ior == bubble_ior == 1.333
  apply_lookdev_value(s, "ior", "1.5");
  EXPECT_EQ(s.water.ior, 1.5f);
  EXPECT_EQ(s.water.bubble_ior, 1.5f);
  apply_lookdev_value(s, "bubble_ior", "1.2");
  apply_lookdev_value(s, "ior", "1.4");
  EXPECT_EQ(s.water.ior, 1.4f);
  EXPECT_EQ(s.water.bubble_ior, 1.2f);
}

TEST(ApplyLookdevVariant, AppliesIorBeforeBubbleIorWhateverTheFlagOrder) {
  RenderSettings s;
  apply_lookdev_variant(s, {{"bubble_ior", "1.333"}, {"ior", "1.6"}});
  EXPECT_EQ(s.water.ior, 1.6f);
  EXPECT_EQ(s.water.bubble_ior, 1.333f);
}

TEST(LookdevVariants, CartesianProductFirstFlagSlowest) {
  const std::vector<LookdevVary> vary = {{"ior", {"1.2", "1.4"}}, {"spp", {"1", "2", "3"}}, {"exposure", {"0", "1"}}};
  const std::vector<LookdevVariant> got = lookdev_variants(vary);
  // Oracle: nested loops, first flag outermost.
  std::vector<LookdevVariant> want;
  for (const auto& a : vary[0].values)
    for (const auto& b : vary[1].values)
      for (const auto& c : vary[2].values) want.push_back({{"ior", a}, {"spp", b}, {"exposure", c}});
  ASSERT_EQ(got.size(), 12u);
  EXPECT_EQ(got, want);
}

TEST(LookdevVariants, NoFlagsGiveOneBaseVariant) {
  const auto v = lookdev_variants({});
  ASSERT_EQ(v.size(), 1u);
  EXPECT_TRUE(v[0].empty());
  EXPECT_EQ(lookdev_label(v[0]), "base");
}

TEST(LookdevVariants, RejectsMoreThanThreeDigitsOfVariants) {
  const LookdevVary ten{"spp", {"1", "2", "3", "4", "5", "6", "7", "8", "9", "10"}};
  EXPECT_EQ(lookdev_variants({ten, {"max_depth", ten.values}}).size(), 100u);
  const std::string m = input_error_of([&] { lookdev_variants({ten, {"max_depth", ten.values}, {"seed", ten.values}}); });
  EXPECT_NE(m.find("999"), std::string::npos) << m;
}

TEST(LookdevNames, LabelsAndFileNames) {
  EXPECT_EQ(lookdev_label({{"ior", "1.5"}, {"exposure", "-1"}}), "ior=1.5, exposure=-1");
  EXPECT_EQ(lookdev_image_name(0), "lookdev_001.png");
  EXPECT_EQ(lookdev_image_name(41), "lookdev_042.png");
  EXPECT_EQ(lookdev_image_name(998), "lookdev_999.png");
}

}  // namespace
}  // namespace bubbles::render
