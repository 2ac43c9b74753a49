// BoomerAMG-preconditioned Bi-CGSTAB (boomeramg_bicgstab.hpp): it solves the PPE of a particle
// scene to UMFPACK's answer, its iteration count stays bounded as a 2-D Laplacian is refined (where
// Jacobi's grows like the square root of the size), its setup is reused and rebuilt by the rule,
// and a flow run with it matches the Jacobi run to the effect of the solver tolerance.
#include "boomeramg_bicgstab.hpp"
#include "test_dirs.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <vector>

#include "checkpoint.hpp"
#include "flow_run_2d.hpp"
#include "lattice_fill_2d.hpp"
#include "linear_solver.hpp"
#include "ppe_assembly_2d.hpp"
#include "scene.hpp"
#include "test_scenes.hpp"

namespace sluice {
namespace {

constexpr double kRho = 1000.0;
constexpr double kDt = 1e-3;
const Vec2 kGravity(0.0, -9.81);

LinearSolverOptions options_for(LinearSolverKind kind, PreconditionerKind preconditioner,
                                double tolerance) {
  LinearSolverOptions options;
  options.kind = kind;
  options.preconditioner = preconditioner;
  options.tolerance = tolerance;
  return options;
}

double relative_difference(const std::vector<double>& x, const std::vector<double>& y) {
  double d = 0.0, s = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    d += (x[i] - y[i]) * (x[i] - y[i]);
    s += y[i] * y[i];
  }
  return std::sqrt(d / s);
}

// The PPE of water up to y = 0.6 in the unit box of walls, its top row the free surface, after a
// prediction that is not at rest (a swirl on top of dt g), so the pressure is not hydrostatic.
PressurePoissonSystem swirling_box_ppe(double dr) {
  const std::vector<PolylineSpec> walls = {
      {"walls", {{0, 0}, {1, 0}, {1, 1}, {0, 1}}, true, BoundaryKind::wall, true, {}, {}, {}}};
  const double level = 0.6;
  const std::vector<FluidRegionSpec> water = {{"water", {{0, 0}, {1, 0}, {1, level}, {0, level}}}};
  auto mesh = build_boundary_mesh_2d(walls, dr, "t");
  const auto fluid = fill_fluid_2d(water, mesh, dr, LatticeOptions{}, "t");
  auto d = make_usaw_discretisation_2d(std::move(mesh), fluid, dr, 2.0 * dr, "t");
  auto& p = d.particles;
  double top = -1.0;
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (p.kind[a] == ParticleKind::free) top = std::max(top, p.position[a].y());
  }
  std::vector<Vec2> predicted, previous_gradient(p.size(), kRho * kGravity);
  for (std::size_t a = 0; a < p.size(); ++a) {
    const Vec2 x = p.position[a];
    p.free_surface[a] = p.kind[a] == ParticleKind::free && x.y() > top - 0.5 * dr ? 1 : 0;
    predicted.push_back(kDt * kGravity +
                        0.05 * Vec2(std::sin(3.0 * x.x()) * std::cos(2.0 * x.y()),
                                    -std::cos(3.0 * x.x()) * std::sin(2.0 * x.y())));
  }
  const OpenBoundaries2D openings(d, kRho, kGravity, dr);
  PressurePoissonSystem system;
  assemble_pressure_poisson_2d(d, openings, PressureOptions{}, kRho, kDt, dr, predicted,
                               previous_gradient, system);
  return system;
}

TEST(BoomerAmgBicgstab, SolvesTheParticlePpeToTheDirectSolution) {
  const PressurePoissonSystem ppe = swirling_box_ppe(0.01);
  ASSERT_GT(ppe.rhs.size(), 5000u);
  const double tolerance = 1e-10;
  std::vector<double> exact(ppe.rhs.size(), 0.0), amg(ppe.rhs.size(), 0.0);
  const auto direct = make_linear_solver(options_for(LinearSolverKind::direct, {}, tolerance))
                          ->solve(ppe.matrix, ppe.rhs, exact);
  ASSERT_TRUE(direct.converged) << direct.message;
  const auto report = make_linear_solver(options_for(LinearSolverKind::bicgstab,
                                                     PreconditionerKind::boomeramg, tolerance))
                          ->solve(ppe.matrix, ppe.rhs, amg);
  std::cout << "  " << ppe.rhs.size() << " rows: " << report.message << "\n";
  ASSERT_TRUE(report.converged) << report.message;
  EXPECT_LE(report.relative_residual, tolerance);
  EXPECT_GT(report.setup_seconds, 0.0);
  // The pressure differs from UMFPACK's by the residual times a condition number well below 1e4.
  EXPECT_LT(relative_difference(amg, exact), 1e-6);
}

// The five-point Laplacian of an n x n grid, its boundary rows Dirichlet (identity), the interior
// rows scaled by -h^2 s(x, y), s from 1 to 2, so that A is non-symmetric as the PPE's rows scaled
// by -gamma_a are; b from u = sin(pi x) sin(2 pi y) + x y.
struct Laplacian {
  SparseSystem A;
  std::vector<double> b;
};

Laplacian dirichlet_laplacian(int n) {
  const double h = 1.0 / (n - 1);
  SparseSystemBuilder builder(n * n, 5 * static_cast<std::int64_t>(n) * n);
  Laplacian l;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int id = j * n + i;
      const double x = i * h, y = j * h;
      builder.begin_row();
      if (i == 0 || j == 0 || i == n - 1 || j == n - 1) {
        builder.add(id, 1.0);
        l.b.push_back(x * y);
      } else {
        const double s = 1.0 + x * y;
        builder.add(id, 4.0 * s);
        for (const int other : {id - 1, id + 1, id - n, id + n}) builder.add(other, -s);
        l.b.push_back(s * 5.0 * M_PI * M_PI * h * h * std::sin(M_PI * x) *
                      std::sin(2.0 * M_PI * y));
      }
      builder.end_row();
    }
  }
  l.A = builder.finish();
  return l;
}

TEST(BoomerAmgBicgstab, IterationsStayBoundedAsTheLaplacianIsRefinedUnlikeJacobis) {
  // N grows 16x from 32^2 to 128^2: Jacobi's count grows about 4x (sqrt of the condition number,
  // which grows like N); the multigrid count must grow by less than 2x.
  const auto iterations = [](PreconditionerKind preconditioner, int n) {
    const Laplacian l = dirichlet_laplacian(n);
    std::vector<double> x(l.b.size(), 0.0);
    const auto report =
        make_linear_solver(options_for(LinearSolverKind::bicgstab, preconditioner, 1e-8))
            ->solve(l.A, l.b, x);
    EXPECT_TRUE(report.converged) << report.message;
    std::cout << "  " << n << "^2 rows: " << report.message << "\n";
    return report.iterations;
  };
  const int amg_coarse = iterations(PreconditionerKind::boomeramg, 32);
  const int amg_mid = iterations(PreconditionerKind::boomeramg, 64);
  const int amg_fine = iterations(PreconditionerKind::boomeramg, 128);
  const int jacobi_coarse = iterations(PreconditionerKind::jacobi, 32);
  const int jacobi_fine = iterations(PreconditionerKind::jacobi, 128);
  RecordProperty(
      "amg_iterations_32_64_128",
      std::to_string(amg_coarse) + " " + std::to_string(amg_mid) + " " + std::to_string(amg_fine));
  EXPECT_LT(amg_fine, 2 * amg_coarse);
  EXPECT_LT(amg_mid, 2 * amg_coarse);
  EXPECT_GT(jacobi_fine, 2.5 * jacobi_coarse);  // the test tells the two apart
  EXPECT_LT(5 * amg_fine, jacobi_fine);
}

TEST(BoomerAmgBicgstab, SetupIsReusedForMaxSolvesAndRebuiltWhenTheSizeChanges) {
  Laplacian l = dirichlet_laplacian(48);
  BoomerAmgBicgstab amg(1e-8, AmgSetupReuse{3, 100.0});
  std::vector<bool> set_up;
  for (int solve = 0; solve < 5; ++solve) {
    // The values change every solve, as the PPE's do every step; the structure does not.
    for (double& v : l.A.value) v *= 1.0 + 0.01 * std::sin(solve + v);
    std::vector<double> x(l.b.size(), 0.0);
    const AmgSolveResult r = amg.solve(l.A, l.b, x, 1000);
    EXPECT_FALSE(r.hypre_error);
    EXPECT_EQ(r.setup_seconds > 0.0, r.set_up);
    set_up.push_back(r.set_up);
    EXPECT_EQ(r.solves_on_setup, solve % 3 + 1);
  }
  EXPECT_EQ(set_up, (std::vector<bool>{true, false, false, true, false}));
  const Laplacian other = dirichlet_laplacian(40);
  std::vector<double> x(other.b.size(), 0.0);
  EXPECT_TRUE(amg.solve(other.A, other.b, x, 1000).set_up);
}

TEST(BoomerAmgBicgstab, SetupIsRebuiltWhenIterationsExceedTheRatio) {
  const Laplacian l = dirichlet_laplacian(48);
  BoomerAmgBicgstab amg(1e-8, AmgSetupReuse{100, 1.0});
  std::vector<double> x(l.b.size(), 0.0);
  const AmgSolveResult first = amg.solve(l.A, l.b, x, 1000);
  ASSERT_TRUE(first.set_up);
  // A second solve from the first answer takes fewer iterations: the setup is kept.
  EXPECT_FALSE(amg.solve(l.A, l.b, x, 1000).set_up);
  // A strongly anisotropic matrix (x-couplings 100 times the y ones) on the same pattern: the
  // kept isotropic hierarchy needs more iterations than the first solve on it: the rule stops the
  // reused solve at that count (ratio 1) and rebuilds the setup before the next solve.
  SparseSystem harder = l.A;
  for (std::size_t i = 0; i < harder.n_rows(); ++i) {
    if (harder.row_start[i + 1] - harder.row_start[i] == 1) continue;  // a Dirichlet row
    for (auto k = harder.row_start[i]; k < harder.row_start[i + 1]; ++k) {
      const auto column = static_cast<std::size_t>(harder.column[k]);
      if (column == i) harder.value[k] = 202.0;
      if (column + 1 == i || column == i + 1) harder.value[k] = -100.0;
    }
  }
  std::vector<double> y(l.b.size(), 0.0);
  const AmgSolveResult reused = amg.solve(harder, l.b, y, 1000);
  ASSERT_FALSE(reused.set_up);
  EXPECT_EQ(reused.iterations, first.iterations);
  std::fill(y.begin(), y.end(), 0.0);
  EXPECT_TRUE(amg.solve(harder, l.b, y, 1000).set_up);
}

TEST(BoomerAmgBicgstab, WarmStartTakesFewerIterations) {
  const Laplacian l = dirichlet_laplacian(64);
  const auto solver = make_linear_solver(
      options_for(LinearSolverKind::bicgstab, PreconditionerKind::boomeramg, 1e-10));
  std::vector<double> cold(l.b.size(), 0.0);
  const auto cold_report = solver->solve(l.A, l.b, cold);
  ASSERT_TRUE(cold_report.converged) << cold_report.message;
  std::vector<double> warm = cold;
  for (std::size_t i = 0; i < warm.size(); ++i) warm[i] += 1e-7 * std::sin(7.0 * i);
  const auto warm_report = solver->solve(l.A, l.b, warm);
  ASSERT_TRUE(warm_report.converged) << warm_report.message;
  EXPECT_LT(warm_report.iterations, cold_report.iterations);
}

TEST(BoomerAmgBicgstab, AutomaticChoiceIsJacobiBelowTheSizeAndBoomerAmgFromIt) {
  auto options = options_for(LinearSolverKind::bicgstab, PreconditionerKind::automatic, 1e-8);
  options.amg_min_rows = 40 * 40;
  const auto solver = make_linear_solver(options);
  for (const int n : {39, 40, 39}) {
    const Laplacian l = dirichlet_laplacian(n);
    std::vector<double> x(l.b.size(), 0.0);
    const auto report = solver->solve(l.A, l.b, x);
    EXPECT_TRUE(report.converged) << report.message;
    const bool amg = report.message.find("BoomerAMG") != std::string::npos;
    EXPECT_EQ(amg, n == 40) << report.message;
  }
}

TEST(BoomerAmgBicgstab, FlowRunMatchesTheJacobiRunToTheSolverTolerance) {
  const auto run = [](const std::string& preconditioner) {
    const auto dir = fresh_test_dir("sluice_test_amg_", preconditioner);
    const auto scene =
        parse_scene(kChannel, "channel.toml",
                    {"pressure.preconditioner=\"" + preconditioner + "\"", "time.end=0.3"});
    EXPECT_EQ(run_flow_2d(scene, {dir}), 0);
    return read_checkpoint(dir / "checkpoint.h5");
  };
  const auto jacobi = run("jacobi");
  const auto amg = run("boomeramg");
  const auto& vj = jacobi.real.at("velocity");
  const auto& va = amg.real.at("velocity");
  ASSERT_EQ(vj.size(), va.size());
  double largest = 0.0, difference = 0.0;
  for (std::size_t i = 0; i < vj.size(); ++i) {
    largest = std::max(largest, std::abs(vj[i]));
    difference = std::max(difference, std::abs(vj[i] - va[i]));
  }
  // The channel accelerates from rest towards u_max = 1; the pressures agree to the tolerance
  // 1e-8, so the velocities agree far below their size.
  EXPECT_GT(largest, 1e-2);
  EXPECT_LT(difference, 1e-6 * std::max(largest, 1.0));
}

}  // namespace
}  // namespace sluice
