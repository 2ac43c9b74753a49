// k-epsilon (k_epsilon_closure.hpp, wall_function.hpp, k_epsilon_2d.hpp) against closed forms: the
// production of a linear shear flow, the semi-implicit sinks against the exact decay of
// homogeneous turbulence, the log-law u_* solve, eq. (39) against Table 2 and against the depth
// mean of eq. (38), the wall function's stress received by the fluid, and the momentum balance of a
// log-law layer.
#include "k_epsilon_2d.hpp"
#include "test_dirs.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>

#include "checkpoint.hpp"
#include "flow_run_2d.hpp"
#include "input_error.hpp"
#include "k_epsilon_closure.hpp"
#include "lattice_fill_2d.hpp"
#include "log_law_inlet.hpp"
#include "scene.hpp"
#include "test_scenes.hpp"
#include "wall_function.hpp"

namespace sluice {
namespace {

PolylineSpec wall(const std::string& name, std::vector<Vec2> points) {
  return PolylineSpec{name, std::move(points), false, BoundaryKind::wall, true, {}, {}, {}};
}

// Plates at y = 0 and y = 2 H, periodic in x over [0, 1] (first row at y = dr).
UsawDiscretisation2D channel(double dr, double height) {
  Periodicity<2> periodic;
  periodic.periodic[0] = true;
  periodic.lo = Vec2(0.0, 0.0);
  periodic.length = Vec2(1.0, 0.0);
  std::vector<PolylineSpec> walls = {wall("bottom", {{0, 0}, {1, 0}}), wall("top", {{1, height}, {0, height}})};
  auto mesh = build_boundary_mesh_2d(walls, dr, "t", periodic);
  const std::vector<FluidRegionSpec> water = {{"water", {{0, 0}, {1, 0}, {1, height}, {0, height}}}};
  const auto fluid = fill_fluid_2d(water, mesh, dr, LatticeOptions{}, "t", periodic);
  return make_usaw_discretisation_2d(std::move(mesh), fluid, dr, 2.0 * dr, "t", periodic);
}

TEST(KEpsilonClosure, EddyViscosityAndStrainOfALinearShear) {
  const TurbulenceSpec c;
  EXPECT_DOUBLE_EQ(eddy_viscosity(c, 2.0, 0.5), 0.09 * 4.0 / 0.5);
  Mat<2> g;
  g << 0.0, 3.0, 0.0, 0.0;  // u = (3 y, 0): S = |du/dy|
  EXPECT_NEAR(strain_rate(g), 3.0, 1e-15);
  g << 1.0, 0.0, 0.0, -1.0;  // pure strain: 2 S:S = 4
  EXPECT_NEAR(strain_rate(g), 2.0, 1e-15);
  g << 0.0, -1.0, 1.0, 0.0;  // rotation: no strain
  EXPECT_NEAR(strain_rate(g), 0.0, 1e-15);
}

// eq. (3): the linear branch sqrt(C_mu) k S where nu_T S > sqrt(C_mu) k, i.e. S k / eps > 1/sqrt(C_mu).
TEST(KEpsilonClosure, ProductionIsTheSmallerOfItsLinearAndQuadraticForms) {
  const TurbulenceSpec c;
  const double k = 0.5, eps = 0.2;
  const double s_switch = eps / (std::sqrt(c.c_mu) * k);  // where the two forms meet
  EXPECT_NEAR(production(c, k, eps, 0.5 * s_switch), eddy_viscosity(c, k, eps) * std::pow(0.5 * s_switch, 2), 1e-15);
  EXPECT_NEAR(production(c, k, eps, 2.0 * s_switch), std::sqrt(c.c_mu) * k * 2.0 * s_switch, 1e-15);
  EXPECT_NEAR(production(c, k, eps, s_switch), eddy_viscosity(c, k, eps) * s_switch * s_switch, 1e-14);
}

// On the particles: u = (a y, 0) between the plates gives S_a = a on every free particle (the
// gradient renormalised over the free particles is exact for a linear field, wall or not), so P_a
// is eq. (3) with S = a.
TEST(KEpsilon2D, ProductionOfALinearShearFlowOnTheParticles) {
  const double dr = 0.05, shear = 2.5;
  auto d = channel(dr, 1.0);
  TurbulenceSpec c;
  KEpsilon2D model(d, c, FluidProperties{1000.0, 1e-3, Vec2::Zero()}, dr);
  model.initialise();
  auto& p = d.particles;
  for (std::size_t a = 0; a < p.size(); ++a) p.velocity[a] = Vec2(shear * p.position[a].y(), 0.0);
  int n = 0;
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (p.kind[a] != ParticleKind::free) continue;
    const double s = strain_rate(model.velocity_gradient(p.velocity, a));
    EXPECT_NEAR(s, shear, 1e-10 * shear) << "particle at " << p.position[a].transpose();
    ++n;
  }
  EXPECT_GT(n, 300);
}

// Homogeneous decaying turbulence (P = G = D = 0): dk/dt = -eps, deps/dt = -C_eps2 eps^2 / k has
// k = k0 (1 + t/tau)^-m, m = 1 / (C_eps2 - 1), tau = m k0 / eps0. The semi-implicit step of
// eq. (13) is first order in dt: the error at t = 2 tau halves with dt, and is within 1 % at
// dt = tau / 100.
TEST(KEpsilonClosure, SemiImplicitSinksDecayLikeTheExactOde) {
  const TurbulenceSpec c;
  const double k0 = 1.0, eps0 = 0.5;
  const double m = 1.0 / (c.c_eps2 - 1.0), tau = m * k0 / eps0;
  const double t_end = 2.0 * tau;
  const double exact = k0 * std::pow(1.0 + t_end / tau, -m);
  const double exact_eps = (m * k0 / tau) * std::pow(1.0 + t_end / tau, -m - 1.0);
  std::vector<double> errors;
  for (int steps : {100, 200, 400}) {
    KEpsilonValues v{k0, eps0};
    const double dt = t_end / steps;
    for (int i = 0; i < steps; ++i) v = k_epsilon_step(c, v, dt, 0.0, 0.0, 0.0, 0.0);
    errors.push_back(std::abs(v.k / exact - 1.0));
    if (steps == 200) {
      EXPECT_NEAR(v.epsilon / exact_eps, 1.0, 0.02);
    }
  }
  EXPECT_LT(errors[0], 0.01);
  EXPECT_NEAR(errors[0] / errors[1], 2.0, 0.1);
  EXPECT_NEAR(errors[1] / errors[2], 2.0, 0.1);
  // and stays positive at any step: one step of dt = 100 tau
  const KEpsilonValues big = k_epsilon_step(c, {k0, eps0}, 100.0 * tau, 0.0, 0.0, 0.0, 0.0);
  EXPECT_GT(big.k, 0.0);
  EXPECT_GT(big.epsilon, 0.0);
}

// With a constant production P and no diffusion, the step's fixed point is P = eps (k's equation)
// and C_eps1 P = C_eps2 eps (eps's) only together when C_eps1 = C_eps2; with Table 1 eps grows past
// P and k decays: check the fixed point of the step formula itself for C_eps1 = C_eps2.
TEST(KEpsilonClosure, EquilibriumIsAFixedPointOfTheStep) {
  TurbulenceSpec c;
  c.c_eps1 = c.c_eps2;
  const double k = 0.3, eps = 0.7;
  const KEpsilonValues next = k_epsilon_step(c, {k, eps}, 0.37, eps, 0.0, 0.0, 0.0);
  EXPECT_NEAR(next.k, k, 1e-15);
  EXPECT_NEAR(next.epsilon, eps, 1e-15);
}

// The buoyancy term's C_eps3: 1 where G <= 0 (stable stratification destroys), else 0.
TEST(KEpsilonClosure, BuoyancyEntersKAndEpsilonWithCEps3) {
  const TurbulenceSpec c;
  const KEpsilonValues n{1.0, 1.0};
  const double dt = 0.01, G = -0.2;
  const KEpsilonValues a = k_epsilon_step(c, n, dt, 0.0, G, 0.0, 0.0);
  EXPECT_NEAR(a.k, (1.0 + dt * G) / (1.0 + dt), 1e-15);
  EXPECT_NEAR(a.epsilon, (1.0 + dt * G) / (1.0 + dt * c.c_eps2), 1e-15);
  const KEpsilonValues b = k_epsilon_step(c, n, dt, 0.0, -G, 0.0, 0.0);
  EXPECT_NEAR(b.epsilon, 1.0 / (1.0 + dt * c.c_eps2), 1e-15);
}

// u_* recovered from u_t = u_* (ln(y u_*/nu)/kappa + C_r) over y+ from 12 to 1e5, the sublayer
// below y+_c, and the two meeting at y+_c = 11.0 (continuous).
TEST(WallFunction, ShearVelocitySolvesTheLogLaw) {
  const TurbulenceSpec c;
  const double nu = 1e-3, y = 0.05;
  const double y_c = sublayer_edge(c);
  EXPECT_NEAR(y_c, std::log(y_c) / c.kappa + c.c_r, 1e-12);
  EXPECT_NEAR(y_c, 11.0, 0.1);
  for (double y_plus : {12.0, 30.0, 100.0, 1e3, 1e4, 1e5}) {
    const double u_star = y_plus * nu / y;
    const double u_t = u_star * (std::log(y_plus) / c.kappa + c.c_r);
    EXPECT_NEAR(wall_shear_velocity(c, u_t, y, nu), u_star, 1e-12 * u_star) << "y+ = " << y_plus;
  }
  for (double y_plus : {0.5, 3.0, 10.0}) {
    const double u_star = y_plus * nu / y;
    EXPECT_NEAR(wall_shear_velocity(c, u_star * y_plus, y, nu), u_star, 1e-12 * u_star) << "y+ = " << y_plus;
  }
  const double u_star_c = y_c * nu / y, u_c = u_star_c * y_c;
  EXPECT_NEAR(wall_shear_velocity(c, u_c * (1 + 1e-9), y, nu), wall_shear_velocity(c, u_c * (1 - 1e-9), y, nu),
              1e-7 * u_star_c);
  EXPECT_EQ(wall_shear_velocity(c, 0.0, y, nu), 0.0);
}

// eq. (39) is the depth mean of eq. (38)'s u over (0, d) (midpoint rule on a log grid), and solved
// for u_* it gives the shear velocities of the paper's Table 2 (to its three digits).
TEST(WallFunction, DepthMeanShearVelocityIsEq39AndTable2) {
  const TurbulenceSpec c;
  const double nu = 1e-6;
  EXPECT_NEAR(depth_mean_shear_velocity(c, 0.21, 0.547, nu), 0.0089, 0.00005);
  // H/Hd = 1.33: with Table 2's rounded U = 0.72 eq. (39) gives 0.02666 (0.0267); with U = q / d =
  // 0.560 / 0.78 = 0.7179 it gives 0.02659, the table's 0.0266
  EXPECT_NEAR(depth_mean_shear_velocity(c, 0.560 / 0.78, 0.78, nu), 0.0266, 0.00005);
  const double u_star = 0.02, d = 0.5;
  // int_0^d ln(z) dz by an exact antiderivative: the mean of u(z) = u_*((ln z + ln(u_*/nu))/kappa + C_r)
  const double mean_ln = std::log(d) - 1.0;
  const double U = u_star * ((mean_ln + std::log(u_star / nu)) / c.kappa + c.c_r);
  EXPECT_NEAR(depth_mean_shear_velocity(c, U, d, nu), u_star, 1e-12 * u_star);
  // and the depth mean by quadrature of log_law_profile (log-spaced midpoints, from y+ = 1e-3)
  double sum = 0.0;
  const int n = 20000;
  const double lo = std::log(1e-9), hi = std::log(d);
  for (int i = 0; i < n; ++i) {
    const double z0 = std::exp(lo + (hi - lo) * i / n), z1 = std::exp(lo + (hi - lo) * (i + 1) / n);
    const double z = 0.5 * (z0 + z1);
    sum += (z1 - z0) * u_star * (std::log(z * u_star / nu) / c.kappa + c.c_r);
  }
  EXPECT_NEAR(sum / d, U, 1e-5 * U);
}

TEST(WallFunction, Eq38Profiles) {
  const TurbulenceSpec c;
  const double u_star = 0.02, nu = 1e-6, d = 0.5, y = 0.1;
  const LogLawState s = log_law_profile(c, u_star, y, d, nu);
  EXPECT_NEAR(s.u, u_star * (std::log(y * u_star / nu) / 0.41 + 5.2), 1e-15);
  EXPECT_NEAR(s.k, u_star * u_star / 0.3 * 0.8, 1e-15);
  EXPECT_NEAR(s.epsilon, std::pow(u_star, 3) / (0.41 * y) * 0.8, 1e-15);
  EXPECT_NEAR(log_law_profile(c, u_star, 0.45, d, nu, 0.2).k, u_star * u_star / 0.3 * 0.2, 1e-15);
}

// A log-law velocity u = u_* (ln(y+)/kappa + C_r) (y the distance to the nearer plate) makes every
// particle-segment pair's u_*,as equal u_*, so the fluid receives the stress u_*^2 on both plates:
// the report's shear velocity is u_* to round-off (the scale c_s at work), and the first row's
// wall-function u_* is u_* too.
TEST(KEpsilon2D, WallFunctionGivesTheFluidTheLogLawStress) {
  // u_* != 1, so that u_*^2 and u_* differ (with u_* = 1 a stress of u_* passed); y+ = 500 at the
  // first row, in the log region
  const double dr = 0.1, height = 2.0, nu = 1e-5, u_star = 0.05;
  auto d = channel(dr, height);
  TurbulenceSpec c;
  KEpsilon2D model(d, c, FluidProperties{1000.0, nu, Vec2::Zero()}, dr);
  model.initialise();
  auto& p = d.particles;
  for (std::size_t a = 0; a < p.size(); ++a) {
    const double y = std::min(p.position[a].y(), height - p.position[a].y());
    p.velocity[a] = p.kind[a] == ParticleKind::free
                        ? Vec2(u_star * (std::log(y * u_star / nu) / c.kappa + c.c_r), 0.0)
                        : Vec2::Zero();
  }
  model.update_eddy_viscosity();
  const TurbulenceReport r = model.report(p.velocity);
  EXPECT_NEAR(r.wall_length, 2.0, 1e-12);
  EXPECT_NEAR(r.u_star(), u_star, 1e-12);
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (p.kind[a] != ParticleKind::free || p.position[a].y() > 1.5 * dr) continue;
    double y = 0.0;
    EXPECT_NEAR(model.first_row_shear_velocity(p.velocity, a, y), u_star, 1e-12);
    EXPECT_NEAR(y, dr, 1e-12);
  }
}

// The start of eq. (38): velocities, k and epsilon from the nearest plate's distance, nu_T = 0 on
// the vertex particles and C_mu k^2 / eps = kappa u_* y (1 - y/d) on the free ones.
TEST(KEpsilon2D, LogLawStartAndEddyViscosity) {
  const double dr = 0.1, height = 2.0, nu = 1e-3;
  auto d = channel(dr, height);
  TurbulenceSpec c;
  c.log_law_u_star = 1.0;
  c.log_law_depth = 1.0;
  KEpsilon2D model(d, c, FluidProperties{1000.0, nu, Vec2::Zero()}, dr);
  model.initialise();
  const auto& p = d.particles;
  ASSERT_TRUE(p.has_turbulence);
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (p.kind[a] != ParticleKind::free) {
      EXPECT_EQ(model.eddy_viscosity()[a], 0.0);
      continue;
    }
    const double y = std::min(p.position[a].y(), height - p.position[a].y());
    EXPECT_NEAR(p.velocity[a].x(), std::log(y / nu) / c.kappa + c.c_r, 1e-12);
    EXPECT_NEAR(model.eddy_viscosity()[a], c.kappa * y * std::max(1.0 - y, 0.1), 1e-12);
  }
}

std::filesystem::path fresh_dir(const std::string& name) {
  return fresh_test_dir("sluice_test_", name);
}

// The turbulent channel of verification/turbulent_channel, short.
const std::string kTurbulentChannel = R"(
[numerics]
dr = 0.2
[periodic]
x = [0.0, 1.0]
[[boundary]]
name = "bottom"
points = [[0.0, 0.0], [1.0, 0.0]]
[[boundary]]
name = "top"
points = [[1.0, 2.0], [0.0, 2.0]]
[[fluid]]
name = "water"
box = { min = [0.0, 0.0], max = [1.0, 2.0] }
[fluid_properties]
nu = 1e-3
gravity = [1.0, 0.0]
[turbulence]
model = "k-epsilon"
log_law_u_star = 1.0
log_law_depth = 1.0
[time]
end = 0.1
[output]
interval = 0.05
)";

// k and epsilon in the checkpoint: a resumed run reproduces the uninterrupted one bit for bit, and
// a checkpoint with k does not restart the scene without [turbulence] (and names why).
TEST(KEpsilon2D, ResumedTurbulentRunReproducesTheUninterruptedOne) {
  const auto whole = fresh_dir("keps_whole"), split = fresh_dir("keps_split");
  ASSERT_EQ(run_flow_2d(parse_scene(kTurbulentChannel, "keps.toml"), {whole}), 0);
  ASSERT_EQ(run_flow_2d(parse_scene(kTurbulentChannel, "keps.toml", {"time.end=0.05"}), {split}), 0);
  ASSERT_EQ(run_flow_2d(parse_scene(kTurbulentChannel, "keps.toml"), {split, true}), 0);
  const auto a = read_checkpoint(whole / "checkpoint.h5");
  const auto b = read_checkpoint(split / "checkpoint.h5");
  for (const char* field : {"k", "epsilon", "position", "velocity"}) {
    ASSERT_TRUE(a.real.contains(field)) << field;
    ASSERT_EQ(a.real.at(field).size(), b.real.at(field).size()) << field;
    EXPECT_EQ(std::memcmp(a.real.at(field).data(), b.real.at(field).data(), a.real.at(field).size() * sizeof(double)), 0)
        << field << " differs after the restart";
  }
  std::string laminar = kTurbulentChannel.substr(0, kTurbulentChannel.find("[turbulence]")) +
                        kTurbulentChannel.substr(kTurbulentChannel.find("[time]"));
  EXPECT_THROW(run_flow_2d(parse_scene(laminar, "keps.toml"), {split, true}), InputError);
}

// Off, nothing exists: a laminar scene's particles carry no k or epsilon (no field in the
// checkpoint); on, the keys are checked.
TEST(KEpsilon2D, OnlyTheSceneThatAsksCarriesKAndEpsilon) {
  std::string laminar = kTurbulentChannel.substr(0, kTurbulentChannel.find("[turbulence]")) +
                        kTurbulentChannel.substr(kTurbulentChannel.find("[time]"));
  const auto dir = fresh_dir("keps_laminar");
  ASSERT_EQ(run_flow_2d(parse_scene(laminar, "laminar.toml"), {dir}), 0);
  const auto c = read_checkpoint(dir / "checkpoint.h5");
  EXPECT_FALSE(c.real.contains("k"));
  EXPECT_FALSE(c.real.contains("epsilon"));
  EXPECT_THROW(parse_scene(kTurbulentChannel, "t.toml", {"turbulence.model=\"k-omega\""}), InputError);
  EXPECT_THROW(parse_scene(kTurbulentChannel, "t.toml", {"turbulence.c_mu=-1.0"}), InputError);
  std::string depthless = kTurbulentChannel;
  depthless.replace(depthless.find("log_law_depth = 1.0\n"), 20, "");
  EXPECT_THROW(parse_scene(depthless, "t.toml"), InputError);
  const Scene s = parse_scene(kTurbulentChannel, "t.toml");
  ASSERT_TRUE(s.flow->turbulence);
  EXPECT_EQ(s.flow->turbulence->c_mu, 0.09);
  EXPECT_EQ(s.flow->turbulence->c_eps2, 1.92);
  EXPECT_EQ(s.flow->turbulence->sigma_eps, 1.3);
}

// The open channel of test_scenes.hpp with k-epsilon: the particles an inlet releases carry its
// vertices' k and epsilon (positive, finite), and the run stays finite.
TEST(KEpsilon2D, OpeningsReleaseParticlesWithKAndEpsilon) {
  std::string scene = kOpenChannel;
  scene += "[turbulence]\nmodel = \"k-epsilon\"\ninitial_k = 1e-3\ninitial_epsilon = 1e-4\n";
  const auto dir = fresh_dir("keps_open");
  ASSERT_EQ(run_flow_2d(parse_scene(scene, "open.toml"), {dir}), 0);
  const auto c = read_checkpoint(dir / "checkpoint.h5");
  const auto& k = c.real.at("k");
  const auto& eps = c.real.at("epsilon");
  const auto& id = c.integer.at("id");
  // the ids from before the first release: those of a run of one step
  const auto first = fresh_dir("keps_open_first");
  ASSERT_EQ(run_flow_2d(parse_scene(scene, "open.toml", {"time.end=0.001"}), {first}), 0);
  const auto initial_ids = read_checkpoint(first / "checkpoint.h5").counters.at("next_id");
  int created = 0;
  for (std::size_t a = 0; a < k.size(); ++a) {
    EXPECT_TRUE(std::isfinite(k[a]) && k[a] > 0.0) << a;
    EXPECT_TRUE(std::isfinite(eps[a]) && eps[a] > 0.0) << a;
    if (id[a] >= initial_ids) ++created;
  }
  EXPECT_GT(created, 20);  // the inlet released particles, all with k, epsilon > 0
}

// Eq. (39) solved for u_* by Newton's method (wall_function.hpp) converges to round-off over the
// Reynolds numbers U d / nu from 1e2 to 1e7 (Table 2's are 1.1e5 and 5.6e5); and the log-law inlet
// (log_law_inlet.hpp): its u integrates over (0, d) to U d (eq. 39) less the viscous sublayer's
// deficit nu (y_c^2 / 2 - y_c / kappa), y_c = 11 where the sublayer replaces the log law, and
// its vertices carry k = u_*^2 / sqrt(C_mu) (1 - z / d), which is u_*^2 / sqrt(C_mu) at the wall row
// (z -> 0), and epsilon = u_*^3 / (kappa z) (1 - z / d).
TEST(LogLawInlet, Eq39ConvergesAndTheProfileIntegratesToTheDischarge) {
  const TurbulenceSpec c;
  for (const double re : {1e2, 1e3, 1e4, 1.15e5, 5.6e5, 1e6, 1e7}) {
    const double d = 0.5, nu = 1e-6, U = re * nu / d;
    const double u_star = depth_mean_shear_velocity(c, U, d, nu);
    EXPECT_LT(std::abs(eq39_residual(c, u_star, U, d, nu)), 1e-13) << re;
  }
  OpeningSpec spec;
  spec.profile = OpeningSpec::Profile::log_law;
  spec.speed = 0.21;
  spec.depth = 0.547;  // Table 2, H/Hd = 0.5
  const LogLawInlet inlet(spec);
  EXPECT_NEAR(inlet.u_star, 0.0089, 0.00005);
  double q = 0.0;
  const int n = 40000;
  const double lo = std::log(1e-9), hi = std::log(spec.depth);
  for (int i = 0; i < n; ++i) {
    const double z0 = std::exp(lo + (hi - lo) * i / n), z1 = std::exp(lo + (hi - lo) * (i + 1) / n);
    q += (z1 - z0) * inlet.speed(0.5 * (z0 + z1));
  }
  // eq. (39) integrates the log law down to z = 0; below y+_c the sublayer's u+ = y+ replaces it, and
  // the flux it removes is nu int_0^{y_c} (ln(y+)/kappa + C_r - y+) dy+ = nu (y_c^2 / 2 - y_c / kappa)
  // (y_c (ln(y_c)/kappa + C_r) = y_c^2 at the crossing): 3.4e-5 m^2/s here, 3e-4 of q
  const double y_c = sublayer_edge(c);
  const double deficit = 1e-6 * (0.5 * y_c * y_c - y_c / c.kappa);
  EXPECT_NEAR(0.21 * 0.547 - q, deficit, 1e-6 * 0.21 * 0.547);
  EXPECT_EQ(inlet.speed(0.6), 0.0);  // dry above d
  EXPECT_EQ(inlet.speed(0.0), 0.0);
  const double k_wall = inlet.u_star * inlet.u_star / std::sqrt(0.09);
  EXPECT_NEAR(inlet.state(1e-9).k, k_wall, 1e-8 * k_wall);  // the wall row
  EXPECT_NEAR(inlet.state(0.1).k, k_wall * (1.0 - 0.1 / 0.547), 1e-15);
  EXPECT_NEAR(inlet.state(0.1).epsilon, std::pow(inlet.u_star, 3) / (0.41 * 0.1) * (1.0 - 0.1 / 0.547), 1e-15);
}

// With k-epsilon on, the vertices of a log-law inlet hold eq. (38)'s k and epsilon at their height
// (the first row above the bed: u_*^2 / sqrt(C_mu) (1 - dr / d)), the dry ones above d the
// no-exchange means, and a run releases particles that carry them.
TEST(LogLawInlet, InletVerticesHoldTheKAndEpsilonOfEq38) {
  std::string scene = R"(
[numerics]
dr = 0.1
[[boundary]]
name = "bottom"
points = [[0.0, 0.0], [2.0, 0.0]]
[[boundary]]
name = "outlet"
kind = "pressure"
points = [[2.0, 0.0], [2.0, 1.0]]
[[boundary]]
name = "top"
points = [[2.0, 1.0], [0.0, 1.0]]
[[boundary]]
name = "inlet"
kind = "velocity"
profile = "log_law"
speed = 0.5
depth = 0.75
points = [[0.0, 1.0], [0.0, 0.0]]
[[fluid]]
name = "water"
box = { min = [0.0, 0.0], max = [2.0, 1.0] }
[fluid_properties]
nu = 1e-3
gravity = [0.0, -9.81]
[time]
end = 0.3
[turbulence]
model = "k-epsilon"
initial_k = 1e-4
initial_epsilon = 1e-4
)";
  const Scene s = parse_scene(scene, "inlet.toml");
  auto mesh = build_boundary_mesh_2d(s.boundaries, 0.1, s.source);
  const auto fluid = fill_fluid_2d(s.fluids, mesh, 0.1, s.lattice, s.source);
  auto d = make_usaw_discretisation_2d(std::move(mesh), fluid, 0.1, s.numerics.h(), s.source);
  d.refresh();
  KEpsilon2D model(d, *s.flow->turbulence, s.flow->fluid, 0.1);
  model.initialise();
  const LogLawInlet inlet(s.boundaries.at(3).opening);
  const double k_wall = inlet.u_star * inlet.u_star / std::sqrt(0.09);
  int checked = 0;
  const auto& p = d.particles;
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (p.kind[a] != ParticleKind::vertex) continue;
    const auto v = static_cast<std::size_t>(p.vertex_id[a]);
    if (d.mesh.vertex_kind[v] != BoundaryKind::velocity) continue;
    const double z = p.position[a].y();
    if (z > 0.75) continue;
    EXPECT_NEAR(p.k[a], k_wall * (1.0 - z / 0.75), 1e-14 * k_wall) << z;
    EXPECT_NEAR(p.epsilon[a], std::pow(inlet.u_star, 3) / (0.41 * z) * (1.0 - z / 0.75), 1e-12) << z;
    ++checked;
  }
  EXPECT_EQ(checked, 7);
  const auto dir = fresh_dir("keps_log_law_inlet");
  ASSERT_EQ(run_flow_2d(s, {dir}), 0);
  const auto c = read_checkpoint(dir / "checkpoint.h5");
  const auto& k = c.real.at("k");
  for (std::size_t a = 0; a < k.size(); ++a) EXPECT_TRUE(std::isfinite(k[a]) && k[a] > 0.0) << a;
}

}  // namespace
}  // namespace sluice
