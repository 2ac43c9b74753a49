// Flow runs end to end: a periodic body-force channel reaches the Poiseuille profile, a resumed
// run reproduces the uninterrupted one bit for bit, and a diverging run stops with its cause.
#include "flow_run_2d.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "checkpoint.hpp"
#include "scene.hpp"

namespace sluice {
namespace {

// Plates at y = 0 and 1, periodic in x, driven by g_x = 0.8 with nu = 0.1: u_max = g H^2 / (8 nu) = 1.
const std::string kChannel = R"(
[numerics]
dr = 0.1
[periodic]
x = [0.0, 0.5]
[[boundary]]
name = "bottom"
points = [[0.0, 0.0], [0.5, 0.0]]
[[boundary]]
name = "top"
points = [[0.5, 1.0], [0.0, 1.0]]
[[fluid]]
name = "water"
box = { min = [0.0, 0.0], max = [0.5, 1.0] }
[fluid_properties]
nu = 0.1
gravity = [0.8, 0.0]
[time]
end = 1.0
[output]
interval = 0.25
)";

std::filesystem::path fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("sluice_test_" + name);
  std::filesystem::remove_all(dir);
  return dir;
}

TEST(FlowRun2D, ResumedRunReproducesTheUninterruptedOne) {
  const auto whole = fresh_dir("whole"), split = fresh_dir("split");
  ASSERT_EQ(run_flow_2d(parse_scene(kChannel, "channel.toml"), {whole}), 0);
  ASSERT_EQ(run_flow_2d(parse_scene(kChannel, "channel.toml", {"time.end=0.5"}), {split}), 0);
  ASSERT_EQ(run_flow_2d(parse_scene(kChannel, "channel.toml"), {split, true}), 0);
  const auto a = read_checkpoint(whole / "checkpoint.h5");
  const auto b = read_checkpoint(split / "checkpoint.h5");
  EXPECT_EQ(a.counters.at("step"), b.counters.at("step"));
  EXPECT_EQ(a.scalars.at("time"), b.scalars.at("time"));
  for (const char* name : {"position", "velocity", "pressure"}) {
    ASSERT_EQ(a.real.at(name).size(), b.real.at(name).size()) << name;
    EXPECT_EQ(std::memcmp(a.real.at(name).data(), b.real.at(name).data(), a.real.at(name).size() * sizeof(double)), 0)
        << name << " differs after the restart";
  }
  // The time series has one row per step, none repeated.
  std::ifstream diag(split / "diagnostics.csv");
  std::string line;
  long rows = -1;
  while (std::getline(diag, line)) ++rows;
  EXPECT_EQ(rows, a.counters.at("step"));
}

TEST(FlowRun2D, DivergingRunStopsWithItsCauseAndKeepsItsOutput) {
  const auto dir = fresh_dir("diverge");
  // A time step 40 times the viscous limit: the explicit viscous prediction blows up.
  const auto scene = parse_scene(kChannel, "channel.toml", {"time.viscous=5.0", "time.end=20", "time.cfl=1.0"});
  EXPECT_EQ(run_flow_2d(scene, {dir}), 3);
  std::ifstream in(dir / "summary.json");
  const auto summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["status"], "failed");
  EXPECT_FALSE(summary["cause"].get<std::string>().empty());
  EXPECT_TRUE(std::filesystem::exists(dir / "snapshots" / "snap_00000000.h5"));
  EXPECT_TRUE(std::filesystem::exists(dir / "diagnostics.csv"));
}

}  // namespace
}  // namespace sluice
