// The implicit viscous step (issue 14, item 5): (I - dt nu L) v~ = v^n + dt f with L the USAW
// Laplacian of eq. (12) and the wall shear of eqs (20), (21), as viscous_term_2d.hpp evaluates it.
#include "implicit_viscous_2d.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "boundary_mesh_2d.hpp"
#include "checkpoint.hpp"
#include "flow_run_2d.hpp"
#include "input_error.hpp"
#include "lattice_fill_2d.hpp"
#include "projection_step_2d.hpp"
#include "resource_estimate.hpp"
#include "scene.hpp"
#include "test_dirs.hpp"
#include "test_scenes.hpp"
#include "usaw_discretisation_2d.hpp"
#include "viscous_term_2d.hpp"

namespace sluice {
namespace {

constexpr double kDr = 0.05;

// Plates at y = 0 (sliding at u_bottom) and y = 1 (u_top), periodic in x over 0.5.
UsawDiscretisation2D channel(double u_bottom, double u_top) {
  Periodicity<2> periodicity;
  periodicity.periodic[0] = true;
  periodicity.lo = Vec2(0.0, 0.0);
  periodicity.length = Vec2(0.5, 0.0);
  std::vector<PolylineSpec> walls(2);
  walls[0].name = "bottom";
  walls[0].points = {{0.0, 0.0}, {0.5, 0.0}};
  walls[0].wall_velocity = Vec2(u_bottom, 0.0);
  walls[1].name = "top";
  walls[1].points = {{0.5, 1.0}, {0.0, 1.0}};
  walls[1].wall_velocity = Vec2(u_top, 0.0);
  const std::vector<FluidRegionSpec> water = {{"water", {{0, 0}, {0.5, 0}, {0.5, 1.0}, {0, 1.0}}}};
  auto mesh = build_boundary_mesh_2d(walls, kDr, "t", periodicity);
  const auto fluid = fill_fluid_2d(water, mesh, kDr, LatticeOptions{}, "t", periodicity);
  return make_usaw_discretisation_2d(std::move(mesh), fluid, kDr, 2.0 * kDr, "t", periodicity);
}

// A box with a wall (bottom, left), a velocity opening (right) and a pressure opening (top): every
// kind of segment term of the matrix.
UsawDiscretisation2D box_with_openings() {
  std::vector<PolylineSpec> lines(4);
  lines[0].name = "walls";
  lines[0].points = {{0.0, 1.0}, {0.0, 0.0}, {1.0, 0.0}};
  lines[1].name = "inlet";
  lines[1].kind = BoundaryKind::velocity;
  lines[1].points = {{1.0, 0.0}, {1.0, 0.5}};
  lines[2].name = "corner";
  lines[2].points = {{1.0, 0.5}, {1.0, 1.0}, {0.5, 1.0}};
  lines[3].name = "outlet";
  lines[3].kind = BoundaryKind::pressure;
  lines[3].points = {{0.5, 1.0}, {0.0, 1.0}};
  const std::vector<FluidRegionSpec> water = {{"water", {{0, 0}, {1, 0}, {1, 1}, {0, 1}}}};
  auto mesh = build_boundary_mesh_2d(lines, kDr, "t");
  const auto fluid = fill_fluid_2d(water, mesh, kDr, LatticeOptions{}, "t");
  return make_usaw_discretisation_2d(std::move(mesh), fluid, kDr, 2.0 * kDr, "t");
}

// A smooth field that is not an eigenfunction of L, on the free particles; the vertex particles
// keep the discretisation's values (their wall's velocity) unless every_particle.
std::vector<Vec2> smooth_field(const UsawDiscretisation2D& d, bool every_particle = false) {
  const auto& p = d.particles;
  std::vector<Vec2> v(p.velocity.begin(), p.velocity.end());
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (p.kind[a] != ParticleKind::free && !every_particle) continue;
    const Vec2 x = p.position[a];
    v[a] = Vec2(std::sin(3.0 * x.y()) + 0.3 * x.y() * x.y(), 0.2 * std::cos(2.0 * x.y() + 1.0) * (1.0 + x.x()));
  }
  return v;
}

bool is_free(const UsawDiscretisation2D& d, std::size_t a) { return d.particles.kind[a] == ParticleKind::free; }

// (A u)_a, row a of the assembled matrix times u.
Vec2 row_times(const SparseSystem& A, std::span<const Vec2> u, std::size_t a) {
  Vec2 sum = Vec2::Zero();
  for (std::int64_t k = A.row_start[a]; k < A.row_start[a + 1]; ++k) sum += A.value[k] * u[A.column[k]];
  return sum;
}

// The matrix is the explicit operator: for any field u (the vertex values the Dirichlet data),
// (A u)_a - (b_a - e_a) = u_a - dt nu L{u}_a on every free particle, with e the explicit part.
void expect_matrix_is_the_explicit_operator(const UsawDiscretisation2D& d, const std::vector<Vec2>& u) {
  const double nu = 0.7, dt = 3e-3;
  const std::vector<Vec2> zero(u.size(), Vec2::Zero());
  ImplicitViscousSystem system;
  assemble_implicit_viscous_2d(d, u, zero, nu, dt, kDr, system);
  ASSERT_EQ(system.matrix.n_rows(), u.size());
  int n_free = 0;
  for (std::size_t a = 0; a < u.size(); ++a) {
    const Vec2 Au = row_times(system.matrix, u, a);
    if (!is_free(d, a)) {
      EXPECT_EQ(Au, u[a]);  // identity row, its own value on the right
      EXPECT_EQ(Vec2(system.rhs_x[a], system.rhs_y[a]), u[a]);
      continue;
    }
    ++n_free;
    const Vec2 lhs = Au - Vec2(system.rhs_x[a], system.rhs_y[a]);
    const Vec2 expected = u[a] - dt * nu * velocity_laplacian_2d(d, u, a, kDr);
    EXPECT_NEAR(lhs.x(), expected.x(), 1e-12 * (1.0 + u[a].norm())) << "particle " << a;
    EXPECT_NEAR(lhs.y(), expected.y(), 1e-12 * (1.0 + u[a].norm())) << "particle " << a;
  }
  EXPECT_GT(n_free, 100);
}

TEST(ImplicitViscous2D, TheMatrixIsTheExplicitLaplacianWithItsWallTermsOnAMovingWallChannel) {
  const auto d = channel(0.3, -0.2);
  expect_matrix_is_the_explicit_operator(d, smooth_field(d));
}

TEST(ImplicitViscous2D, TheMatrixIsTheExplicitLaplacianAtWallsAndBothKindsOfOpening) {
  const auto d = box_with_openings();
  // the velocity opening's u_s is the mean of its vertex values: give them values too
  expect_matrix_is_the_explicit_operator(d, smooth_field(d, /*every_particle=*/true));
}

// v~ = v + dt (nu L{v} + f), the explicit predictor of projection_step_2d.cpp.
std::vector<Vec2> explicit_prediction(const UsawDiscretisation2D& d, const std::vector<Vec2>& v, double nu,
                                      double dt, const Vec2& f) {
  std::vector<Vec2> out = v;
  for (std::size_t a = 0; a < v.size(); ++a) {
    if (is_free(d, a)) out[a] = v[a] + dt * (nu * velocity_laplacian_2d(d, v, a, kDr) + f);
  }
  return out;
}

std::vector<Vec2> implicit_prediction(const UsawDiscretisation2D& d, const std::vector<Vec2>& v, double nu,
                                      double dt, const Vec2& f, SolveReport* report = nullptr) {
  std::vector<Vec2> explicit_part = v;
  for (std::size_t a = 0; a < v.size(); ++a) {
    if (is_free(d, a)) explicit_part[a] = v[a] + dt * f;
  }
  ImplicitViscousSystem system;
  assemble_implicit_viscous_2d(d, v, explicit_part, nu, dt, kDr, system);
  auto solver = make_linear_solver(implicit_viscous_solver_options());
  std::vector<Vec2> out = v;  // warm start from v^n
  const SolveReport r = solve_implicit_viscous_2d(*solver, system, out);
  EXPECT_TRUE(r.converged) << r.message;
  if (report) *report = r;
  return out;
}

TEST(ImplicitViscous2D, TheSolutionSatisfiesTheImplicitEquationToTheSolverTolerance) {
  const auto d = channel(0.3, -0.2);
  const auto v = smooth_field(d);
  const double nu = 0.1;
  const Vec2 f(0.8, -0.1);
  // dt at 10x the explicit limit 0.125 h^2 / nu (h = 2 dr)
  const double dt = 10.0 * 0.125 * 4.0 * kDr * kDr / nu;
  SolveReport report;
  const auto w = implicit_prediction(d, v, nu, dt, f, &report);
  EXPECT_LE(report.relative_residual, 1e-10);
  EXPECT_GT(report.iterations, 0);
  // w - dt nu L{w} = v + dt f with L evaluated by the explicit operator on the solution
  double residual = 0.0, scale = 0.0;
  for (std::size_t a = 0; a < v.size(); ++a) {
    if (!is_free(d, a)) continue;
    const Vec2 rhs = v[a] + dt * f;
    residual += (w[a] - dt * nu * velocity_laplacian_2d(d, w, a, kDr) - rhs).squaredNorm();
    scale += rhs.squaredNorm();
  }
  EXPECT_LE(std::sqrt(residual / scale), 1e-9);
  // the step changed the field: the test is not of a trivial solve
  double change = 0.0;
  for (std::size_t a = 0; a < v.size(); ++a) change = std::max(change, (w[a] - v[a]).norm());
  EXPECT_GT(change, 1e-2);
}

TEST(ImplicitViscous2D, ImplicitAndExplicitPredictorsAgreeToSecondOrderInDtPerStep) {
  // v_imp - v_exp = dt^2 nu^2 L{L{v}} + O(dt^3): halving dt divides the difference by about 4.
  const auto d = channel(0.3, -0.2);
  const auto v = smooth_field(d);
  const double nu = 0.1;
  const Vec2 f(0.8, 0.0);
  const double dt_limit = 0.125 * 4.0 * kDr * kDr / nu;
  const auto difference = [&](double dt) {
    const auto e = explicit_prediction(d, v, nu, dt, f);
    const auto i = implicit_prediction(d, v, nu, dt, f);
    double sum = 0.0;
    for (std::size_t a = 0; a < v.size(); ++a) {
      if (is_free(d, a)) sum += (i[a] - e[a]).squaredNorm();
    }
    return std::sqrt(sum);
  };
  const double at_dt = difference(0.1 * dt_limit), at_half = difference(0.05 * dt_limit);
  ASSERT_GT(at_half, 0.0);
  const double ratio = at_dt / at_half;
  EXPECT_GE(ratio, 3.0) << "difference " << at_dt << " at dt, " << at_half << " at dt/2";
  EXPECT_LE(ratio, 4.5) << "difference " << at_dt << " at dt, " << at_half << " at dt/2";
}

TEST(ImplicitViscous2D, TheSceneKeyIsReadAndRefusedWithKEpsilon) {
  EXPECT_EQ(parse_scene(kChannel, "c.toml").flow->time.viscous_step, ViscousStep::explicit_step);
  EXPECT_EQ(parse_scene(kChannel, "c.toml", {"time.viscous_step=\"implicit\""}).flow->time.viscous_step,
            ViscousStep::implicit_step);
  const auto error_of = [](const std::string& text, const std::vector<std::string>& sets) -> std::string {
    try {
      parse_scene(text, "c.toml", sets);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  const std::string bad = error_of(kChannel, {"time.viscous_step=\"crank\""});
  EXPECT_NE(bad.find("c.toml: key 'time.viscous_step' = \"crank\""), std::string::npos) << bad;
  const std::string turbulent = error_of(kChannel + "[turbulence]\nmodel = \"k-epsilon\"\n", {"time.viscous_step=\"implicit\""});
  EXPECT_NE(turbulent.find("'time.viscous_step'"), std::string::npos) << turbulent;
  EXPECT_NE(turbulent.find("turbulence"), std::string::npos) << turbulent;
}

TEST(ImplicitViscous2D, TheTimeStepLosesOnlyTheViscousLimit) {
  // At rest (no CFL limit) with g = 0.8 along x, h = 0.1: force 0.25 sqrt(h / g) = 0.0884 s,
  // viscous 0.125 h^2 / nu = 0.0125 s at nu = 0.1.
  auto d = channel(0.0, 0.0);
  FlowSpec flow;
  flow.fluid.nu = 0.1;
  flow.fluid.gravity = Vec2(0.8, 0.0);
  const double h = 2.0 * kDr, viscous = 0.125 * h * h / 0.1, force = 0.25 * std::sqrt(h / 0.8);
  EXPECT_DOUBLE_EQ(ProjectionStep2D(d, flow, kDr).allowed_dt(), viscous);
  flow.time.viscous_step = ViscousStep::implicit_step;
  EXPECT_DOUBLE_EQ(ProjectionStep2D(d, flow, kDr).allowed_dt(), force);
  flow.time.dt_max = 0.01;
  EXPECT_DOUBLE_EQ(ProjectionStep2D(d, flow, kDr).allowed_dt(), 0.01);
  flow.time.dt_max = std::numeric_limits<double>::infinity();
  // with temperature the explicit heat equation keeps its limit on kappa
  TemperatureSpec heat;
  heat.diffusivity = 0.05;
  flow.temperature = heat;
  EXPECT_DOUBLE_EQ(ProjectionStep2D(d, flow, kDr, std::vector<ThermalBoundarySpec>(2)).allowed_dt(),
                   0.125 * h * h / 0.05);
}

TEST(ImplicitViscous2D, TheResourceEstimateDropsTheViscousLimitToo) {
  // kChannel: h = 0.2, nu = 0.1, g = 0.8, output every 0.25 s: viscous 0.05 s, force 0.125 s.
  EXPECT_DOUBLE_EQ(estimate_resources(parse_scene(kChannel, "c.toml")).first_dt, 0.125 * 0.04 / 0.1);
  EXPECT_DOUBLE_EQ(estimate_resources(parse_scene(kChannel, "c.toml", {"time.viscous_step=\"implicit\""})).first_dt,
                   0.25 * std::sqrt(0.2 / 0.8));
}

nlohmann::json summary_of(const std::filesystem::path& dir) {
  std::ifstream in(dir / "summary.json");
  return nlohmann::json::parse(in);
}

TEST(ImplicitViscous2D, AChannelRunDropsTheViscousLimitAndKeepsTheProfile) {
  // kChannel: nu = 0.1, dr = 0.1 (h = 0.2): explicit limit 0.125 h^2 / nu = 0.05; the CFL limit
  // 0.2 h / u_max is 0.04 at u_max = 1 and longer while the flow starts.
  const auto explicit_dir = fresh_test_dir("sluice_test_", "viscous_explicit");
  const auto implicit_dir = fresh_test_dir("sluice_test_", "viscous_implicit");
  const std::vector<std::string> sets = {"time.end=0.5", "output.interval=0.5"};
  auto implicit_sets = sets;
  implicit_sets.push_back("time.viscous_step=\"implicit\"");
  ASSERT_EQ(run_flow_2d(parse_scene(kChannel, "c.toml", sets), {explicit_dir}), 0);
  ASSERT_EQ(run_flow_2d(parse_scene(kChannel, "c.toml", implicit_sets), {implicit_dir}), 0);
  const auto explicit_summary = summary_of(explicit_dir), implicit_summary = summary_of(implicit_dir);
  EXPECT_EQ(explicit_summary.at("n_steps").get<int>(), 10);  // 0.5 / 0.05
  EXPECT_LT(implicit_summary.at("n_steps").get<int>(), 10);
  const auto ve = read_checkpoint(explicit_dir / "checkpoint.h5").real.at("velocity");
  const auto vi = read_checkpoint(implicit_dir / "checkpoint.h5").real.at("velocity");
  ASSERT_EQ(ve.size(), vi.size());
  double diff = 0.0, norm = 0.0;
  for (std::size_t k = 0; k < ve.size(); ++k) {
    diff += (ve[k] - vi[k]) * (ve[k] - vi[k]);
    norm += ve[k] * ve[k];
  }
  // both first order in dt with errors of opposite sign, a few per cent at these steps
  EXPECT_LT(std::sqrt(diff / norm), 0.1);
  EXPECT_GT(norm, 0.0);
}

}  // namespace
}  // namespace sluice
