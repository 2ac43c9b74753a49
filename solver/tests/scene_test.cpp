// Scene reading: defaults recorded, overrides applied, and every kind of bad input named.
#include "scene.hpp"

#include <gtest/gtest.h>

#include "input_error.hpp"

namespace sluice {
namespace {

const std::string kScene = R"(
title = "box"
[numerics]
dr = 0.05
[[boundary]]
name = "walls"
shape = "box"
min = [0, 0]
max = [1, 1]
[[fluid]]
name = "water"
box = { min = [0, 0], max = [1, 1] }
[operator_check]
field = "sin_cos"
wavenumber = [2.0, 3]
)";

std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    parse_scene(text, "case.toml", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Scene, ReadsAndRecordsDefaults) {
  const auto s = parse_scene(kScene, "case.toml");
  EXPECT_DOUBLE_EQ(s.numerics.dr, 0.05);
  EXPECT_DOUBLE_EQ(s.numerics.h_over_dr, 2.0);
  ASSERT_EQ(s.boundaries.size(), 1u);
  EXPECT_EQ(s.boundaries[0].points.size(), 4u);
  EXPECT_NE(s.resolved_toml.find("h_over_dr = 2"), std::string::npos) << s.resolved_toml;
  EXPECT_NE(s.resolved_toml.find("perturbation = 0"), std::string::npos) << s.resolved_toml;
  // The resolved scene reads back to the same scene.
  const auto again = parse_scene(s.resolved_toml, "resolved.toml");
  EXPECT_EQ(again.resolved_toml, s.resolved_toml);
}

TEST(Scene, AppliesOverrides) {
  const auto s = parse_scene(kScene, "case.toml", {"numerics.dr=0.02", "numerics.h_over_dr=3", "boundary.0.name=outer"});
  EXPECT_DOUBLE_EQ(s.numerics.dr, 0.02);
  EXPECT_DOUBLE_EQ(s.numerics.h_over_dr, 3.0);
  EXPECT_EQ(s.boundaries[0].name, "outer");
}

// An opening's speed may be a time table: linear between its entries, the end values outside.
TEST(Scene, ReadsASpeedTimeTable) {
  const auto s = parse_scene(kScene, "case.toml", {"boundary.0.kind=velocity", "boundary.0.speed=[[0.0, 0.0], [0.5, 2.0], [1, 1]]"});
  const OpeningSpec& o = s.boundaries[0].opening;
  ASSERT_EQ(o.speed_table.size(), 3u);
  EXPECT_DOUBLE_EQ(o.speed_at(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(o.speed_at(0.25), 1.0);
  EXPECT_DOUBLE_EQ(o.speed_at(0.5), 2.0);
  EXPECT_DOUBLE_EQ(o.speed_at(0.75), 1.5);
  EXPECT_DOUBLE_EQ(o.speed_at(7.0), 1.0);
  const auto constant = parse_scene(kScene, "case.toml", {"boundary.0.kind=velocity", "boundary.0.speed=1.5"});
  EXPECT_DOUBLE_EQ(constant.boundaries[0].opening.speed_at(3.0), 1.5);
  EXPECT_NE(error_of(kScene, {"boundary.0.kind=velocity", "boundary.0.speed=[[0.0, 1.0], [0.0, 2.0]]"}).find("times must increase"),
            std::string::npos);
  EXPECT_NE(error_of(kScene, {"boundary.0.kind=velocity", "boundary.0.speed=[]"}).find("'boundary.0.speed' is an empty time table"),
            std::string::npos);
  EXPECT_NE(error_of(kScene, {"boundary.0.kind=velocity", "boundary.0.speed=[[0.0, 1.0, 3.0]]"}).find("'boundary.0.speed[0]'"),
            std::string::npos);
}

TEST(Scene, NamesTheKeyOfBadInput) {
  EXPECT_NE(error_of(kScene, {"numerics.dx=0.1"}).find("unknown key 'numerics.dx'"), std::string::npos);
  EXPECT_NE(error_of(kScene, {"numerics.dr=-1"}).find("'numerics.dr' = -1"), std::string::npos);
  EXPECT_NE(error_of(kScene, {"numerics.dr=\"a\""}).find("'numerics.dr' must be a number"), std::string::npos);
  EXPECT_NE(error_of(kScene, {"boundary.0.shape=circle"}).find("'boundary.0.shape'"), std::string::npos);
  EXPECT_NE(error_of(kScene, {"operator_check.field=cubic"}).find("'operator_check.field'"), std::string::npos);
  EXPECT_NE(error_of("[numerics]\ndr = 0.1\n").find("'boundary' is missing"), std::string::npos);
  EXPECT_NE(error_of(kScene, {"boundary.0.kind=door"}).find("'boundary.0.kind' = \"door\""), std::string::npos);
  EXPECT_NE(error_of(kScene, {"boundary.0.kind=velocity"}).find("'boundary.0.speed' is missing"), std::string::npos);
  EXPECT_NE(error_of(kScene, {"boundary.0.kind=velocity", "boundary.0.speed=1", "boundary.0.profile=cubic"})
                .find("'boundary.0.profile'"), std::string::npos);
  const auto malformed = error_of("[numerics\ndr = 1");
  EXPECT_NE(malformed.find("case.toml:1"), std::string::npos) << malformed;
  EXPECT_NE(malformed.find("malformed TOML"), std::string::npos) << malformed;
}

}  // namespace
}  // namespace sluice
