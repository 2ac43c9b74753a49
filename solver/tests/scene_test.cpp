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
  EXPECT_FALSE(radiative.boundaries[0].opening.radiative_about_level);  // the paper's form
  const auto about_level = parse_scene(kScene, "case.toml",
                                       {"boundary.0.kind=pressure", "boundary.0.condition=radiative",
                                        "boundary.0.celerity=2", "boundary.0.level=0.5"});
  EXPECT_TRUE(about_level.boundaries[0].opening.radiative_about_level);
  EXPECT_DOUBLE_EQ(about_level.boundaries[0].opening.level, 0.5);
  for (const auto* s : {&constant, &hydrostatic, &bernoulli, &radiative, &about_level}) {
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
  expect_names(error({"boundary.0.condition=characteristic", "boundary.0.level=0.5"}),
               "'boundary.0.level' = 0.5 is a key of condition = \"hydrostatic\"");
  expect_names(error({"boundary.0.condition=characteristic", "boundary.0.pressure=1"}),
               "'boundary.0.pressure' = 1 is a key of condition");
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
  // A radiative opening takes an optional still-water level (issue 11), finite like the hydrostatic one's.
  expect_names(
      error({"boundary.0.condition=radiative", "boundary.0.celerity=1", "boundary.0.level=nan"}),
      "'boundary.0.level' = nan must be finite");
  // condition belongs to pressure openings only: finish() rejects it elsewhere.
  expect_names(error_of(kScene, {"boundary.0.condition=constant"}),
               "unknown key 'boundary.0.condition'");
  expect_names(
      error_of(kScene, {"boundary.0.kind=velocity", "boundary.0.speed=1", "boundary.0.celerity=1"}),
      "unknown key 'boundary.0.celerity'");
}

// Issue 17: input that used to abort, overflow, run silently or exit 1 is an InputError naming
// the file, the key and the value.
const std::string kFlowScene = kScene + "[fluid_properties]\nnu = 1e-3\n[time]\nend = 1.0\n";

std::string probe(const std::string& name) {
  return "[[probe]]\nname = \"" + name + "\"\nat = [0.5, 0.5]\n";
}

TEST(Scene, RefusesMalformedOverrides) {
  const auto has = [](const std::string& error, const std::string& part) {
    return error.find(part) != std::string::npos;
  };
  EXPECT_TRUE(
      has(error_of(kScene, {"boundary.x.name=a"}), "'x' is not an index of the array 'boundary'"));
  EXPECT_TRUE(has(error_of(kScene, {"boundary.0x0.name=a"}), "'0x0' is not an index"));
  EXPECT_TRUE(has(error_of(kScene, {"boundary.7.name=a"}),
                  "index 7 is out of range (the array has 1 entries)"));
  EXPECT_TRUE(has(error_of(kScene, {"boundary.99999999999999999999.name=a"}), "is out of range"));
  EXPECT_TRUE(has(error_of(kScene, {"numerics.dr=0.1\nbogus=1"}), "the value must be on one line"));
  EXPECT_TRUE(has(error_of(kScene, {"\xff=1"}), "key '\\xff' is not a bare key"));
  EXPECT_TRUE(has(error_of(kScene, {"numerics..dr=1"}), "key '' is not a bare key"));
  EXPECT_TRUE(has(error_of(kScene, {"=1"}), "must read key.path=value"));
  EXPECT_TRUE(has(error_of(kScene, {"title.x=1"}), "does not name a key of a table"));
}

TEST(Scene, RefusesKeysNestedTooDeepBeforeParsing) {
  std::string deep = "[";
  for (int i = 0; i < 32000; ++i) deep += i ? ".a" : "a";
  deep += "]\nx = 1\n";
  const std::string error = error_of(kScene + deep);
  EXPECT_NE(error.find("case.toml:16: keys nested 32000 levels deep (at most 32)"),
            std::string::npos)
      << error;
  std::string dotted = "x";
  for (int i = 0; i < 40; ++i) dotted += ".a";
  EXPECT_NE(error_of(kScene + dotted + " = 1\n").find("nested 41 levels"), std::string::npos);
  // Dots inside strings and comments are not keys.
  const std::string dots(200, '.');
  EXPECT_EQ(error_of("# " + dots + "\n" + kScene + "[time]\n", {}).find("nested"),
            std::string::npos);
  EXPECT_EQ(error_of(kScene, {"title=\"" + dots + "\""}), "");
}

TEST(Scene, IntegersAreCheckedBeforeNarrowing) {
  EXPECT_NE(error_of(kScene, {"dimension=4294967298"}).find("'dimension' = 4294967298"),
            std::string::npos);
  EXPECT_NE(error_of(kFlowScene, {"pressure.max_iterations=4294967297"})
                .find("'pressure.max_iterations' = 4294967297 must lie in [1, "),
            std::string::npos);
  EXPECT_NE(
      error_of(kFlowScene, {"output.sort_interval=-4294967295"}).find("'output.sort_interval'"),
      std::string::npos);
  const std::string line =
      "[[probe]]\nname = \"l\"\nkind = \"line\"\nfrom = [0, 0]\nto = [1, 1]\nn_points = "
      "1000000000\n";
  EXPECT_NE(
      error_of(kFlowScene + line).find("'probe.0.n_points' = 1000000000 must lie in [2, 100000]"),
      std::string::npos);
}

TEST(Scene, RefusesNonFiniteCoefficientsAndLevels) {
  EXPECT_NE(error_of(kFlowScene, {"initial.hydrostatic_level=nan"})
                .find("'initial.hydrostatic_level' = nan must be finite"),
            std::string::npos);
  EXPECT_NE(error_of(kScene, {"operator_check.field=quadratic", "operator_check.cxy=nan"})
                .find("'operator_check.cxy' = nan"),
            std::string::npos);
  EXPECT_NE(error_of(kScene, {"operator_check.field=linear", "operator_check.gradient=[1, 1]",
                              "operator_check.constant=inf"})
                .find("'operator_check.constant' = inf"),
            std::string::npos);
}

TEST(Scene, ProbeNamesAreFileNamesInsideTheOutputFolder) {
  for (const char* bad : {"../../x", "/tmp/x", "a/b", "..", ".hidden", "", "a b", "tab\there"}) {
    EXPECT_NE(error_of(kFlowScene + probe(bad)).find("'probe.0.name'"), std::string::npos) << bad;
  }
  EXPECT_EQ(error_of(kFlowScene + probe("gauge_1.5-m")), "");
  EXPECT_NE(error_of(kFlowScene + probe("g") + probe("g"))
                .find("'probe.1.name' = \"g\" is the name of another probe"),
            std::string::npos);
}

TEST(Scene, BoundaryNamesFitACsvHeader) {
  for (const char* bad : {"\"in,let\"", "\"in\\nlet\"", "\"in\\\"let\"", "\"\""}) {
    EXPECT_NE(error_of(kScene, {std::string("boundary.0.name=") + bad}).find("'boundary.0.name'"),
              std::string::npos)
        << bad;
  }
}

TEST(Scene, RefusesNonsensePhysics) {
  EXPECT_NE(error_of(kScene, {"boundary.0.kind=velocity", "boundary.0.profile=\"solitary\"",
                              "boundary.0.amplitude=0.6", "boundary.0.depth=0.5"})
                .find("'boundary.0.amplitude' = 0.6 must be less than depth = 0.5"),
            std::string::npos);
  EXPECT_NE(error_of(kFlowScene, {"pressure.free_surface_threshold=1e9"})
                .find("'pressure.free_surface_threshold' = 1000000000 must be below 2"),
            std::string::npos);
  EXPECT_NE(error_of(kScene, {"fluid.0.box.max=[1, 1e-12]"})
                .find("'fluid.0' ('water') encloses 1e-12 m^2, less than half a lattice cell"),
            std::string::npos);
}

// Beyond 1e8 dr from the origin, x + dr loses dr's digits (at 1e17 m the fill never ends).
TEST(Scene, RefusesCoordinatesThatCannotResolveDr) {
  EXPECT_NE(error_of(kScene, {"numerics.dr=1e-300"})
                .find("'boundary.0' has the point (1, 0), 1e+300 dr from the origin"),
            std::string::npos);
  EXPECT_NE(
      error_of(kScene, {"fluid.0.box.min=[1e17, 0]", "fluid.0.box.max=[1.00000000000001e17, 1]"})
          .find("'fluid.0' has the point"),
      std::string::npos);
}

TEST(Scene, FluidAndProbesMustReachIntoTheBoundariesBox) {
  EXPECT_NE(error_of(kScene, {"fluid.0.box.min=[2, 2]", "fluid.0.box.max=[3, 3]"})
                .find("'fluid.0' ('water') lies outside the boundaries' box [0, 1] x [0, 1]"),
            std::string::npos);
  const std::string outside = "[[probe]]\nname = \"far\"\nat = [5.0, 0.5]\n";
  EXPECT_NE(error_of(kFlowScene + outside)
                .find("'probe.0.at' = (5, 0.5) lies outside the boundaries' box"),
            std::string::npos);
  const std::string line =
      "[[probe]]\nname = \"l\"\nkind = \"line\"\nfrom = [0.5, 0.5]\nto = [0.5, 1.5]\n";
  EXPECT_NE(error_of(kFlowScene + line).find("'probe.0.to' = (0.5, 1.5)"), std::string::npos);
}

TEST(Scene, ReadsElevationGauges) {
  const std::string gauges =
      "[[probe]]\nname = \"eta\"\nkind = \"elevation\"\nx = [0.25, 1, 0.75]\n";
  const Scene scene = parse_scene(kFlowScene + gauges, "case.toml");
  ASSERT_EQ(scene.flow->probes.size(), 1u);
  EXPECT_EQ(scene.flow->probes[0].kind, ProbeSpec::Kind::elevation);
  EXPECT_EQ(scene.flow->probes[0].x, (std::vector<double>{0.25, 1.0, 0.75}));
  EXPECT_NE(error_of(kFlowScene + gauges, {"probe.0.x=[0.5, 1.5]"})
                .find("'probe.0.x[1]' = 1.5 lies outside the boundaries' box [0, 1] x [0, 1]"),
            std::string::npos);
  EXPECT_NE(
      error_of(kFlowScene + gauges, {"probe.0.x=[]"}).find("'probe.0.x' must list at least one"),
      std::string::npos);
  EXPECT_NE(error_of(kFlowScene + gauges, {"probe.0.x=[0.5, \"a\"]"})
                .find("'probe.0.x' must be an array of numbers"),
            std::string::npos);
  EXPECT_NE(error_of(kFlowScene + gauges + "field = \"velocity\"\n").find("'probe.0.field'"),
            std::string::npos);
  EXPECT_NE(error_of(kFlowScene + "[[probe]]\nname = \"eta\"\nkind = \"elevation\"\n")
                .find("'probe.0.x' is missing"),
            std::string::npos);
}

}  // namespace
}  // namespace sluice
