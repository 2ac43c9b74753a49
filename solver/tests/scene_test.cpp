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

// profile = "solitary" (eq. 33) takes the wave's amplitude and the still depth instead of a speed.
TEST(Scene, ReadsASolitaryWaveInlet) {
  const auto s = parse_scene(kScene, "case.toml", {"boundary.0.kind=velocity", "boundary.0.profile=\"solitary\"",
                                                   "boundary.0.amplitude=0.2", "boundary.0.depth=0.5"});
  EXPECT_EQ(s.boundaries[0].opening.profile, OpeningSpec::Profile::solitary);
  EXPECT_DOUBLE_EQ(s.boundaries[0].opening.amplitude, 0.2);
  EXPECT_DOUBLE_EQ(s.boundaries[0].opening.depth, 0.5);
  const std::vector<std::string> solitary = {"boundary.0.kind=velocity", "boundary.0.profile=\"solitary\""};
  auto with = [&](std::vector<std::string> extra) {
    extra.insert(extra.begin(), solitary.begin(), solitary.end());
    return error_of(kScene, extra);
  };
  EXPECT_NE(with({"boundary.0.depth=0.5"}).find("'boundary.0.amplitude' is missing"), std::string::npos);
  EXPECT_NE(with({"boundary.0.amplitude=0.2", "boundary.0.depth=-1"}).find("'boundary.0.depth' = -1"), std::string::npos);
  EXPECT_NE(with({"boundary.0.amplitude=0.2", "boundary.0.depth=0.5", "boundary.0.speed=1"}).find("'boundary.0.speed' is not a key"),
            std::string::npos);
  EXPECT_NE(error_of(kScene, {"boundary.0.kind=velocity", "boundary.0.speed=1", "boundary.0.amplitude=0.2"})
                .find("'boundary.0.amplitude' is a key of profile = \"solitary\" only"),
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

// A pressure opening's condition (section 5.4): constant by default, so older scenes read the same.
TEST(Scene, ReadsPressureConditions) {
  using Condition = OpeningSpec::PressureCondition;
  const auto constant =
      parse_scene(kScene, "case.toml", {"boundary.0.kind=pressure", "boundary.0.pressure=12.5"});
  EXPECT_EQ(constant.boundaries[0].opening.condition, Condition::constant);
  EXPECT_DOUBLE_EQ(constant.boundaries[0].opening.pressure, 12.5);
  EXPECT_NE(constant.resolved_toml.find("condition = 'constant'"), std::string::npos)
      << constant.resolved_toml;

  const auto hydrostatic = parse_scene(
      kScene, "case.toml",
      {"boundary.0.kind=pressure", "boundary.0.condition=hydrostatic", "boundary.0.level=0.4"});
  EXPECT_EQ(hydrostatic.boundaries[0].opening.condition, Condition::hydrostatic);
  EXPECT_DOUBLE_EQ(hydrostatic.boundaries[0].opening.level, 0.4);

  const auto bernoulli = parse_scene(
      kScene, "case.toml", {"boundary.0.kind=pressure", "boundary.0.condition=bernoulli"});
  EXPECT_EQ(bernoulli.boundaries[0].opening.condition, Condition::bernoulli);

  const auto radiative = parse_scene(
      kScene, "case.toml",
      {"boundary.0.kind=pressure", "boundary.0.condition=radiative", "boundary.0.celerity=2.5"});
  EXPECT_EQ(radiative.boundaries[0].opening.condition, Condition::radiative);
  EXPECT_DOUBLE_EQ(radiative.boundaries[0].opening.celerity, 2.5);
  EXPECT_DOUBLE_EQ(radiative.boundaries[0].opening.pressure, 0.0);  // p_s^0, recorded
  const auto started = parse_scene(kScene, "case.toml",
                                   {"boundary.0.kind=pressure", "boundary.0.condition=radiative",
                                    "boundary.0.celerity=2", "boundary.0.pressure=-3"});
  EXPECT_DOUBLE_EQ(started.boundaries[0].opening.pressure, -3.0);
  for (const auto* s : {&constant, &hydrostatic, &bernoulli, &radiative}) {
    EXPECT_EQ(parse_scene(s->resolved_toml, "resolved.toml").resolved_toml, s->resolved_toml);
  }
}

TEST(Scene, NamesTheKeyAndValueOfABadPressureCondition) {
  const auto error = [](const std::vector<std::string>& keys) {
    std::vector<std::string> overrides = {"boundary.0.kind=pressure"};
    overrides.insert(overrides.end(), keys.begin(), keys.end());
    return error_of(kScene, overrides);
  };
  const auto expect_names = [](const std::string& message, const std::string& what) {
    EXPECT_NE(message.find("case.toml: "), std::string::npos) << message;
    EXPECT_NE(message.find(what), std::string::npos) << message;
  };
  expect_names(error({"boundary.0.condition=weir"}),
               "'boundary.0.condition' = \"weir\" is not a pressure condition");
  expect_names(error({"boundary.0.condition=3"}), "'boundary.0.condition' must be a string");
  expect_names(error({"boundary.0.condition=hydrostatic"}), "'boundary.0.level' is missing");
  expect_names(error({"boundary.0.condition=hydrostatic", "boundary.0.level=nan"}),
               "'boundary.0.level' = nan must be finite");
  expect_names(error({"boundary.0.condition=radiative"}), "'boundary.0.celerity' is missing");
  expect_names(error({"boundary.0.condition=radiative", "boundary.0.celerity=0"}),
               "'boundary.0.celerity' = 0 must be a positive number");
  expect_names(error({"boundary.0.condition=radiative", "boundary.0.celerity=-1.5"}),
               "'boundary.0.celerity' = -1.5 must be a positive number");
  expect_names(error({"boundary.0.condition=radiative", "boundary.0.celerity=inf"}),
               "'boundary.0.celerity' = inf must be a positive number");
  expect_names(error({"boundary.0.condition=radiative", "boundary.0.celerity=nan"}),
               "'boundary.0.celerity' = nan must be a positive number");
  expect_names(
      error({"boundary.0.condition=radiative", "boundary.0.celerity=1", "boundary.0.pressure=inf"}),
      "'boundary.0.pressure' = inf must be finite");
  // A key of another condition: named with its value and the condition it belongs to.
  expect_names(error({"boundary.0.celerity=2"}),
               "'boundary.0.celerity' = 2 is a key of condition = \"radiative\", not of condition "
               "= \"constant\"");
  expect_names(error({"boundary.0.level=0.3"}),
               "'boundary.0.level' = 0.3 is a key of condition = \"hydrostatic\"");
  expect_names(
      error({"boundary.0.condition=hydrostatic", "boundary.0.level=1", "boundary.0.pressure=5"}),
      "'boundary.0.pressure' = 5 is a key of condition");
  expect_names(
      error({"boundary.0.condition=hydrostatic", "boundary.0.level=1", "boundary.0.celerity=5"}),
      "'boundary.0.celerity' = 5 is a key of condition = \"radiative\"");
  expect_names(error({"boundary.0.condition=bernoulli", "boundary.0.pressure=0"}),
               "'boundary.0.pressure' = 0 is a key of condition");
  expect_names(error({"boundary.0.condition=bernoulli", "boundary.0.level=0"}),
               "'boundary.0.level' = 0 is a key of condition");
  expect_names(
      error({"boundary.0.condition=radiative", "boundary.0.celerity=1", "boundary.0.level=0"}),
      "'boundary.0.level' = 0 is a key of condition");
  // condition belongs to pressure openings only: finish() rejects it elsewhere.
  expect_names(error_of(kScene, {"boundary.0.condition=constant"}),
               "unknown key 'boundary.0.condition'");
  expect_names(
      error_of(kScene, {"boundary.0.kind=velocity", "boundary.0.speed=1", "boundary.0.celerity=1"}),
      "unknown key 'boundary.0.celerity'");
}

}  // namespace
}  // namespace sluice
