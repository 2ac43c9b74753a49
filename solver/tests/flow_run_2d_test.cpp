// Flow runs end to end: a periodic body-force channel reaches the Poiseuille profile, a resumed
// run reproduces the uninterrupted one bit for bit, and a diverging run stops with its cause.
#include "flow_run_2d.hpp"
#include "test_dirs.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "checkpoint.hpp"
#include "particles.hpp"
#include "scene.hpp"
#include "solitary_wave.hpp"
#include "test_scenes.hpp"

namespace sluice {
namespace {

std::filesystem::path fresh_dir(const std::string& name) {
  return fresh_test_dir("sluice_test_", name);
}

// The data rows of a CSV time series (its header skipped), as numbers.
std::vector<std::vector<double>> csv_rows(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(std::stod(cell));
    rows.push_back(cells);
  }
  return rows;
}

double largest_speed(const std::filesystem::path& dir) {
  const auto c = read_checkpoint(dir / "checkpoint.h5");
  const auto& v = c.real.at("velocity");
  double worst = 0.0;
  for (std::size_t i = 0; i + 1 < v.size(); i += 2) worst = std::max(worst, std::hypot(v[i], v[i + 1]));
  return worst;
}

TEST(FlowRun2D, StillWaterWithAFreeSurfaceStaysStill) {
  const auto dir = fresh_dir("still"), paper = fresh_dir("still_gplus");
  ASSERT_EQ(run_flow_2d(parse_scene(kStillWater, "still.toml"), {dir}), 0);
  // sqrt(g d) = 1.7 m/s; round-off over 40 steps stays below 1e-6 of it.
  EXPECT_LT(largest_speed(dir), 1e-6);
  // The seed's G+ is off by 2 p_a d_a / gamma_a at the surface and the walls: the same water moves.
  const int status = run_flow_2d(parse_scene(kStillWater, "still.toml", {"pressure.gradient=\"G+\"", "time.end=0.2"}), {paper});
  if (status == 0) {
    EXPECT_GT(largest_speed(paper), 1e-2);
  }
}

TEST(FlowRun2D, OpeningsExchangeParticlesAndTheMassLedgerCloses) {
  const auto dir = fresh_dir("open_channel");
  ASSERT_EQ(run_flow_2d(parse_scene(kOpenChannel, "open.toml"), {dir}), 0);
  const std::vector<double> cells = csv_rows(dir / "mass_ledger.csv").back();
  // step,time,fluid_mass,initial_mass, outlet: in,out,created,removed, inlet: in,out,created,removed, closure
  ASSERT_EQ(cells.size(), 13u);
  const double mass = cells[2];
  EXPECT_NEAR(cells[8], 1000.0 * 1.0 * 1.0 * 1.0, 1e-6);  // rho U_mean H t through the inlet
  EXPECT_GT(cells[10], 50);                               // particles released at the inlet
  EXPECT_GT(cells[7], 10);                                // and removed at the outlet
  EXPECT_LT(std::abs(cells[12]), 1e-12 * mass * 100);     // the ledger closes to round-off
}

// Open-vertex masses stay in [-m_ref/2, +m_ref/2] (m_ref/rho = dr^2) after six flow-through
// times of the channel: eq. (15) at an outflow vertex takes the flux of the Shepard velocity while
// the mass comes back with the particles that cross, and without the band the two drift apart.
TEST(FlowRun2D, OpenVertexMassesStayInTheReleaseBand) {
  const auto dir = fresh_dir("open_band");
  ASSERT_EQ(run_flow_2d(parse_scene(kOpenChannel, "open.toml", {"time.end=12.0", "output.interval=12.0"}), {dir}), 0);
  const auto c = read_checkpoint(dir / "checkpoint.h5");
  const auto& volume = c.real.at("volume");
  const auto& kind = c.integer.at("kind");
  double lowest = 0.0, highest = 0.0;
  for (std::size_t a = 0; a < volume.size(); ++a) {
    if (kind[a] == static_cast<int>(ParticleKind::free)) continue;
    lowest = std::min(lowest, volume[a]);
    highest = std::max(highest, volume[a]);
  }
  const double v_ref = 0.1 * 0.1;
  EXPECT_GE(lowest, -0.5 * v_ref * (1 + 1e-12));
  EXPECT_LE(highest, 0.5 * v_ref * (1 + 1e-12));
}

// Still water 0.5 deep beside a hydrostatic pressure opening (its right side, level 0.5): the
// (p_a - p_s) / dr_as term of eq. (28) must take p at the foot of the normal through a. With p_s
// of the segment's midpoint, a particle off it read the pressure difference along the vertical
// opening as a normal gradient, and the water reached 0.6 m/s within 0.5 s; with the foot point
// it stays below 0.06 m/s over 1 s (2.7 % of sqrt(g d), measured). Bound: the hydrostatic tank's
// 5 % of sqrt(g d) (verification/hydrostatic_tank).
const std::string kStillWaterBesideAnOpening = R"(
[numerics]
dr = 0.05
[[boundary]]
name = "walls"
points = [[1.0, 0.5], [0.0, 0.5], [0.0, 0.0], [1.0, 0.0]]
[[boundary]]
name = "side"
kind = "pressure"
condition = "hydrostatic"
level = 0.5
points = [[1.0, 0.0], [1.0, 0.5]]
[[fluid]]
name = "water"
box = { min = [0.0, 0.0], max = [1.0, 0.5] }
[fluid_properties]
nu = 1e-2
gravity = [0.0, -9.81]
[initial]
hydrostatic_level = 0.5
[time]
end = 1.0
[output]
interval = 1.0
)";

TEST(FlowRun2D, StillWaterBesideAHydrostaticOpeningStaysStill) {
  const auto dir = fresh_dir("hydrostatic_opening");
  ASSERT_EQ(run_flow_2d(parse_scene(kStillWaterBesideAnOpening, "still.toml"), {dir}), 0);
  double fastest = 0.0;
  for (const auto& step : csv_rows(dir / "diagnostics.csv")) fastest = std::max(fastest, step.at(7));  // max_speed
  EXPECT_LT(fastest, 0.05 * std::sqrt(9.81 * 0.5));
  // The opening lets fluid both in and out (section 5.2): the still water's small motions release
  // particles at its vertices and take others back.
  const std::vector<double> cells = csv_rows(dir / "mass_ledger.csv").back();
  ASSERT_EQ(cells.size(), 9u);  // step,time,fluid_mass,initial_mass, side: in,out,created,removed, closure
  EXPECT_GT(cells[6], 0.0);
  EXPECT_GT(cells[7], 0.0);
}

// Still water 0.5 deep in a box 1 high whose right side is an Orlanski opening (eqs 23-24, C =
// sqrt(g d)) over the whole height, like the solitary wave's flume. The paper's form relaxes p_s
// from 0 towards the whole pressure over a support that the bed and the surface cut: the opening's
// pressure stays 500 to 1400 Pa below the still water's and the water drains (59 kg/m in 1 s,
// measured). With the still water's level (boundary.level, issue 11) eq. (24) acts on the pressure
// relative to the hydrostatic field and the drain is gone. The bound: a drain lowers a flume of
// length L by (mass out) / (rho L); the solitary wave's R <= 0.02 allows 0.02 x 0.129 m = 2.6 mm
// at its gauge over the 6 s window in its flume 7.5 m long, 19.5 kg/m in 6 s: at most 3 kg/m net
// out in 1 s through an opening (a rate per unit width, whatever the box behind it). Not checked
// here, and not met: the opposite drift. Eq. (23) holds still water at any level, so nothing pulls
// the level back, and this opening takes water in (17 kg/m in 1 s with the level; the hydrostatic
// opening of the same box, which pins the level, 10; solitary_wave/README.md).
std::string radiative_box(const std::string& condition) {
  std::string scene = kStillWaterBesideAnOpening;
  const auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = scene.find(from);
    if (at == std::string::npos) throw std::logic_error("radiative_box: '" + from + "' not in the scene");
    scene.replace(at, from.size(), to);
  };
  replace("points = [[1.0, 0.5], [0.0, 0.5], [0.0, 0.0], [1.0, 0.0]]", "points = [[1.0, 1.0], [0.0, 1.0], [0.0, 0.0], [1.0, 0.0]]");
  replace("condition = \"hydrostatic\"\nlevel = 0.5\n", condition);
  replace("points = [[1.0, 0.0], [1.0, 0.5]]", "points = [[1.0, 0.0], [1.0, 1.0]]");
  return scene;
}

double net_outflow(const std::filesystem::path& dir) {
  const std::vector<double> cells = csv_rows(dir / "mass_ledger.csv").back();
  EXPECT_EQ(cells.size(), 9u);  // step,time,fluid_mass,initial_mass, side: in,out,created,removed, closure
  return cells.at(5) - cells.at(4);
}

TEST(FlowRun2D, StillWaterDoesNotDrainThroughAnOrlanskiOpeningWithItsLevel) {
  const auto dir = fresh_dir("orlanski_level"), paper = fresh_dir("orlanski_paper");
  ASSERT_EQ(run_flow_2d(parse_scene(radiative_box("condition = \"radiative\"\ncelerity = 2.2147\nlevel = 0.5\n"), "still.toml"), {dir}), 0);
  EXPECT_LT(net_outflow(dir), 3.0);
  // The paper's form (no level) in the same box: the flume drains.
  ASSERT_EQ(run_flow_2d(parse_scene(radiative_box("condition = \"radiative\"\ncelerity = 2.2147\n"), "still.toml"), {paper}), 0);
  EXPECT_GT(net_outflow(paper), 10 * 3.0);
}

// An open vertex holds fluid at the start only where there is fluid beside it: a column 1 m high
// in a box 1.5 m high whose left side is an outlet, so the outlet's vertices above the column are
// empty (they held the lattice cell's volume before, mass that was not there and that the ledger
// then counted as outflow).
TEST(FlowRun2D, OpenVerticesAboveTheWaterStartEmpty) {
  const std::string scene = R"(
[numerics]
dr = 0.1
[[boundary]]
name = "walls"
points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.5], [0.0, 1.5]]
[[boundary]]
name = "dam_site"
kind = "pressure"
points = [[0.0, 1.5], [0.0, 0.0]]
[[fluid]]
name = "column"
box = { min = [0.0, 0.0], max = [1.0, 1.0] }
[fluid_properties]
nu = 1e-2
[initial]
hydrostatic_level = 1.0
[time]
end = 0.02
[output]
interval = 0.02
)";
  const auto dir = fresh_dir("dry_outlet");
  ASSERT_EQ(run_flow_2d(parse_scene(scene, "cut.toml", {"time.end=1e-9"}), {dir}), 0);
  const std::vector<double> cells = csv_rows(dir / "mass_ledger.csv").front();
  // initial mass: 9 x 10 lattice particles (x = 0.1 .. 0.9, y = 0.1 .. 1.0) and the outlet's wet
  // vertices y = 0.1 .. 0.9 with half a cell each: rho dr^2 (90 + 9 / 2) = 945 kg. The vertex
  // level with the top row has fluid on one side only (wetness 0.5, as a wall vertex there) and
  // the corners are wall vertices. With every open vertex full (y = 0.1 .. 1.4) it was 970.
  EXPECT_NEAR(cells.at(3), 1000.0 * 0.01 * (90 + 9 * 0.5), 1e-6);  // initial_mass
}

// A solitary-wave inlet (eq. 33, A = 0.2, d = 0.5) on a flume: over the wave's passage the inlet
// passes the wave's volume C int eta dt. Discretely the flux runs over the vertices under the
// surface d + eta, the segment that the surface cuts passing half of its flux and the no-slip
// corner at the bed the other half, so the wet length is the height of the highest wet vertex,
// between d + eta - dr and d + eta: the mass in lies within dr / d below the imposed one (before
// the bed was taken at the inlet's lowest open vertex, one dr up, it was 4.5 % above, at dr = 0.05).
TEST(FlowRun2D, SolitaryWaveInletPassesTheWaveVolume) {
  const std::string scene = R"(
[numerics]
dr = 0.1
[[boundary]]
name = "walls"
points = [[0.0, 0.0], [6.0, 0.0], [6.0, 1.2], [0.0, 1.2]]
[[boundary]]
name = "inlet"
kind = "velocity"
profile = "solitary"
amplitude = 0.2
depth = 0.5
points = [[0.0, 1.2], [0.0, 0.0]]
[[fluid]]
name = "water"
box = { min = [0.0, 0.0], max = [6.0, 0.5] }
[fluid_properties]
nu = 1e-2
[initial]
hydrostatic_level = 0.5
[time]
end = 2.8
[output]
interval = 2.8
)";
  const auto dir = fresh_dir("solitary");
  ASSERT_EQ(run_flow_2d(parse_scene(scene, "flume.toml"), {dir}), 0);
  const SolitaryWave wave{0.2, 0.5, 9.81};
  double imposed = 0.0;  // rho C int_0^2.8 eta dt, midpoint rule on 1e5 intervals
  for (int i = 0; i < 100000; ++i) imposed += 1000.0 * wave.celerity() * wave.eta((i + 0.5) * 2.8e-5) * 2.8e-5;
  const std::vector<double> cells = csv_rows(dir / "mass_ledger.csv").back();
  ASSERT_EQ(cells.size(), 9u);  // step,time,fluid_mass,initial_mass, inlet: in,out,created,removed, closure
  EXPECT_LE(cells[4], imposed);
  EXPECT_GE(cells[4], imposed * (1.0 - 0.1 / 0.5));
  EXPECT_LT(std::abs(cells[8]), 1e-12 * cells[2] * 100);  // the ledger closes
}

// Runs the scene to its end, and again split at t = 0.5 (an output time, where the uninterrupted
// run lands too) and resumed; the two end checkpoints must agree bit for bit.
void expect_restart_reproduces(const std::string& scene, const std::string& name) {
  const auto whole = fresh_dir(name + "_whole"), split = fresh_dir(name + "_split");
  ASSERT_EQ(run_flow_2d(parse_scene(scene, name + ".toml"), {whole}), 0);
  ASSERT_EQ(run_flow_2d(parse_scene(scene, name + ".toml", {"time.end=0.5"}), {split}), 0);
  ASSERT_EQ(run_flow_2d(parse_scene(scene, name + ".toml"), {split, true}), 0);
  const auto a = read_checkpoint(whole / "checkpoint.h5");
  const auto b = read_checkpoint(split / "checkpoint.h5");
  EXPECT_EQ(a.n_points, b.n_points);
  EXPECT_EQ(a.counters, b.counters);  // step, and per opening the particles created and removed
  EXPECT_EQ(a.scalars, b.scalars);    // time, and the mass ledger
  // the particle ids (and next_id among the counters) too: a restart continues the pathlines
  EXPECT_EQ(a.integer, b.integer);
  ASSERT_TRUE(a.integer.contains("id"));
  for (const char* field : {"position", "velocity", "pressure", "volume"}) {
    ASSERT_EQ(a.real.at(field).size(), b.real.at(field).size()) << field;
    EXPECT_EQ(std::memcmp(a.real.at(field).data(), b.real.at(field).data(), a.real.at(field).size() * sizeof(double)), 0)
        << field << " differs after the restart";
  }
  // The time series have one row per step, none repeated; a probe written every step has one more
  // (t = 0).
  for (const char* series : {"diagnostics.csv", "mass_ledger.csv", "probes/discharge.csv"}) {
    if (!std::filesystem::exists(whole / series)) continue;
    const auto rows = static_cast<long>(csv_rows(split / series).size());
    EXPECT_EQ(rows, a.counters.at("step") + (std::string(series).starts_with("probes") ? 1 : 0)) << series;
  }
}

TEST(FlowRun2D, ResumedRunReproducesTheUninterruptedOne) { expect_restart_reproduces(kChannel, "channel"); }

TEST(FlowRun2D, ResumedRunWithAMovingWallReproducesTheUninterruptedOne) {
  // The top plate slides (Couette start-up on top of the body force): its vertex particles keep
  // their velocity through the checkpoint, and the shift beside it is guarded the same way.
  std::string scene = kChannel;
  const std::string top = "points = [[0.5, 1.0], [0.0, 1.0]]\n";
  scene.replace(scene.find(top), top.size(), top + "velocity = [1.0, 0.0]\n");
  expect_restart_reproduces(scene, "moving_wall");
}

TEST(FlowRun2D, ResumedRunWithOpeningsReproducesTheUninterruptedOne) {
  // Particles are created and removed, vertex masses change, the ledger accumulates.
  expect_restart_reproduces(kOpenChannel, "open");
}

// The open channel with an Orlanski outlet (eqs 23-24) starting from p_s = 0: its segment pressures
// are state that the checkpoint carries.
std::string with_radiative_outlet(std::string scene) {
  const std::string outlet = "kind = \"pressure\"\n";
  const auto at = scene.find(outlet);
  scene.insert(at + outlet.size(), "condition = \"radiative\"\ncelerity = 1.0\n");
  return scene;
}

TEST(FlowRun2D, ResumedRunWithARadiativeOutletReproducesTheUninterruptedOne) {
  expect_restart_reproduces(with_radiative_outlet(kOpenChannel), "radiative");
  // The state moved away from p_s^0 = 0 (else restoring it would prove nothing): the inflow
  // raises the channel's pressure and the outlet relaxes towards it.
  const auto c = read_checkpoint(test_dir("sluice_test_", "radiative_whole") / "checkpoint.h5");
  int n_state = 0;
  for (const auto& [name, value] : c.scalars) {
    if (!name.starts_with("radiative_pressure_")) continue;
    ++n_state;
    EXPECT_NE(value, 0.0) << name;
  }
  EXPECT_EQ(n_state, 10);  // one per outlet segment: 1 m at dr = 0.1
}

TEST(FlowRun2D, DivergingRunStopsWithItsCauseAndKeepsItsOutput) {
  const auto dir = fresh_dir("diverge");
  // A viscous time-step factor 40 times the limit, and outputs far enough apart for the time loop to
  // take such steps (nu dt / h^2 up to 5): the explicit viscous prediction blows up. (With outputs
  // every 0.25 s the steps stay below the CFL limit, nu dt / h^2 = 0.16, and the channel converges;
  // it blew up there only through the steps cut to land on the outputs.)
  const auto scene = parse_scene(kChannel, "channel.toml", {"time.viscous=5.0", "time.end=20", "time.cfl=1.0", "output.interval=5.0"});
  EXPECT_EQ(run_flow_2d(scene, {dir}), 3);
  std::ifstream in(dir / "summary.json");
  const auto summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["status"], "failed");
  EXPECT_FALSE(summary["cause"].get<std::string>().empty());
  EXPECT_TRUE(std::filesystem::exists(dir / "snapshots" / "snap_00000000.h5"));
  EXPECT_TRUE(std::filesystem::exists(dir / "diagnostics.csv"));
}

// An inflow that jumps to 1e6 m/s after 0.05 s flings particles far into the domain and beyond:
// the run fails with exit 3 naming the step, and the diagnostics rows of the steps before stay
// (it exited 1 with only the header).
TEST(FlowRun2D, ParticleFlungFarFailsTheRunAndKeepsTheRowsBefore) {
  const auto dir = fresh_dir("flung");
  const auto scene = parse_scene(kOpenChannel, "open.toml",
                                 {"boundary.3.speed=[[0.0, 1.0], [0.05, 1.0], [0.06, 1e6]]"});
  EXPECT_EQ(run_flow_2d(scene, {dir}), 3);
  std::ifstream in(dir / "summary.json");
  const auto summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["status"], "failed");
  const std::string cause = summary["cause"];
  const auto rows = csv_rows(dir / "diagnostics.csv");
  ASSERT_FALSE(rows.empty());
  EXPECT_NE(cause.find("at step " + std::to_string(static_cast<long>(rows.back()[0]) + 1)),
            std::string::npos)
      << cause;
}

// After a kill the time series may end in a torn row (no newline; "1" of a row "1xx,..." reads as
// step 1) or hold bytes that are no row: a restart drops both and keeps exactly one row per step.
TEST(FlowRun2D, RestartDropsATornRowAndGarbage) {
  const auto dir = fresh_dir("torn");
  ASSERT_EQ(run_flow_2d(parse_scene(kChannel, "channel.toml", {"time.end=0.5"}), {dir}), 0);
  std::ofstream(dir / "diagnostics.csv", std::ios::app) << "\x01\x02garbage,1\n1";
  ASSERT_EQ(run_flow_2d(parse_scene(kChannel, "channel.toml"), {dir, true}), 0);
  const auto rows = csv_rows(dir / "diagnostics.csv");
  for (std::size_t i = 0; i < rows.size(); ++i)
    ASSERT_EQ(rows[i][0], static_cast<double>(i + 1)) << "row " << i;
  EXPECT_EQ(static_cast<std::int64_t>(rows.size()),
            read_checkpoint(dir / "checkpoint.h5").counters.at("step"));
}

// The id, kind and position of each particle of a snapshot, read as ParaView would.
struct SnapshotParticles {
  std::vector<std::int32_t> id, kind;
  std::vector<double> position;  // 3 per point
};

SnapshotParticles read_snapshot(const std::filesystem::path& file) {
  SnapshotParticles s;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0) << file;
  const auto read = [&](const char* name, hid_t type, auto& out, std::size_t per_point) {
    const hid_t set = H5Dopen2(f, name, H5P_DEFAULT);
    const hid_t space = H5Dget_space(set);
    out.resize(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
    EXPECT_GE(H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), 0) << name;
    (void)per_point;
    H5Sclose(space);
    H5Dclose(set);
  };
  read("id", H5T_NATIVE_INT32, s.id, 1);
  read("kind", H5T_NATIVE_INT32, s.kind, 1);
  read("position", H5T_NATIVE_DOUBLE, s.position, 3);
  H5Fclose(f);
  return s;
}

// Ids are unique, survive the re-sort (every 20 steps by default) and the openings: a particle
// present at the start and the end keeps its id, vertices keep theirs, new particles take ids
// above all earlier ones, and the snapshot's kind tells fluid (0), wall (1), velocity-opening (2)
// and pressure-opening (3) vertices apart.
TEST(FlowRun2D, ParticleIdsPersistThroughSortingAndOpenings) {
  const auto dir = fresh_dir("ids_open");
  ASSERT_EQ(
      run_flow_2d(parse_scene(kOpenChannel, "open.toml", {"output.fields=[\"kind\"]"}), {dir}), 0);
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir / "snapshots")) {
    if (e.path().filename().string().starts_with("snap_")) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 3u);
  const auto first = read_snapshot(files.front()), last = read_snapshot(files.back());
  const auto n_kind = [](const SnapshotParticles& s, int k) {
    return std::count(s.kind.begin(), s.kind.end(), k);
  };
  EXPECT_GT(n_kind(first, 0), 100);
  EXPECT_GT(n_kind(first, 1), 30);  // the walls: 2 x 2 m at dr = 0.1
  EXPECT_GT(n_kind(first, 2), 5);
  EXPECT_GT(n_kind(first, 3), 5);
  std::map<std::int32_t, std::pair<int, Vec2>> at_start;  // id -> kind, position
  for (std::size_t a = 0; a < first.id.size(); ++a) {
    EXPECT_TRUE(at_start
                    .emplace(first.id[a], std::pair{first.kind[a], Vec2(first.position[3 * a],
                                                                        first.position[3 * a + 1])})
                    .second);
  }
  const std::int32_t max_initial = at_start.rbegin()->first;
  EXPECT_EQ(max_initial + 1, static_cast<std::int32_t>(first.id.size()));  // 0 .. n-1 at the start
  std::set<std::int32_t> at_end;
  std::size_t n_new = 0, n_kept_vertices = 0;
  for (std::size_t a = 0; a < last.id.size(); ++a) {
    EXPECT_TRUE(at_end.insert(last.id[a]).second) << "id " << last.id[a] << " twice";
    const auto found = at_start.find(last.id[a]);
    if (found == at_start.end()) {
      EXPECT_GT(last.id[a], max_initial);
      EXPECT_EQ(last.kind[a], 0);
      ++n_new;
      continue;
    }
    EXPECT_EQ(found->second.first, last.kind[a]) << "id " << last.id[a];
    if (last.kind[a] != 0) {
      ++n_kept_vertices;
      EXPECT_EQ(found->second.second, Vec2(last.position[3 * a], last.position[3 * a + 1]));
    }
  }
  EXPECT_GT(n_new, 50u);  // released at the inlet
  EXPECT_EQ(n_kept_vertices,
            static_cast<std::size_t>(n_kind(first, 1) + n_kind(first, 2) + n_kind(first, 3)));
  // the re-sort moved particles in the arrays: the ids are not in creation order any more
  EXPECT_FALSE(std::is_sorted(last.id.begin(), last.id.end()));
}

TEST(FlowRun2D, DryRunWritesTheInitialSnapshotAndTheBoundaryAndStops) {
  const auto dir = fresh_dir("dry_run");
  FlowRunOptions options{dir};
  options.dry_run = true;
  ASSERT_EQ(run_flow_2d(parse_scene(kOpenChannel, "open.toml"), options), 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "snapshots" / "snap_00000000.h5"));
  EXPECT_TRUE(std::filesystem::exists(dir / "snapshots" / "boundary.h5"));
  EXPECT_TRUE(std::filesystem::exists(dir / "snapshots.xmf"));
  EXPECT_FALSE(std::filesystem::exists(dir / "checkpoint.h5"));
  EXPECT_FALSE(std::filesystem::exists(dir / "diagnostics.csv"));
  std::ifstream in(dir / "summary.json");
  const auto summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary.at("status"), "dry_run");
}

}  // namespace
}  // namespace sluice
