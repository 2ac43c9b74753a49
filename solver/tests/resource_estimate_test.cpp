// The resource estimate: its counts for a known scene, and refusal over the budget unless forced.
#include "resource_estimate.hpp"
#include "scene.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "input_error.hpp"

namespace sluice {
namespace {

// A 1 x 0.5 box of water at dr = 0.05 in a closed 1 x 1 box: 200 free particles, 80 wall
// segments, h = 0.1.
const std::string kTank = R"(
[numerics]
dr = 0.05
[[boundary]]
name = "walls"
shape = "box"
min = [0, 0]
max = [1, 1]
[[fluid]]
name = "water"
box = { min = [0, 0], max = [1, 0.5] }
[fluid_properties]
nu = 1e-2
gravity = [0, -10]
[time]
end = 1.0
[output]
interval = 0.1
)";

std::string refusal(const Scene& scene, bool force, const ResourceBudget& budget = {}) {
  std::ostringstream log;
  try {
    check_resources(scene, force, log, budget);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ResourceEstimate, CountsParticlesCellsSnapshotsAndSteps) {
  const auto e = estimate_resources(parse_scene(kTank, "tank.toml"));
  EXPECT_DOUBLE_EQ(e.n_free, 200.0);
  EXPECT_DOUBLE_EQ(e.n_vertices, 81.0);  // 4 m / 0.05 + 1
  EXPECT_DOUBLE_EQ(e.n_cells, 36.0);     // (floor(1 / 0.2) + 1)^2
  EXPECT_DOUBLE_EQ(e.n_snapshots, 11.0);
  EXPECT_DOUBLE_EQ(e.first_dt, 0.025);  // viscous 0.125 h^2 / nu = 0.125 < force 0.25 sqrt(0.01)
  EXPECT_DOUBLE_EQ(e.n_steps, 40.0);
  EXPECT_GT(e.memory_bytes, 281.0 * 1024);
}

TEST(ResourceEstimate, IsPrintedAndAQuickSceneRuns) {
  std::ostringstream log;
  check_resources(parse_scene(kTank, "tank.toml"), false, log);
  EXPECT_NE(log.str().find("estimate: 281 particles (200 free, 81 vertex)"), std::string::npos)
      << log.str();
}

TEST(ResourceEstimate, OverTheBudgetIsRefusedWithTheNumbersUnlessForced) {
  const auto big = parse_scene(kTank, "tank.toml", {"numerics.dr=1e-5"});  // 5e9 particles
  const std::string error = refusal(big, false);
  EXPECT_NE(error.find(
                "tank.toml: the scene is beyond what sluice can index (particles 5e+09 > 2.15e+09"),
            std::string::npos)
      << error;
  EXPECT_NE(refusal(big, true), "");  // past the 32-bit indices: refused even when forced
  const auto many = parse_scene(kTank, "tank.toml", {"numerics.dr=1e-3"});  // 5e5 free particles
  EXPECT_EQ(refusal(many, false), "");
  ResourceBudget small;
  small.particles = 1e5;
  const std::string over = refusal(many, false, small);
  EXPECT_NE(over.find("over the budget: particles 504001 > 100000"), std::string::npos) << over;
  // The default budget's memory (16 GiB) refuses 4e6 particles at h / dr = 2.
  EXPECT_NE(refusal(parse_scene(kTank, "tank.toml", {"numerics.dr=3e-4"}), false).find("memory"),
            std::string::npos);
  EXPECT_NE(over.find("--force runs it anyway"), std::string::npos) << over;
  EXPECT_EQ(refusal(many, true, small), "");
}

TEST(ResourceEstimate, TinyOutputIntervalsAndHugeViscositiesAreRefused) {
  EXPECT_NE(refusal(parse_scene(kTank, "tank.toml", {"output.interval=1e-9"}), false)
                .find("snapshots 1e+09 > 100000"),
            std::string::npos);
  EXPECT_NE(refusal(parse_scene(kTank, "tank.toml", {"fluid_properties.nu=1e9"}), false)
                .find("steps 8e+11 > 1e+07"),
            std::string::npos);
  EXPECT_NE(refusal(parse_scene(kTank, "tank.toml", {"fluid_properties.gravity=[0, -1e30]"}), false)
                .find("steps"),
            std::string::npos);
}

std::string with_boundary_points(const std::string& points) {
  std::string text = kTank;
  const std::string box = "shape = \"box\"\nmin = [0, 0]\nmax = [1, 1]";
  text.replace(text.find(box), box.size(), "points = " + points);
  return text;
}

// The crossing check compared every pair of input edges: a 20,000-point polyline ran for
// minutes, and was refused. It now compares edges that share a cell of a grid: a few per edge.
// At points 1/1000 dr apart (as here) the discretisation would still run for minutes, with
// 8000 segments in each support: that is refused, by the boundary neighbour pairs.
TEST(ResourceEstimate, AVeryLongPolylineIsNotRefusedForItsCrossingCheck) {
  std::string points = "[";
  for (int k = 0; k <= 20000; ++k)
    points += (k ? ", [" : "[") + std::to_string(k * 5e-5) + ", 0.0]";
  points += ", [1.0, 1.0], [0.0, 1.0]]\nclosed = true";
  const auto scene = parse_scene(with_boundary_points(points), "tank.toml");
  const auto e = estimate_resources(scene);
  EXPECT_LT(e.n_edge_pairs, 10.0 * 20003.0);
  EXPECT_GE(e.n_vertices, 20003.0);
  EXPECT_NEAR(e.n_boundary_pairs, 20000.0 * 0.4 / 5e-5, 1e6);
  const std::string why = refusal(scene, false);
  EXPECT_EQ(why.find("boundary edge pairs"), std::string::npos) << why;
  EXPECT_NE(why.find("boundary neighbour pairs 1.6e+08 > 5e+07"), std::string::npos) << why;
  // the same wall at dr spacing: 20,000 points, nothing refused
  std::string at_dr = "[";
  for (int k = 0; k <= 20000; ++k) at_dr += (k ? ", [" : "[") + std::to_string(k * 0.05) + ", 0.0]";
  at_dr += ", [1000.0, 1.0], [0.0, 1.0]]\nclosed = true";
  const auto long_tank = parse_scene(with_boundary_points(at_dr), "tank.toml");
  EXPECT_LT(estimate_resources(long_tank).n_edge_pairs, 10.0 * 20003.0);
  EXPECT_EQ(refusal(long_tank, false), "");
}

// Long edges that all span each other's boxes (teeth 1 m long, 1e-4 m apart) are still compared
// pairwise: that is budgeted and refused.
TEST(ResourceEstimate, ATangleOfLongEdgesIsRefused) {
  std::string points = "[";
  for (int k = 0; k <= 10000; ++k)
    points += (k ? ", [" : "[") + std::to_string(k % 2) + ", " + std::to_string(k % 2 + k * 1e-4) + "]";
  points += "]\nclosed = true";
  const auto scene = parse_scene(with_boundary_points(points), "tank.toml");
  EXPECT_GT(estimate_resources(scene).n_edge_pairs, 2e7);
  EXPECT_NE(refusal(scene, false).find("boundary edge pairs"), std::string::npos) << refusal(scene, false);
}

}  // namespace
}  // namespace sluice
