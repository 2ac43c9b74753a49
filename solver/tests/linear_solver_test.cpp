// PPE linear solvers: every solver recovers a manufactured solution of a non-symmetric
// convection-diffusion problem, reports the true residual, gains from a warm start and reports
// (never throws on) singular or non-finite systems; the CSR builder agrees with setFromTriplets.
#include "linear_solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "sparse_system.hpp"

namespace sluice {
namespace {

constexpr double kPi = std::numbers::pi;

struct Problem {
  SparseSystem A;
  std::vector<double> x_exact;
  std::vector<double> b;
};

std::vector<double> multiply(const SparseSystem& A, const std::vector<double>& x) {
  std::vector<double> y(A.n_rows(), 0.0);
  for (std::size_t i = 0; i < A.n_rows(); ++i) {
    double s = 0.0;
    for (std::int64_t k = A.row_start[i]; k < A.row_start[i + 1]; ++k)
      s += A.value[k] * x[A.column[k]];
    y[i] = s;
  }
  return y;
}

double norm(const std::vector<double>& v) {
  double s = 0.0;
  for (double e : v) s += e * e;
  return std::sqrt(s);
}

double true_relative_residual(const SparseSystem& A, const std::vector<double>& b,
                              const std::vector<double>& x) {
  const auto ax = multiply(A, x);
  std::vector<double> r(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) r[i] = b[i] - ax[i];
  return norm(r) / norm(b);
}

double relative_error(const std::vector<double>& x, const std::vector<double>& x_exact) {
  std::vector<double> e(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) e[i] = x[i] - x_exact[i];
  return norm(e) / norm(x_exact);
}

// -lap u + c . grad u on the unit square with an n x n grid: five-point Laplacian and first-order
// upwind convection (c = (40, 20)), so A is non-symmetric; boundary nodes are Dirichlet rows. The
// diffusion and convection parts are added separately, so the builder sums duplicates here too.
Problem convection_diffusion(int n) {
  const double h = 1.0 / (n - 1);
  const double d = 1.0 / (h * h), cx = 40.0 / h, cy = 20.0 / h;
  SparseSystemBuilder builder(n * n, 5 * static_cast<std::int64_t>(n) * n);
  Problem p;
  p.x_exact.resize(static_cast<std::size_t>(n) * n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int id = j * n + i;
      const double x = i * h, y = j * h;
      p.x_exact[id] = std::sin(kPi * x) * std::sin(2.0 * kPi * y) + x * y + 1.0;
      builder.begin_row();
      if (i == 0 || j == 0 || i == n - 1 || j == n - 1) {
        builder.add(id, 1.0);
      } else {
        builder.add(id, 4.0 * d);
        builder.add(id - 1, -d);
        builder.add(id + 1, -d);
        builder.add(id - n, -d);
        builder.add(id + n, -d);
        builder.add(id, cx + cy);
        builder.add(id - 1, -cx);
        builder.add(id - n, -cy);
      }
      builder.end_row();
    }
  }
  p.A = builder.finish();
  p.b = multiply(p.A, p.x_exact);
  return p;
}

// Graph Laplacian of the n x n grid (homogeneous Neumann): singular, constants in its null space.
SparseSystem neumann_laplacian(int n) {
  SparseSystemBuilder builder(n * n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int id = j * n + i;
      builder.begin_row();
      const auto link = [&](bool inside, int other) {
        if (!inside) return;
        builder.add(id, 1.0);
        builder.add(other, -1.0);
      };
      link(i > 0, id - 1);
      link(i < n - 1, id + 1);
      link(j > 0, id - n);
      link(j < n - 1, id + n);
      builder.end_row();
    }
  }
  return builder.finish();
}

LinearSolverOptions options_for(LinearSolverKind kind, PreconditionerKind preconditioner) {
  LinearSolverOptions options;
  options.kind = kind;
  options.preconditioner = preconditioner;
  return options;
}

std::vector<LinearSolverOptions> all_combinations() {
  return {options_for(LinearSolverKind::bicgstab, PreconditionerKind::jacobi),
          options_for(LinearSolverKind::bicgstab, PreconditionerKind::ilut),
          options_for(LinearSolverKind::bicgstab, PreconditionerKind::boomeramg),
          options_for(LinearSolverKind::direct, PreconditionerKind::jacobi)};
}

std::string describe(const LinearSolverOptions& options) {
  if (options.kind == LinearSolverKind::direct) return "direct";
  return "bicgstab/" + std::string(preconditioner_name(options.preconditioner));
}

TEST(LinearSolver, EveryCombinationRecoversManufacturedSolution) {
  const Problem p = convection_diffusion(96);
  for (const auto& options : all_combinations()) {
    SCOPED_TRACE(describe(options));
    std::vector<double> x(p.b.size(), 0.0);
    const auto report = make_linear_solver(options)->solve(p.A, p.b, x);
    EXPECT_TRUE(report.converged) << report.message;
    EXPECT_LE(report.relative_residual, options.tolerance);
    EXPECT_LT(relative_error(x, p.x_exact), 1e-6);
    EXPECT_GE(report.seconds, 0.0);
    EXPECT_FALSE(report.message.empty());
  }
}

TEST(LinearSolver, ReportedResidualIsTheTrueResidual) {
  const Problem p = convection_diffusion(48);
  for (auto options : all_combinations()) {
    SCOPED_TRACE(describe(options));
    options.tolerance = 1e-6;
    std::vector<double> x(p.b.size(), 0.0);
    const auto report = make_linear_solver(options)->solve(p.A, p.b, x);
    ASSERT_TRUE(report.converged) << report.message;
    const double recomputed = true_relative_residual(p.A, p.b, x);
    EXPECT_NEAR(report.relative_residual, recomputed, 1e-12 * recomputed);
  }
}

TEST(LinearSolver, WarmStartTakesFewerIterations) {
  const Problem p = convection_diffusion(64);
  for (const auto preconditioner :
       {PreconditionerKind::jacobi, PreconditionerKind::ilut, PreconditionerKind::boomeramg}) {
    const auto options = options_for(LinearSolverKind::bicgstab, preconditioner);
    SCOPED_TRACE(describe(options));
    const auto solver = make_linear_solver(options);
    std::vector<double> cold(p.b.size(), 0.0);
    const auto cold_report = solver->solve(p.A, p.b, cold);
    std::vector<double> warm = p.x_exact;
    for (std::size_t i = 0; i < warm.size(); ++i) warm[i] += 1e-6 * std::sin(7.0 * i);
    const auto warm_report = solver->solve(p.A, p.b, warm);
    ASSERT_TRUE(cold_report.converged) << cold_report.message;
    ASSERT_TRUE(warm_report.converged) << warm_report.message;
    EXPECT_LT(warm_report.iterations, cold_report.iterations);
    EXPECT_GT(cold_report.iterations, 0);
  }
}

// ||b||^2 overflows here; a naive norm would make every relative residual 0.
TEST(LinearSolver, HugeRightHandSideIsHandled) {
  const Problem p = convection_diffusion(24);
  const double scale = 1e160;
  std::vector<double> b = p.b;
  for (double& e : b) e *= scale;
  for (const auto& options : all_combinations()) {
    SCOPED_TRACE(describe(options));
    std::vector<double> x(b.size(), 0.0);
    const auto report = make_linear_solver(options)->solve(p.A, b, x);
    EXPECT_TRUE(report.converged) << report.message;
    EXPECT_GT(report.relative_residual, 0.0);
    for (double& e : x) e /= scale;
    EXPECT_LT(relative_error(x, p.x_exact), 1e-6);
  }
}

TEST(LinearSolver, ExactInitialGuessNeedsNoIteration) {
  const Problem p = convection_diffusion(32);
  std::vector<double> x = p.x_exact;
  const auto report = make_linear_solver({})->solve(p.A, p.b, x);
  EXPECT_TRUE(report.converged) << report.message;
  EXPECT_EQ(report.iterations, 0);
}

TEST(LinearSolver, IlutNeedsFewerIterationsThanJacobi) {
  const Problem p = convection_diffusion(256);
  int iterations[2] = {0, 0};
  for (const auto preconditioner : {PreconditionerKind::jacobi, PreconditionerKind::ilut}) {
    const auto options = options_for(LinearSolverKind::bicgstab, preconditioner);
    std::vector<double> x(p.b.size(), 0.0);
    const auto report = make_linear_solver(options)->solve(p.A, p.b, x);
    ASSERT_TRUE(report.converged) << report.message;
    iterations[static_cast<int>(preconditioner)] = report.iterations;
    std::cout << "  " << p.b.size() << " rows, " << describe(options) << ": " << report.message
              << ", " << report.seconds << " s\n";
  }
  RecordProperty("jacobi_iterations", iterations[0]);
  RecordProperty("ilut_iterations", iterations[1]);
  EXPECT_LT(iterations[1], iterations[0]);
}

TEST(LinearSolver, NonConvergenceIsReported) {
  const Problem p = convection_diffusion(64);
  auto options = options_for(LinearSolverKind::bicgstab, PreconditionerKind::jacobi);
  options.max_iterations = 3;
  std::vector<double> x(p.b.size(), 0.0);
  const auto report = make_linear_solver(options)->solve(p.A, p.b, x);
  EXPECT_FALSE(report.converged);
  EXPECT_GT(report.relative_residual, options.tolerance);
  EXPECT_NE(report.message.find("did not converge"), std::string::npos) << report.message;
  EXPECT_NE(report.message.find("after 3 iterations"), std::string::npos) << report.message;
}

TEST(LinearSolver, SingularMatrixIsReportedByEveryCombination) {
  const SparseSystem A = neumann_laplacian(16);
  // The component of b along the constants lies outside the range of A: no solution exists.
  std::vector<double> b(A.n_rows());
  for (std::size_t i = 0; i < b.size(); ++i) b[i] = 1.0 + 0.5 * std::sin(3.0 * i);
  for (auto options : all_combinations()) {
    SCOPED_TRACE(describe(options));
    options.max_iterations = 2000;
    std::vector<double> x(b.size(), 0.0);
    SolveReport report;
    EXPECT_NO_THROW(report = make_linear_solver(options)->solve(A, b, x));
    EXPECT_FALSE(report.converged);
    EXPECT_FALSE(report.message.empty());
    std::cout << "  singular, " << describe(options) << ": " << report.message << "\n";
  }
}

TEST(LinearSolver, ExactlySingularFactorisationIsReported) {
  SparseSystemBuilder builder(3);
  for (const auto& row : {std::vector<double>{1, 2, 0}, {2, 4, 0}, {0, 0, 1}}) {
    builder.begin_row();
    for (int c = 0; c < 3; ++c) {
      if (row[c] != 0.0) builder.add(c, row[c]);
    }
    builder.end_row();
  }
  const SparseSystem A = builder.finish();
  const std::vector<double> b = {1.0, 1.0, 1.0};
  std::vector<double> x(3, 0.0);
  const auto report = make_linear_solver(options_for(LinearSolverKind::direct, {}))->solve(A, b, x);
  EXPECT_FALSE(report.converged);
  EXPECT_NE(report.message.find("singular"), std::string::npos) << report.message;
}

TEST(LinearSolver, ZeroRowIsReportedAsSingular) {
  Problem p = convection_diffusion(8);
  const int row = 20;
  for (std::int64_t k = p.A.row_start[row]; k < p.A.row_start[row + 1]; ++k) p.A.value[k] = 0.0;
  for (const auto& options : all_combinations()) {
    SCOPED_TRACE(describe(options));
    std::vector<double> x(p.b.size(), 0.0);
    const auto report = make_linear_solver(options)->solve(p.A, p.b, x);
    EXPECT_FALSE(report.converged);
    EXPECT_NE(report.message.find("row 20 of the matrix is all zero"), std::string::npos)
        << report.message;
  }
}

TEST(LinearSolver, NonFiniteInputIsReported) {
  const Problem p = convection_diffusion(16);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& options : all_combinations()) {
    SCOPED_TRACE(describe(options));
    const auto solver = make_linear_solver(options);
    std::vector<double> b = p.b, x(p.b.size(), 0.0);
    b[37] = nan;
    auto report = solver->solve(p.A, b, x);
    EXPECT_FALSE(report.converged);
    EXPECT_NE(report.message.find("right-hand side has NaN or infinity at row 37"),
              std::string::npos)
        << report.message;

    SparseSystem A = p.A;
    A.value[A.row_start[50] + 1] = std::numeric_limits<double>::infinity();
    report = solver->solve(A, p.b, x);
    EXPECT_FALSE(report.converged);
    EXPECT_NE(report.message.find("matrix has NaN or infinity in row 50"), std::string::npos)
        << report.message;
  }
  std::vector<double> x(p.b.size(), 0.0);
  x[3] = nan;
  const auto report = make_linear_solver({})->solve(p.A, p.b, x);
  EXPECT_FALSE(report.converged);
  EXPECT_NE(report.message.find("initial guess has NaN"), std::string::npos) << report.message;
}

TEST(LinearSolver, ZeroRightHandSideGivesZeroSolution) {
  const Problem p = convection_diffusion(16);
  const std::vector<double> b(p.b.size(), 0.0);
  for (const auto& options : all_combinations()) {
    SCOPED_TRACE(describe(options));
    std::vector<double> x(b.size(), 3.0);
    const auto report = make_linear_solver(options)->solve(p.A, b, x);
    EXPECT_TRUE(report.converged) << report.message;
    EXPECT_EQ(report.iterations, 0);
    EXPECT_EQ(report.relative_residual, 0.0);
    for (double e : x) ASSERT_EQ(e, 0.0);
  }
}

TEST(LinearSolver, MalformedCallsThrow) {
  const Problem p = convection_diffusion(8);
  const auto solver = make_linear_solver({});
  std::vector<double> x(p.b.size() - 1, 0.0);
  EXPECT_THROW(solver->solve(p.A, p.b, x), std::invalid_argument);
  SparseSystem A = p.A;
  A.column[5] = static_cast<int>(A.n_rows());
  x.resize(p.b.size());
  EXPECT_THROW(solver->solve(A, p.b, x), std::invalid_argument);
  LinearSolverOptions bad;
  bad.tolerance = 0.0;
  EXPECT_THROW(make_linear_solver(bad), std::invalid_argument);
}

TEST(LinearSolver, KindsAreParsedByName) {
  EXPECT_EQ(linear_solver_kind("bicgstab"), LinearSolverKind::bicgstab);
  EXPECT_EQ(linear_solver_kind("direct"), LinearSolverKind::direct);
  EXPECT_EQ(preconditioner_kind("jacobi"), PreconditionerKind::jacobi);
  EXPECT_EQ(preconditioner_kind("ilut"), PreconditionerKind::ilut);
  EXPECT_EQ(preconditioner_kind("boomeramg"), PreconditionerKind::boomeramg);
  try {
    linear_solver_kind("gmres");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("gmres"), std::string::npos) << what;
    EXPECT_NE(what.find("\"bicgstab\", \"direct\""), std::string::npos) << what;
  }
  try {
    preconditioner_kind("amg");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("\"jacobi\", \"ilut\", \"boomeramg\""), std::string::npos)
        << e.what();
  }
}

TEST(LinearSolverCsrBuilder, SumsDuplicateColumnsInARow) {
  SparseSystemBuilder builder(3);
  builder.begin_row();
  builder.add(2, 1.0);
  builder.add(0, 3.0);
  builder.add(2, 0.5);
  builder.end_row();
  builder.begin_row();
  builder.end_row();
  builder.begin_row();
  builder.add(1, -2.0);
  builder.end_row();
  const SparseSystem A = builder.finish();
  EXPECT_EQ(A.n_rows(), 3u);
  EXPECT_EQ(A.row_start, (std::vector<std::int64_t>{0, 2, 2, 3}));
  EXPECT_EQ(A.column, (std::vector<int>{0, 2, 1}));
  EXPECT_EQ(A.value, (std::vector<double>{3.0, 1.5, -2.0}));
}

TEST(LinearSolverCsrBuilder, MatchesSetFromTripletsOnRandomMatrix) {
  const int n = 40;
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> column(0, n - 1), count(0, 12);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  std::vector<Eigen::Triplet<double, std::int64_t>> triplets;
  SparseSystemBuilder builder(n);
  for (int i = 0; i < n; ++i) {
    builder.begin_row();
    const int n_entries = count(rng);
    for (int e = 0; e < n_entries; ++e) {
      // Narrow column range for some rows so duplicates are common.
      const int c = i % 3 == 0 ? column(rng) % 4 : column(rng);
      const double v = value(rng);
      builder.add(c, v);
      triplets.emplace_back(i, c, v);
    }
    builder.end_row();
  }
  const SparseSystem A = builder.finish();
  Eigen::SparseMatrix<double, Eigen::RowMajor, std::int64_t> reference(n, n);
  reference.setFromTriplets(triplets.begin(), triplets.end());
  ASSERT_TRUE(reference.isCompressed());
  ASSERT_EQ(A.column.size(), static_cast<std::size_t>(reference.nonZeros()));
  ASSERT_LT(A.column.size(), triplets.size());
  for (int i = 0; i <= n; ++i) EXPECT_EQ(A.row_start[i], reference.outerIndexPtr()[i]);
  for (std::size_t k = 0; k < A.column.size(); ++k) {
    EXPECT_EQ(A.column[k], reference.innerIndexPtr()[k]);
    EXPECT_EQ(A.value[k], reference.valuePtr()[k]);
  }
  const EigenCsrView view(A);
  EXPECT_EQ((Eigen::MatrixXd(view.matrix()) - Eigen::MatrixXd(reference)).norm(), 0.0);
  EXPECT_EQ(view.matrix().valuePtr(), A.value.data());
}

TEST(LinearSolverCsrBuilder, RejectsMisuse) {
  SparseSystemBuilder builder(2);
  EXPECT_THROW(builder.add(0, 1.0), std::logic_error);
  builder.begin_row();
  EXPECT_THROW(builder.add(2, 1.0), std::out_of_range);
  EXPECT_THROW(builder.add(-1, 1.0), std::out_of_range);
  EXPECT_THROW(builder.begin_row(), std::logic_error);
  builder.end_row();
  EXPECT_THROW(builder.finish(), std::logic_error);
}

}  // namespace
}  // namespace sluice
