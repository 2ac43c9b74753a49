// Temperature (temperature_2d.hpp) against closed forms: the USAW Laplacian of a linear T between
// Dirichlet walls is exactly the concentration-deficit term (zero in the bulk), an adiabatic box
// conserves its heat to round-off, a wall of imposed flux q gives the fluid q times its length,
// the heat balance of a step closes, eq. (4), the Boussinesq factor, and flow runs with temperature
// (a restart bit for bit, an inlet's temperature carried in, a heated channel that warms by its
// flux).
#include "temperature_2d.hpp"
#include "test_dirs.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "checkpoint.hpp"
#include "flow_run_2d.hpp"
#include "input_error.hpp"
#include "lattice_fill_2d.hpp"
#include "scene.hpp"
#include "test_scenes.hpp"
#include "usaw_operators.hpp"

namespace sluice {
namespace {

constexpr double kKappa = 0.01;

PolylineSpec line(const std::string& name, std::vector<Vec2> points, bool closed, ThermalBoundarySpec thermal = {}) {
  return PolylineSpec{name, std::move(points), closed, BoundaryKind::wall, true, {}, {}, thermal};
}

// Plates at y = 0 and y = 1, periodic in x over [0, 1], the lattice from the origin (first row at
// y = dr).
UsawDiscretisation2D channel(double dr, const std::vector<PolylineSpec>& walls) {
  Periodicity<2> periodic;
  periodic.periodic[0] = true;
  periodic.lo = Vec2(0.0, 0.0);
  periodic.length = Vec2(1.0, 0.0);
  auto mesh = build_boundary_mesh_2d(walls, dr, "t", periodic);
  const std::vector<FluidRegionSpec> water = {{"water", {{0, 0}, {1, 0}, {1, 1}, {0, 1}}}};
  const auto fluid = fill_fluid_2d(water, mesh, dr, LatticeOptions{}, "t", periodic);
  return make_usaw_discretisation_2d(std::move(mesh), fluid, dr, 2.0 * dr, "t", periodic);
}

std::vector<PolylineSpec> plates(ThermalBoundarySpec bottom, ThermalBoundarySpec top) {
  return {line("bottom", {{0, 0}, {1, 0}}, false, bottom), line("top", {{1, 1}, {0, 1}}, false, top)};
}

TemperatureSpec spec() {
  TemperatureSpec s;
  s.diffusivity = kKappa;
  return s;
}

// For T = c . r the pair part of eq. (12) is 2 c . sum_b V_b grad w_ab, and with the exact wall
// gradient (T_a - T_s) / dr_as = c . n_s (first row at dr, so dr_as is the distance) the boundary
// part is -2 c . sum_s grad gamma_as: L{T} = 2 c . d_a / gamma_a, d_a the concentration deficit,
// which vanishes in the bulk.
TEST(Temperature2D, LaplacianOfALinearFieldBetweenDirichletWallsIsTheDeficitTerm) {
  const double dr = 0.05;
  auto d = channel(dr, plates({0.0, std::nullopt}, {2.0, std::nullopt}));
  Temperature2D t(d, spec(), {{0.0, std::nullopt}, {2.0, std::nullopt}}, dr);
  t.initialise();
  auto& p = d.particles;
  const Vec2 c(0.0, 2.0);
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (p.kind[a] == ParticleKind::free) p.temperature[a] = c.dot(p.position[a]);
  }
  t.set_vertex_temperatures();
  const double scale = kKappa * c.norm() / (2.0 * dr);  // kappa |c| / h
  int bulk = 0, wall = 0;
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (p.kind[a] != ParticleKind::free) continue;
    const Vec2 deficit = concentration_deficit<2>(d.view(), a);
    EXPECT_NEAR(t.diffusion(a), kKappa * 2.0 * c.dot(deficit) / p.gamma[a], 1e-10 * scale) << a;
    if (d.segment_pairs.of(a).empty()) {
      EXPECT_LT(std::abs(t.diffusion(a)), 1e-10 * scale) << "bulk particle " << a;
      ++bulk;
    } else {
      ++wall;
    }
  }
  EXPECT_GT(bulk, 100);
  EXPECT_GT(wall, 100);
}

// sum_a V_a gamma_a dT_a/dt: the free-free pairs cancel, the vertices of adiabatic walls exchange
// nothing (their no-exchange mean), the boundary terms are zero.
TEST(Temperature2D, AdiabaticBoxConservesItsHeatToRoundOff) {
  const double dr = 0.05;
  auto mesh = build_boundary_mesh_2d(std::vector{line("box", {{0, 0}, {1, 0}, {1, 1}, {0, 1}}, true)}, dr, "t");
  const std::vector<FluidRegionSpec> water = {{"water", {{0, 0}, {1, 0}, {1, 1}, {0, 1}}}};
  const auto fluid = fill_fluid_2d(water, mesh, dr, LatticeOptions{std::nullopt, 0.2, 7}, "t");
  auto d = make_usaw_discretisation_2d(std::move(mesh), fluid, dr, 2.0 * dr, "t");
  Temperature2D t(d, spec(), {{}}, dr);
  t.initialise();
  auto& p = d.particles;
  double magnitude = 0.0;
  for (std::size_t a = 0; a < p.size(); ++a) {
    const Vec2 x = p.position[a];
    if (p.kind[a] == ParticleKind::free) p.temperature[a] = std::sin(3.0 * x.x()) * std::cos(2.0 * x.y()) + x.x();
    if (p.kind[a] == ParticleKind::free) magnitude += p.volume[a] * std::abs(p.temperature[a]);
  }
  const double before = t.heat_content();
  const double dt = 0.1 * 4.0 * dr * dr / kKappa;
  double last = before;
  for (int step = 0; step < 20; ++step) {
    t.set_vertex_temperatures();
    const HeatReport r = t.advance(dt);
    EXPECT_NEAR(r.wall_rate, 0.0, 1e-13 * magnitude / dt);
    last = r.content;
  }
  EXPECT_NEAR(last, before, 1e-13 * magnitude);
  // the field did diffuse: its extremes moved in
  double t_max = -1e9;
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (p.kind[a] == ParticleKind::free) t_max = std::max(t_max, p.temperature[a]);
  }
  EXPECT_LT(t_max, 1.99);
}

// A wall of imposed flux q (into the fluid) gives sum_a V_a gamma_a kappa L_a = q |wall|: the
// boundary term of eq. (12) summed is q sum_s 2 sum_a V_a |grad gamma_as| times the flux scale,
// which is |s| / (2 sum_a V_a |grad gamma_as|) (without it the fluid received 63 % of q |wall|). The
// step's balance content^{n+1} - content^n = dt rate is exact.
TEST(Temperature2D, FluxWallGivesTheFluidItsFluxTimesItsLengthAndTheBalanceCloses) {
  const double dr = 0.05, q = 0.3;
  auto d = channel(dr, plates({std::nullopt, q}, {}));
  Temperature2D t(d, spec(), {{std::nullopt, q}, {}}, dr);
  t.initialise();
  const double before = t.heat_content();
  const double dt = 0.1 * 4.0 * dr * dr / kKappa;
  const HeatReport r = t.advance(dt);
  EXPECT_NEAR(r.wall_rate, q * 1.0, 1e-12 * q);
  EXPECT_NEAR(r.content - before, dt * r.wall_rate, 1e-12 * std::abs(dt * r.wall_rate));
  EXPECT_EQ(r.source_rate, 0.0);
}

// eq. (4): G = beta K_T grad T . g, negative where T rises against gravity (stable).
// A Dirichlet wall holds T_w at both its end vertices, whichever polyline owns them. An open
// polyline owns its first vertex; its last is the next polyline's first, so in a cavity of four
// walls (fluid on the left of each) the hot wall's lower corner belongs to the adiabatic bottom and
// the cold wall's upper corner to the top. Those two used to take the no-exchange mean of the fluid
// (the bottom-left one about 0.5 here instead of 1), which lowered the wall gradient of the last
// segment, where the heat flux of a heated cavity is largest. Where two Dirichlet walls meet, the
// corner takes the mean of their values.
TEST(Temperature2D, DirichletWallHoldsBothItsEndVerticesWhoeverOwnsThem) {
  const double dr = 0.1;
  const std::vector<PolylineSpec> walls = {line("hot", {{0, 1}, {0, 0}}, false, {1.0, std::nullopt}),
                                           line("bottom", {{0, 0}, {1, 0}}, false),
                                           line("cold", {{1, 0}, {1, 1}}, false, {0.0, std::nullopt}),
                                           line("top", {{1, 1}, {0, 1}}, false, {3.0, std::nullopt})};
  auto mesh = build_boundary_mesh_2d(walls, dr, "t");
  const std::vector<FluidRegionSpec> air = {{"air", {{0, 0}, {1, 0}, {1, 1}, {0, 1}}}};
  const auto fluid = fill_fluid_2d(air, mesh, dr, LatticeOptions{}, "t");
  auto d = make_usaw_discretisation_2d(std::move(mesh), fluid, dr, 2.0 * dr, "t");
  TemperatureSpec s = spec();
  s.initial = 0.5;
  Temperature2D warm(d, s, {{1.0, std::nullopt}, {}, {0.0, std::nullopt}, {3.0, std::nullopt}}, dr);
  warm.initialise();
  const auto& p = d.particles;
  int corners = 0;
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (p.kind[a] == ParticleKind::free) continue;
    const Vec2 x = p.position[a];
    const auto at = [&](double cx, double cy) { return (x - Vec2(cx, cy)).norm() < 1e-9; };
    if (at(0, 0)) {
      EXPECT_EQ(p.temperature[a], 1.0) << "hot wall's lower end, owned by the adiabatic bottom";
    }
    if (at(1, 0)) {
      EXPECT_EQ(p.temperature[a], 0.0) << "cold wall's lower end";
    }
    if (at(1, 1)) {
      EXPECT_EQ(p.temperature[a], 1.5) << "cold (0) meets top (3): the mean";
    }
    if (at(0, 1)) {
      EXPECT_EQ(p.temperature[a], 2.0) << "top (3) meets hot (1): the mean";
    }
    corners += at(0, 0) + at(1, 0) + at(1, 1) + at(0, 1);
    if (!at(0, 0) && !at(1, 0) && std::abs(x.y()) < 1e-9) {
      EXPECT_NEAR(p.temperature[a], 0.5, 1e-12) << "bottom: the fluid's mean";
    }
  }
  EXPECT_EQ(corners, 4);
}

TEST(Temperature2D, BuoyancyProductionOfEquationFour) {
  EXPECT_DOUBLE_EQ(buoyancy_production(2e-4, 0.5, Vec2(0.0, 3.0), Vec2(0.0, -9.81)), 2e-4 * 0.5 * 3.0 * -9.81);
  EXPECT_LT(buoyancy_production(2e-4, 0.5, Vec2(0.0, 3.0), Vec2(0.0, -9.81)), 0.0);   // stable
  EXPECT_GT(buoyancy_production(2e-4, 0.5, Vec2(0.0, -3.0), Vec2(0.0, -9.81)), 0.0);  // unstable
  EXPECT_EQ(buoyancy_production(2e-4, 0.5, Vec2(3.0, 0.0), Vec2(0.0, -9.81)), 0.0);
}

TEST(Temperature2D, BoussinesqFactorIsOneMinusBetaTimesTheExcess) {
  const double dr = 0.1;
  auto d = channel(dr, plates({}, {}));
  TemperatureSpec s = spec();
  s.initial = 300.0;
  s.reference = 290.0;
  s.expansion = 2e-3;
  Temperature2D t(d, s, {{}, {}}, dr);
  t.initialise();
  EXPECT_NEAR(t.buoyancy_factor(0), 1.0 - 2e-3 * 10.0, 1e-15);
}

// The mean gradient G: dT/dt gains -G . v.
TEST(Temperature2D, MeanGradientAddsMinusGDotV) {
  const double dr = 0.1;
  auto d = channel(dr, plates({}, {}));
  TemperatureSpec s = spec();
  s.mean_gradient = Vec2(0.5, 0.0);
  Temperature2D t(d, s, {{}, {}}, dr);
  t.initialise();
  for (auto& v : d.particles.velocity) v = Vec2(2.0, 0.0);
  EXPECT_NEAR(t.rate(0), -1.0, 1e-14);
}

std::filesystem::path fresh_dir(const std::string& name) {
  return fresh_test_dir("sluice_test_", name);
}

// The periodic Poiseuille channel of test_scenes.hpp with the bottom heated, the top adiabatic and
// buoyancy along the flow.
const std::string kHeatedChannel = R"(
[numerics]
dr = 0.1
[periodic]
x = [0.0, 0.5]
[[boundary]]
name = "bottom"
heat_flux = 0.2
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
[temperature]
diffusivity = 0.05
initial = 1.0
expansion = 0.01
[time]
end = 1.0
[output]
interval = 0.25
)";

TEST(Temperature2D, ResumedRunWithTemperatureReproducesTheUninterruptedOne) {
  const auto whole = fresh_dir("heated_whole"), split = fresh_dir("heated_split");
  ASSERT_EQ(run_flow_2d(parse_scene(kHeatedChannel, "heated.toml"), {whole}), 0);
  ASSERT_EQ(run_flow_2d(parse_scene(kHeatedChannel, "heated.toml", {"time.end=0.5"}), {split}), 0);
  ASSERT_EQ(run_flow_2d(parse_scene(kHeatedChannel, "heated.toml"), {split, true}), 0);
  const auto a = read_checkpoint(whole / "checkpoint.h5");
  const auto b = read_checkpoint(split / "checkpoint.h5");
  for (const char* field : {"temperature", "position", "velocity"}) {
    ASSERT_TRUE(a.real.contains(field)) << field;
    ASSERT_EQ(a.real.at(field).size(), b.real.at(field).size()) << field;
    EXPECT_EQ(std::memcmp(a.real.at(field).data(), b.real.at(field).data(), a.real.at(field).size() * sizeof(double)), 0)
        << field << " differs after the restart";
  }
  // A checkpoint with temperature does not restart the scene without it (and names why).
  const std::string cold = std::string(kHeatedChannel).replace(kHeatedChannel.find("heat_flux = 0.2\n"), 16, "");
  std::string without = cold.substr(0, cold.find("[temperature]")) + cold.substr(cold.find("[time]"));
  EXPECT_THROW(run_flow_2d(parse_scene(without, "heated.toml"), {split, true}), InputError);
}

// The heated channel warms by q |wall| per unit time (the top adiabatic, no source); the balance
// in diagnostics.csv closes step by step up to the particles' motion (gamma at the new positions).
TEST(Temperature2D, HeatedChannelWarmsByItsWallFlux) {
  const auto dir = fresh_dir("heated_balance");
  ASSERT_EQ(run_flow_2d(parse_scene(kHeatedChannel, "heated.toml"), {dir}), 0);
  std::ifstream in(dir / "diagnostics.csv");
  std::string header;
  std::getline(in, header);
  std::vector<std::string> names;
  std::stringstream h(header);
  for (std::string c; std::getline(h, c, ',');) names.push_back(c);
  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
  };
  ASSERT_LT(column("heat_content"), names.size());
  double heat_in = 0.0, first = 0.0, last = 0.0;
  bool first_row = true;
  for (std::string row; std::getline(in, row);) {
    std::vector<double> cells;
    std::stringstream r(row);
    for (std::string c; std::getline(r, c, ',');) cells.push_back(std::stod(c));
    const double dt = cells[column("dt")];
    if (first_row) first = cells[column("heat_content")] - dt * cells[column("heat_rate_walls")], first_row = false;
    heat_in += dt * cells[column("heat_rate_walls")];
    last = cells[column("heat_content")];
    EXPECT_NEAR(cells[column("heat_rate_walls")], 0.2 * 0.5, 1e-12);  // q times the period
  }
  EXPECT_NEAR(last - first, heat_in, 0.01 * heat_in);
}

// The open channel of test_scenes.hpp at T = 0 with an inlet at T = 1 (kappa small): what the
// inlet releases carries its temperature, nothing leaves the range [0, 1], and the fluid warms.
TEST(Temperature2D, InletReleasesParticlesAtItsTemperature) {
  std::string scene = kOpenChannel;
  const std::string inlet = "profile = \"parabolic\"", outlet = "kind = \"pressure\"";
  scene.replace(scene.find(inlet), inlet.size(), inlet + "\ntemperature = 1.0");
  scene += "[temperature]\ndiffusivity = 1e-4\ninitial = 0.0\n";
  const auto dir = fresh_dir("inlet_temperature");
  ASSERT_EQ(run_flow_2d(parse_scene(scene, "inlet.toml"), {dir}), 0);
  const auto c = read_checkpoint(dir / "checkpoint.h5");
  const auto& t = c.real.at("temperature");
  const auto& kind = c.integer.at("kind");
  for (std::size_t a = 0; a < t.size(); ++a) {
    EXPECT_GE(t[a], -1e-12);  // positive weights (negative opening volumes clipped): T stays in [0, 1]
    EXPECT_LE(t[a], 1.0 + 1e-12);
  }
  int hot = 0;
  for (std::size_t a = 0; a < t.size(); ++a) {
    if (kind[a] == 0 && t[a] > 0.9) ++hot;
  }
  EXPECT_GT(hot, 5);  // the released particles, still near T = 1
  std::string both = scene;
  both.replace(both.find(outlet), outlet.size(), outlet + "\ntemperature = 0.5");
  EXPECT_THROW(parse_scene(both, "inlet.toml"), InputError);  // an outlet has zero gradient
}

TEST(Temperature2D, SceneKeysOfTemperatureAreChecked) {
  const std::string base = kHeatedChannel;
  EXPECT_NO_THROW(parse_scene(base, "t.toml"));
  // boundary temperature without [temperature]
  std::string no_table = base.substr(0, base.find("[temperature]")) + base.substr(base.find("[time]"));
  EXPECT_THROW(parse_scene(no_table, "t.toml"), InputError);
  // both conditions on one wall
  std::string both = base;
  both.replace(both.find("heat_flux = 0.2\n"), 16, "heat_flux = 0.2\ntemperature = 1.0\n");
  EXPECT_THROW(parse_scene(both, "t.toml"), InputError);
  EXPECT_THROW(parse_scene(base, "t.toml", {"temperature.diffusivity=-1.0"}), InputError);
  const Scene s = parse_scene(base, "t.toml");
  ASSERT_TRUE(s.flow->temperature);
  EXPECT_EQ(s.flow->temperature->reference, 1.0);  // defaults to the initial temperature
  EXPECT_EQ(*s.boundaries[0].thermal.heat_flux, 0.2);
}

}  // namespace
}  // namespace sluice
