// The scene key table (scene_keys.hpp) against the scene reader: the reader reads every key of
// the table (scenes that set all of them parse, and an unknown key is an error), reads no key
// outside it (the reader throws std::logic_error for one), fills in the defaults the table
// states, and the README's key table is the generated one.
#include "scene_keys.hpp"

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "linear_solver_options.hpp"
#include "scene.hpp"
#include "test_scenes.hpp"

namespace sluice {
namespace {

// Every leaf and table of a TOML table by its full path ("boundary.0.name"); arrays of tables
// open into their entries, other arrays are leaves.
void flatten(const toml::table& table, const std::string& prefix,
             std::map<std::string, const toml::node*>& out) {
  for (auto&& [key, node] : table) {
    const std::string path =
        prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
    out[path] = &node;
    if (const auto* t = node.as_table()) {
      flatten(*t, path, out);
    } else if (node.is_array_of_tables()) {
      const auto& array = *node.as_array();
      for (std::size_t i = 0; i < array.size(); ++i) {
        flatten(*array.get(i)->as_table(), path + "." + std::to_string(i), out);
      }
    }
  }
}

std::string text_of(const toml::node& node) {
  std::ostringstream out;
  node.visit([&](auto&& v) { out << v; });
  return out.str();
}

// Scenes that together set every key of the table.
const std::string kCommon = R"(
title = "keys"
dimension = 2
[numerics]
dr = 0.1
h_over_dr = 2.0
[lattice]
origin = [0.0, 0.0]
perturbation = 0.1
seed = 3
[[fluid]]
name = "water"
box = { min = [0.0, 0.0], max = [1.0, 0.5] }
)";

const std::string kFlowTables = R"(
[fluid_properties]
rho = 1000.0
nu = 0.01
gravity = [0.0, -9.81]
[time]
end = 0.1
cfl = 0.2
viscous = 0.125
force = 0.25
dt_max = 0.01
viscous_step = "explicit"
[pressure]
solver = "bicgstab"
preconditioner = "jacobi"
tolerance = 1e-8
max_iterations = 100
amg_setup_reuse = 4
amg_refresh_ratio = 2.5
amg_min_rows = 1000
gradient = "G-"
consistent_laplacian = true
inflow_neumann = true
dry_vertex_concentration = 0.75
free_surface_threshold = 1.5
warm_start = true
[shifting]
coefficient = 2.0
surface = "frozen"
[velocity_filter]
coefficient = 0.1
region = "everywhere"
[output]
interval = 0.05
checkpoint_interval = 0.0
checkpoint_wall_time = 60.0
probe_every_step = false
fields = ["velocity", "volume"]
sort_interval = 10
[initial]
velocity = [0.0, 0.0]
hydrostatic_level = 0.5
[physical_bounds]
speed = 10.0
elevation = 2.0
[[probe]]
name = "p"
kind = "point"
field = "pressure"
at = [0.5, 0.2]
[[probe]]
name = "l"
kind = "line"
from = [0.1, 0.1]
to = [0.9, 0.1]
n_points = 5
[[probe]]
name = "gauges"
kind = "elevation"
x = [0.25, 0.75]
)";

const std::string kTank = R"(
[[boundary]]
name = "tank"
kind = "wall"
shape = "box"
min = [0.0, 0.0]
max = [1.0, 1.0]
refine = true
)";

const std::string kOpen = R"(
[[boundary]]
name = "bottom"
shape = "polyline"
points = [[0.0, 0.0], [1.0, 0.0]]
closed = false
[[boundary]]
name = "outlet"
kind = "pressure"
%OUTLET%
points = [[1.0, 0.0], [1.0, 1.0]]
[[boundary]]
name = "top"
points = [[1.0, 1.0], [0.0, 1.0]]
velocity = [0.5, 0.0]
[[boundary]]
name = "inlet"
kind = "velocity"
%INLET%
points = [[0.0, 1.0], [0.0, 0.0]]
)";

std::string replace(std::string text, const std::string& what, const std::string& with) {
  text.replace(text.find(what), what.size(), with);
  return text;
}

std::string open_scene(const std::string& outlet, const std::string& inlet) {
  return kCommon + replace(replace(kOpen, "%OUTLET%", outlet), "%INLET%", inlet) + kFlowTables;
}

const std::string kPeriodic = R"(
[periodic]
x = [0.0, 1.0]
[[boundary]]
name = "bottom"
points = [[0.0, 0.0], [1.0, 0.0]]
[[boundary]]
name = "top"
points = [[1.0, 1.0], [0.0, 1.0]]
)";

// Temperature: a Dirichlet wall, a wall of imposed flux and an inlet's temperature.
const std::string kThermal = R"(
[periodic]
x = [0.0, 1.0]
[[boundary]]
name = "bottom"
temperature = 1.0
points = [[0.0, 0.0], [1.0, 0.0]]
[[boundary]]
name = "top"
heat_flux = 0.5
points = [[1.0, 1.0], [0.0, 1.0]]
[temperature]
diffusivity = 1e-3
initial = 0.5
reference = 0.5
expansion = 2e-4
mean_gradient = [0.1, 0.0]
[turbulence]
model = "k-epsilon"
c_mu = 0.09
c_eps1 = 1.44
c_eps2 = 1.92
sigma_k = 1.0
sigma_eps = 1.3
kappa = 0.41
c_r = 5.2
k_min = 1e-12
epsilon_min = 1e-12
initial_k = 1e-4
initial_epsilon = 1e-5
log_law_u_star = 0.05
log_law_depth = 0.5
)";

std::vector<std::string> scenes_setting_every_key() {
  return {
      kCommon + kThermal + kFlowTables,
      kCommon + kTank + kFlowTables,
      open_scene("condition = \"constant\"\npressure = 0.0",
                 "profile = \"uniform\"\nspeed = [[0.0, 0.0], [1.0, 1.0]]"),
      open_scene("condition = \"hydrostatic\"\nlevel = 0.8",
                 "profile = \"solitary\"\namplitude = 0.1\ndepth = 0.5"),
      open_scene("condition = \"radiative\"\ncelerity = 1.0\npressure = 0.0",
                 "profile = \"parabolic\"\nspeed = 1.0"),
      open_scene("condition = \"characteristic\"\ndownstream_depth = 0.5",
                 "profile = \"parabolic\"\nspeed = 1.0"),
      kCommon + kPeriodic +
          "[operator_check]\nfield = \"linear\"\ngradient = [1.0, 2.0]\nconstant = 0.5\n",
      kCommon + kPeriodic +
          "[operator_check]\nfield = \"quadratic\"\ncxx = 1.0\ncxy = 2.0\ncyy = 3.0\ncx = 4.0\ncy "
          "= 5.0\nc0 = 6.0\n",
      kCommon + kPeriodic +
          "[operator_check]\nfield = \"sin_cos\"\nwavenumber = [1.0, 2.0]\nphase = [0.5, 0.0]\n",
      R"(
[numerics]
dr = 0.1
[[boundary]]
name = "tank"
shape = "box"
min = [0.0, 0.0]
max = [1.0, 1.0]
[[fluid]]
name = "water"
polygon = [[0.1, 0.1], [0.9, 0.1], [0.9, 0.5], [0.1, 0.5]]
)",
  };
}

TEST(SceneKeys, PatternsNameArrayEntriesWithBrackets) {
  EXPECT_EQ(scene_key_pattern("boundary.3.name"), "boundary[].name");
  EXPECT_EQ(scene_key_pattern("fluid.0.box.min"), "fluid[].box.min");
  EXPECT_EQ(scene_key_pattern("numerics.dr"), "numerics.dr");
  EXPECT_EQ(scene_key_pattern("title"), "title");
}

TEST(SceneKeys, TableHasOneEntryPerKeyWithTypeDefaultAndMeaning) {
  std::set<std::string> seen;
  for (const auto& key : scene_keys()) {
    EXPECT_TRUE(seen.insert(std::string(key.pattern)).second) << key.pattern;
    EXPECT_FALSE(key.type.empty()) << key.pattern;
    EXPECT_FALSE(key.default_value.empty()) << key.pattern;
    EXPECT_FALSE(key.meaning.empty()) << key.pattern;
    // a key's table is in the table too
    const auto pattern = std::string(key.pattern);
    const auto dot = pattern.rfind('.');
    if (dot != std::string::npos) {
      std::string parent = pattern.substr(0, dot);
      if (parent.ends_with("[]")) parent.resize(parent.size() - 2);
      EXPECT_TRUE(find_scene_key(parent)) << pattern << " has no entry for " << parent;
    }
  }
}

// The reader rejects unknown keys, so a scene that parses reads every key it sets; the reader
// throws std::logic_error for a key outside the table, so parsing would fail for one. Together
// with the coverage: the table is exactly what the reader reads.
TEST(SceneKeys, TheReaderReadsEveryKeyOfTheTableAndNoOther) {
  std::set<std::string> covered;
  int i = 0;
  for (const auto& text : scenes_setting_every_key()) {
    SCOPED_TRACE("scene " + std::to_string(i++) + ":\n" + text);
    ASSERT_NO_THROW(parse_scene(text, "keys.toml"));
    std::map<std::string, const toml::node*> keys;
    flatten(toml::parse(text), "", keys);
    for (const auto& [path, node] : keys) {
      const std::string pattern = scene_key_pattern(path);
      EXPECT_TRUE(find_scene_key(pattern)) << pattern;
      covered.insert(pattern);
    }
  }
  for (const auto& key : scene_keys()) {
    EXPECT_TRUE(covered.contains(std::string(key.pattern)))
        << key.pattern << ": no test scene sets it";
  }
}

TEST(SceneKeys, TheDefaultsOfTheTableAreTheOnesTheReaderFillsIn) {
  int checked = 0;
  for (const std::string& text : {kChannel, kOpenChannel}) {
    std::map<std::string, const toml::node*> given, resolved;
    const toml::table input = toml::parse(text);
    flatten(input, "", given);
    const toml::table out = toml::parse(parse_scene(text, "defaults.toml").resolved_toml);
    flatten(out, "", resolved);
    for (const auto& [path, node] : resolved) {
      const auto key = find_scene_key(scene_key_pattern(path));
      ASSERT_TRUE(key) << path;
      const std::string d(key->default_value);
      if (given.contains(path) || d == "required" || d == "none" || d == "{}" ||
          d.find("time.end") != std::string::npos) {
        continue;
      }
      const toml::table expected = toml::parse("v = " + d);
      EXPECT_EQ(text_of(*node), text_of(*expected.get("v"))) << path;
      ++checked;
    }
  }
  EXPECT_GT(checked, 30);
}

TEST(SceneKeys, ReadmeKeyTableIsTheGeneratedOne) {
  std::ifstream in(std::string(SLUICE_SOURCE_DIR) + "/README.md");
  ASSERT_TRUE(in);
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string readme = buffer.str();
  const std::string begin = "<!-- scene keys: generated by `sluice keys --format md` -->\n";
  const std::string end = "<!-- end of scene keys -->";
  const auto from = readme.find(begin);
  const auto to = readme.find(end);
  ASSERT_NE(from, std::string::npos);
  ASSERT_NE(to, std::string::npos);
  EXPECT_EQ(readme.substr(from + begin.size(), to - from - begin.size()), scene_keys_markdown())
      << "regenerate the README's table with build/solver/sluice keys --format md";
}

// The range of a named choice lists exactly the names its parser accepts (the table is literal text,
// the parser's list is code: a choice added to one and not the other fails here).
TEST(SceneKeys, SolverChoicesListTheNamesTheParserAccepts) {
  const auto range_of = [](std::string_view pattern) {
    for (const auto& key : scene_keys())
      if (key.pattern == pattern) return std::string(key.range);
    return std::string();
  };
  const auto names = [](const std::string& range) {
    std::set<std::string> out;
    std::stringstream in(range);
    for (std::string name; std::getline(in, name, ',');) out.insert(name.substr(name.find_first_not_of(' ')));
    return out;
  };
  std::set<std::string> preconditioners;
  for (const auto kind : {PreconditionerKind::jacobi, PreconditionerKind::ilut, PreconditionerKind::boomeramg,
                          PreconditionerKind::automatic})
    preconditioners.insert(std::string(preconditioner_name(kind)));
  EXPECT_EQ(names(range_of("pressure.preconditioner")), preconditioners);
  for (const auto& name : names(range_of("pressure.solver"))) EXPECT_NO_THROW(linear_solver_kind(name)) << name;
  for (const auto& name : preconditioners) EXPECT_NO_THROW(preconditioner_kind(name)) << name;
}

TEST(SceneKeys, JsonListsEveryKey) {
  const std::string json = scene_keys_json();
  for (const auto& key : scene_keys()) {
    EXPECT_NE(json.find("{\"key\": \"" + std::string(key.pattern) + "\""), std::string::npos);
  }
}

}  // namespace
}  // namespace sluice
