// The energy budget of diagnostics.csv (energy_budget.hpp) closes every step, it shows what the
// shifting adds to still water, and the output schedule does not change the flow.
#include "energy_budget.hpp"
#include "test_dirs.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "checkpoint.hpp"
#include "flow_run_2d.hpp"
#include "test_scenes.hpp"
#include "scene.hpp"

namespace sluice {
namespace {

std::filesystem::path fresh_dir(const std::string& name) {
  return fresh_test_dir("sluice_energy_", name);
}

// diagnostics.csv as columns by name
std::map<std::string, std::vector<double>> read_columns(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream header(line);
  for (std::string cell; std::getline(header, cell, ',');) names.push_back(cell);
  std::map<std::string, std::vector<double>> columns;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::size_t i = 0;
    for (std::string cell; std::getline(row, cell, ',') && i < names.size(); ++i)
      columns[names[i]].push_back(std::stod(cell));
  }
  return columns;
}

const char* const kTerms[] = {"work_viscous",     "work_body_force",     "work_pressure",
                              "energy_safeguard", "energy_filter",     "potential_advection",
                              "potential_shifting", "energy_openings"};

// A column of water 0.5 wide and 1 high collapsing in a 2 x 1.5 tank. Bounds: no particle faster
// than the front of Ritter's dry-bed solution, 2 sqrt(g H) = 6.26 m/s, none above the column's top.
const std::string kDamBreak = R"(
[numerics]
dr = 0.05
[[boundary]]
name = "tank"
points = [[0.0, 0.0], [2.0, 0.0], [2.0, 1.5], [0.0, 1.5]]
closed = true
[[fluid]]
name = "column"
box = { min = [0.0, 0.0], max = [0.5, 1.0] }
[fluid_properties]
nu = 1e-2
gravity = [0.0, -9.81]
[initial]
hydrostatic_level = 1.0
[physical_bounds]
speed = 6.27
elevation = 1.03
[time]
end = 0.3
[output]
interval = 0.1
)";

// (E_k + E_p)^{n+1} - (E_k + E_p)^n equals the sum of the step's terms to round-off of E_p: a
// term left out or counted twice (the pressure correction is 1e2 J/m a step here) breaks it.
void expect_budget_closes(const std::filesystem::path& dir) {
  auto c = read_columns(dir / "diagnostics.csv");
  ASSERT_GT(c["step"].size(), 5u);
  const double scale = std::abs(c["potential_energy"][0]);
  for (std::size_t i = 1; i < c["step"].size(); ++i) {
    double sum = 0.0;
    for (const char* t : kTerms) sum += c[t][i];
    const double change = c["kinetic_energy"][i] + c["potential_energy"][i] -
                          c["kinetic_energy"][i - 1] - c["potential_energy"][i - 1];
    ASSERT_NEAR(change, sum, 1e-12 * std::max(scale, 1.0)) << "step " << c["step"][i];
  }
}

TEST(EnergyBudget, TermsAddUpToTheEnergyChangeOfEveryStep) {
  const auto dir = fresh_dir("dam_break");
  ASSERT_EQ(run_flow_2d(parse_scene(kDamBreak, "dam_break.toml"), {dir}), 0);
  expect_budget_closes(dir);
  auto c = read_columns(dir / "diagnostics.csv");
  double viscous = 0.0;
  for (double w : c["work_viscous"]) viscous += w;
  EXPECT_LT(viscous, 0.0);  // the viscous term dissipates
}

// Inflow and outflow of a channel (no gravity): the kinetic energy that particles bring in and take
// out is the openings' term.
TEST(EnergyBudget, OpeningsTermCarriesTheEnergyOfParticlesInAndOut) {
  const auto dir = fresh_dir("channel");
  ASSERT_EQ(run_flow_2d(parse_scene(kOpenChannel, "open.toml", {"time.end=0.5"}), {dir}), 0);
  expect_budget_closes(dir);
  auto c = read_columns(dir / "diagnostics.csv");
  double openings = 0.0;
  for (double e : c["energy_openings"]) openings = std::max(openings, std::abs(e));
  EXPECT_GT(openings, 0.0);
}

// Still water (test_scenes.hpp) at dr = 0.04 with a perturbed lattice at nu = 1e-6. Shifting the
// surface's neighbours fully moves them along grad C, which there points out of the fluid: it lifts
// them, and the budget shows it as potential energy (+0.74 J/m over 0.5 s in
// verification/hydrostatic_tank at dr = 0.02, +1.25 J/m here), which then feeds the motion. Kept
// tangent to the surface the shifting lifts no water: its potential term (measured -0.03 J/m here,
// the lattice settling) stays below a tenth of that.
TEST(EnergyBudget, TangentialShiftingAtTheSurfaceLiftsNoWater) {
  const auto shifting_potential = [&](const std::string& surface) {
    const auto dir = fresh_dir("still_" + surface);
    EXPECT_EQ(
        run_flow_2d(parse_scene(kStillWater, "still.toml",
                                {"numerics.dr=0.04", "lattice.perturbation=0.1", "fluid_properties.nu=1e-6",
                                 "time.end=0.5", "output.interval=0.5", "shifting.surface=\"" + surface + "\""}),
                    {dir}),
        0);
    double sum = 0.0;
    for (double e : read_columns(dir / "diagnostics.csv")["potential_shifting"]) sum += e;
    return sum;
  };
  const double full = shifting_potential("neighbours_full");
  const double tangential = shifting_potential("tangential");
  EXPECT_GT(full, 0.0);
  EXPECT_LT(tangential, 0.1 * full) << "full " << full << ", tangential " << tangential;
}

// The same dam break written every 0.007 s, and run with dt_max = 0.0035 s and no output between.
// The allowed step is 0.0067 s here: landing on every output, the time loop splits each interval
// into two steps of 0.0035 s (no step below half the allowed one), and a change of dt re-solves
// the PPE with this step's gradient (the lagged G{p^n} of the consistent Laplacian). The outputs
// then change nothing but the steps: the front (the mean x of the 10 foremost particles, which have
// moved 11 dr by t = 0.3 s) agrees with the run of the same steps to dr / 10. A change of dt alone
// moves it: by 0.014 dr for dt_max = 0.0034 instead of 0.0035 (measured). Cutting the last step to
// the remainder instead took steps of 3e-4 s beside 6.7e-3 s and kicked particles (5 -> 27 m/s in
// the dam break at a / 40, the front error against Martin & Moyce from 0.108 to 0.390 with the
// interval halved). No particle is faster than Ritter's front or above the column in either run.
TEST(FlowRun2D, OutputScheduleDoesNotChangeTheFlow) {
  const auto same_steps = fresh_dir("schedule_steps"), fine = fresh_dir("schedule_fine");
  ASSERT_EQ(run_flow_2d(parse_scene(kDamBreak, "dam_break.toml",
                                    {"time.dt_max=0.0035", "output.interval=0.3"}),
                        {same_steps}),
            0);
  ASSERT_EQ(
      run_flow_2d(parse_scene(kDamBreak, "dam_break.toml", {"output.interval=0.007"}), {fine}), 0);
  const auto front = [](const std::filesystem::path& dir) {
    const auto c = read_checkpoint(dir / "checkpoint.h5");
    const auto& x = c.real.at("position");
    const auto& kind = c.integer.at("kind");
    std::vector<double> fluid_x;
    for (std::size_t a = 0; a < kind.size(); ++a) {
      if (kind[a] == 0) fluid_x.push_back(x[2 * a]);
    }
    std::sort(fluid_x.begin(), fluid_x.end());
    double sum = 0.0;
    for (auto it = fluid_x.end() - 10; it != fluid_x.end(); ++it) sum += *it;
    return sum / 10.0;
  };
  EXPECT_GT(front(fine), 0.5 + 10 * 0.05);
  EXPECT_NEAR(front(same_steps), front(fine), 0.05 / 10);
  for (const auto& dir : {same_steps, fine}) {
    auto c = read_columns(dir / "diagnostics.csv");
    for (double n : c["n_faster_than_bound"]) ASSERT_EQ(n, 0.0) << dir;
    for (double n : c["n_above_bound"]) ASSERT_EQ(n, 0.0) << dir;
  }
  auto c = read_columns(fine / "diagnostics.csv");
  double resolves = 0.0, shortest = 1.0, longest = 0.0;
  for (std::size_t i = 0; i < c["dt"].size(); ++i) {
    resolves += c["ppe_solves"][i] - 1.0;
    shortest = std::min(shortest, c["dt"][i]);
    longest = std::max(longest, c["dt"][i]);
  }
  EXPECT_GT(resolves, 0.0);  // the fine schedule changes dt, and the PPE is re-solved then
  EXPECT_GT(shortest, 0.1 * longest);  // no step of 2e-7 s beside steps of 1e-3 s
}

}  // namespace
}  // namespace sluice
