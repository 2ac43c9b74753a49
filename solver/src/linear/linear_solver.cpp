// Bi-CGSTAB (Eigen) with Jacobi or ILUT preconditioning, hypre's Bi-CGSTAB with BoomerAMG, and
// UMFPACK's sparse LU through Eigen, behind one interface; see linear_solver.hpp. Every solver's
// verdict rests on the residual recomputed from the returned x, because Bi-CGSTAB stops on its
// recursively updated residual, which drifts from the true one.
#include "linear_solver.hpp"

#include <umfpack.h>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/UmfPackSupport>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <stdexcept>
#include <string_view>

#include "boomeramg_bicgstab.hpp"

namespace sluice {

LinearSolver::~LinearSolver() = default;

namespace {

using Matrix = EigenCsrView::Matrix;
using VectorMap = Eigen::Map<Eigen::VectorXd>;
using ConstVectorMap = Eigen::Map<const Eigen::VectorXd>;

// Bi-CGSTAB restarts from its current iterate when its own residual says converged but the true
// one does not; a few restarts recover the last digits, more would only mask a stagnating solve.
constexpr int kMaxBicgstabPasses = 4;

std::string format_g(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", x);
  return text;
}

std::string row_text(std::ptrdiff_t i) { return "row " + std::to_string(i); }

// Row sums in CSR order, so each residual entry is the same for any thread count. The norms are
// Eigen's stableNorm: a plain sum of squares would overflow for a huge b and then report any x
// as converged.
double residual_norm(const SparseSystem& A, std::span<const double> b, std::span<const double> x) {
  const auto n = static_cast<std::ptrdiff_t>(b.size());
  Eigen::VectorXd r(n);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    double ax = 0.0;
    for (std::int64_t k = A.row_start[i]; k < A.row_start[i + 1]; ++k) {
      ax += A.value[k] * x[A.column[k]];
    }
    r[i] = b[i] - ax;
  }
  return r.stableNorm();
}

double norm(std::span<const double> v) {
  return ConstVectorMap(v.data(), static_cast<Eigen::Index>(v.size())).stableNorm();
}

std::ptrdiff_t first_non_finite(std::span<const double> v) {
  const auto it = std::find_if(v.begin(), v.end(), [](double e) { return !std::isfinite(e); });
  return it == v.end() ? -1 : it - v.begin();
}

struct InputScan {
  std::string non_finite;  // which input holds NaN or infinity, empty if none
  std::ptrdiff_t zero_row = -1;
};

// Throws std::invalid_argument for a malformed call; finds what makes a well-formed one unsolvable.
InputScan scan_input(const SparseSystem& A, std::span<const double> b, std::span<const double> x,
                     bool uses_guess) {
  const std::size_t n = b.size();
  if (x.size() != n || A.n_rows() != n) {
    throw std::invalid_argument("linear solve: " + std::to_string(A.n_rows()) + " matrix rows, " +
                                std::to_string(n) + " right-hand side entries, " +
                                std::to_string(x.size()) + " unknowns");
  }
  if (n == 0) return {};
  if (A.row_start.front() != 0 ||
      A.row_start.back() != static_cast<std::int64_t>(A.column.size()) ||
      A.column.size() != A.value.size() ||
      !std::is_sorted(A.row_start.begin(), A.row_start.end())) {
    throw std::invalid_argument(
        "linear solve: row_start is not a CSR row pointer for the columns and values");
  }
  const auto n_rows = static_cast<std::ptrdiff_t>(n);
  std::ptrdiff_t bad_column_row = n_rows, non_finite_row = n_rows, zero_row = n_rows;
#pragma omp parallel for schedule(static) reduction(min : bad_column_row, non_finite_row, zero_row)
  for (std::ptrdiff_t i = 0; i < n_rows; ++i) {
    bool any_nonzero = false;
    for (std::int64_t k = A.row_start[i]; k < A.row_start[i + 1]; ++k) {
      if (A.column[k] < 0 || A.column[k] >= n_rows) bad_column_row = std::min(bad_column_row, i);
      if (!std::isfinite(A.value[k])) non_finite_row = std::min(non_finite_row, i);
      any_nonzero = any_nonzero || A.value[k] != 0.0;
    }
    if (!any_nonzero) zero_row = std::min(zero_row, i);
  }
  if (bad_column_row < n_rows) {
    throw std::invalid_argument("linear solve: " + row_text(bad_column_row) +
                                " has a column outside [0, " + std::to_string(n) + ")");
  }
  InputScan scan;
  if (non_finite_row < n_rows) {
    scan.non_finite = "the matrix has NaN or infinity in " + row_text(non_finite_row);
  } else if (const auto i = first_non_finite(b); i >= 0) {
    scan.non_finite = "the right-hand side has NaN or infinity at " + row_text(i);
  } else if (const auto j = uses_guess ? first_non_finite(x) : -1; j >= 0) {
    scan.non_finite = "the initial guess has NaN or infinity at " + row_text(j);
  }
  if (zero_row < n_rows) scan.zero_row = zero_row;
  return scan;
}

// The checks, the zero right-hand side and the timing, common to every solver.
class CheckedLinearSolver : public LinearSolver {
 public:
  CheckedLinearSolver(const LinearSolverOptions& options, std::string name)
      : options_(options), name_(std::move(name)) {}

  SolveReport solve(const SparseSystem& A, std::span<const double> b, std::span<double> x) final {
    const auto start = std::chrono::steady_clock::now();
    SolveReport report = checked_solve(A, b, x);
    report.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
  }

 protected:
  // Called with finite input, b != 0 and no all-zero row; b_norm = ||b||.
  virtual SolveReport solve_valid(const SparseSystem& A, std::span<const double> b,
                                  std::span<double> x, double b_norm) = 0;
  virtual bool uses_initial_guess() const = 0;

  double relative_residual(const SparseSystem& A, std::span<const double> b,
                           std::span<const double> x, double b_norm) const {
    return residual_norm(A, b, x) / b_norm;
  }

  SolveReport failure(const std::string& why, double residual, int iterations) const {
    return {false, iterations, residual, 0.0, name_ + ": " + why};
  }

  const LinearSolverOptions options_;
  const std::string name_;

 private:
  SolveReport checked_solve(const SparseSystem& A, std::span<const double> b, std::span<double> x) {
    const InputScan scan = scan_input(A, b, x, uses_initial_guess());
    if (!scan.non_finite.empty()) {
      return failure(scan.non_finite + "; not solved", std::numeric_limits<double>::quiet_NaN(), 0);
    }
    const double b_norm = norm(b);
    if (b_norm == 0.0) {
      std::fill(x.begin(), x.end(), 0.0);
      return {true, 0, 0.0, 0.0, name_ + ": zero right-hand side, x = 0"};
    }
    if (scan.zero_row >= 0) {
      return failure(row_text(scan.zero_row) + " of the matrix is all zero: the matrix is singular",
                     std::numeric_limits<double>::quiet_NaN(), 0);
    }
    SolveReport report = solve_valid(A, b, x, b_norm);
    if (report.converged && !(report.relative_residual <= options_.tolerance)) {
      report.converged = false;
      report.message = name_ + ": relative residual " + format_g(report.relative_residual) +
                       " above the tolerance " + format_g(options_.tolerance);
    }
    return report;
  }
};

// Eigen preconditioners, each told its options through configure() before Eigen's compute().
class JacobiPreconditioner : public Eigen::DiagonalPreconditioner<double> {
 public:
  void configure(const LinearSolverOptions&) {}
};

class IlutPreconditioner : public Eigen::IncompleteLUT<double, int> {
 public:
  void configure(const LinearSolverOptions& options) {
    setDroptol(options.ilut_drop_tolerance);
    setFillfactor(options.ilut_fill_factor);
  }
};

template <class Preconditioner>
class BicgstabSolver final : public CheckedLinearSolver {
 public:
  using CheckedLinearSolver::CheckedLinearSolver;

 private:
  bool uses_initial_guess() const override { return true; }

  SolveReport solve_valid(const SparseSystem& A, std::span<const double> b, std::span<double> x,
                          double b_norm) override {
    const EigenCsrView view(A);
    Eigen::BiCGSTAB<Matrix, Preconditioner> solver;
    solver.preconditioner().configure(options_);
    solver.setTolerance(options_.tolerance);
    solver.compute(view.matrix());
    if (solver.info() != Eigen::Success) {
      return failure("the preconditioner could not be built", relative_residual(A, b, x, b_norm),
                     0);
    }
    // Eigen squares ||b||, which overflows beyond about 1e154, so it solves for x / s with b / s,
    // s a power of two near ||b|| (exact scaling, the same iterates otherwise).
    const double scale = std::ldexp(1.0, std::ilogb(b_norm));
    const auto n = static_cast<Eigen::Index>(b.size());
    const Eigen::VectorXd b_scaled = ConstVectorMap(b.data(), n) / scale;
    const std::span<const double> b_s(b_scaled.data(), b.size());
    const double b_s_norm = b_norm / scale;
    VectorMap x_vector(x.data(), n);
    x_vector /= scale;
    int iterations = 0;
    double residual = relative_residual(A, b_s, x, b_s_norm);
    for (int pass = 0; pass < kMaxBicgstabPasses && !(residual <= options_.tolerance) &&
                       std::isfinite(residual) && iterations < options_.max_iterations;
         ++pass) {
      solver.setMaxIterations(options_.max_iterations - iterations);
      x_vector = solver.solveWithGuess(b_scaled, x_vector);
      const auto taken = static_cast<int>(solver.iterations());
      iterations += taken;
      residual = relative_residual(A, b_s, x, b_s_norm);
      if (taken == 0) break;
    }
    x_vector *= scale;
    residual = relative_residual(A, b, x, b_norm);
    const std::string after = " after " + std::to_string(iterations) + " iterations";
    if (residual <= options_.tolerance) {
      return {true, iterations, residual, 0.0,
              name_ + " converged: relative residual " + format_g(residual) + after +
                  " (tolerance " + format_g(options_.tolerance) + ")"};
    }
    if (!std::isfinite(residual)) {
      return failure("broke down: the iterate is not finite" + after, residual, iterations);
    }
    return {false, iterations, residual, 0.0,
            name_ + " did not converge: relative residual " + format_g(residual) + after +
                " (tolerance " + format_g(options_.tolerance) + ")"};
  }
};

// Eigen's UmfPackLU keeps UMFPACK's status and statistics to itself; they make the messages.
class UmfPackLu : public Eigen::UmfPackLU<Eigen::SparseMatrix<double, Eigen::ColMajor, int>> {
 public:
  int status() const { return m_fact_errorCode; }
  double reciprocal_condition() const { return m_umfpackInfo(UMFPACK_RCOND); }
};

std::string umfpack_status_text(int status) {
  switch (status) {
    case UMFPACK_WARNING_singular_matrix:
      return "the matrix is singular (UMFPACK found a zero pivot)";
    case UMFPACK_ERROR_out_of_memory:
      return "UMFPACK ran out of memory";
    default:
      return "UMFPACK failed with status " + std::to_string(status);
  }
}

class DirectSolver final : public CheckedLinearSolver {
 public:
  explicit DirectSolver(const LinearSolverOptions& options)
      : CheckedLinearSolver(options, "UMFPACK") {}

 private:
  bool uses_initial_guess() const override { return false; }

  SolveReport solve_valid(const SparseSystem& A, std::span<const double> b, std::span<double> x,
                          double b_norm) override {
    const double not_solved = std::numeric_limits<double>::quiet_NaN();
    // UMFPACK factorises compressed columns, so this copy of the nonzeros cannot be avoided.
    const Eigen::SparseMatrix<double, Eigen::ColMajor, int> a_by_columns = eigen_view(A).matrix();
    UmfPackLu lu;
    lu.analyzePattern(a_by_columns);
    if (lu.info() != Eigen::Success) {
      return failure("symbolic analysis: " + umfpack_status_text(lu.status()), not_solved, 0);
    }
    lu.factorize(a_by_columns);
    if (lu.status() != UMFPACK_OK) {
      return failure("factorisation: " + umfpack_status_text(lu.status()), not_solved, 0);
    }
    const auto n = static_cast<Eigen::Index>(b.size());
    VectorMap(x.data(), n) = lu.solve(ConstVectorMap(b.data(), n));
    const double residual = relative_residual(A, b, x, b_norm);
    if (residual <= options_.tolerance) {
      return {true, 0, residual, 0.0,
              name_ + " solved: relative residual " + format_g(residual) + " (tolerance " +
                  format_g(options_.tolerance) + ")"};
    }
    return failure("relative residual " + format_g(residual) + " above the tolerance " +
                       format_g(options_.tolerance) + " (reciprocal condition estimate " +
                       format_g(lu.reciprocal_condition()) + ")",
                   residual, 0);
  }
};

// hypre's Bi-CGSTAB with BoomerAMG; it keeps the AMG setup between solves (AmgSetupReuse). A
// solve on a reused setup that does not converge is repeated once on a fresh one.
class BoomerAmgSolver final : public CheckedLinearSolver {
 public:
  BoomerAmgSolver(const LinearSolverOptions& options, std::string name)
      : CheckedLinearSolver(options, std::move(name)),
        amg_(options.tolerance, {options.amg_setup_reuse, options.amg_refresh_ratio}) {}

 private:
  bool uses_initial_guess() const override { return true; }

  SolveReport solve_valid(const SparseSystem& A, std::span<const double> b, std::span<double> x,
                          double b_norm) override {
    // hypre squares ||b|| too: it solves for x / s with b / s, s a power of two near ||b||.
    const double scale = std::ldexp(1.0, std::ilogb(b_norm));
    const auto n = static_cast<Eigen::Index>(x.size());
    const Eigen::VectorXd b_scaled = ConstVectorMap(b.data(), n) / scale;
    VectorMap(x.data(), n) /= scale;
    const Eigen::VectorXd guess = ConstVectorMap(x.data(), n);
    const std::span<const double> b_s(b_scaled.data(), b.size());
    const double b_s_norm = b_norm / scale;
    int iterations = 0;
    double setup_seconds = 0.0;
    std::string setup_text = "the guess solves it";
    const auto run = [&](bool force_setup) {
      const AmgSolveResult r =
          amg_.solve(A, b_s, x, options_.max_iterations - iterations, force_setup);
      iterations += r.iterations;
      setup_seconds += r.setup_seconds;
      setup_text = r.set_up
                       ? "new AMG setup"
                       : "AMG setup reused, solve " + std::to_string(r.solves_on_setup) + " on it";
      return r;
    };
    double residual = relative_residual(A, b_s, x, b_s_norm);
    for (int pass = 0; pass < kMaxBicgstabPasses && !(residual <= options_.tolerance) &&
                       std::isfinite(residual) && iterations < options_.max_iterations;
         ++pass) {
      AmgSolveResult r = run(false);
      residual = relative_residual(A, b_s, x, b_s_norm);
      if (!(residual <= options_.tolerance) && !r.set_up) {
        // The kept setup no longer fits the matrix: start again from the guess on a fresh one.
        VectorMap(x.data(), n) = guess;
        r = run(true);
        residual = relative_residual(A, b_s, x, b_s_norm);
        setup_text = "AMG setup renewed after the reused one failed";
      }
      if (r.iterations == 0 || r.hypre_error) break;
    }
    VectorMap(x.data(), n) *= scale;
    residual = relative_residual(A, b, x, b_norm);
    const std::string after =
        " after " + std::to_string(iterations) + " iterations (" + setup_text + ")";
    SolveReport report;
    if (residual <= options_.tolerance) {
      report = {true, iterations, residual, 0.0,
                name_ + " converged: relative residual " + format_g(residual) + after +
                    " (tolerance " + format_g(options_.tolerance) + ")"};
    } else if (!std::isfinite(residual)) {
      report = failure("broke down: the iterate is not finite" + after, residual, iterations);
    } else {
      report = {false, iterations, residual, 0.0,
                name_ + " did not converge: relative residual " + format_g(residual) + after +
                    " (tolerance " + format_g(options_.tolerance) + ")"};
    }
    report.setup_seconds = setup_seconds;
    return report;
  }

  BoomerAmgBicgstab amg_;
};

std::unique_ptr<LinearSolver> make_boomeramg(const LinearSolverOptions& options, std::string_view) {
  return std::make_unique<BoomerAmgSolver>(options, "hypre Bi-CGSTAB (BoomerAMG)");
}

std::unique_ptr<LinearSolver> make_jacobi(const LinearSolverOptions& options);

// Jacobi below options.amg_min_rows rows, BoomerAMG from there; each made when first needed, so a
// run that stays small never starts MPI.
class SizeSwitchedSolver final : public LinearSolver {
 public:
  explicit SizeSwitchedSolver(const LinearSolverOptions& options) : options_(options) {}

  SolveReport solve(const SparseSystem& A, std::span<const double> b,
                    std::span<double> x) override {
    const bool large = A.n_rows() >= static_cast<std::size_t>(options_.amg_min_rows);
    auto& solver = large ? amg_ : jacobi_;
    if (!solver) solver = large ? make_boomeramg(options_, "") : make_jacobi(options_);
    return solver->solve(A, b, x);
  }

 private:
  const LinearSolverOptions options_;
  std::unique_ptr<LinearSolver> jacobi_, amg_;
};

std::unique_ptr<LinearSolver> make_automatic(const LinearSolverOptions& options, std::string_view) {
  return std::make_unique<SizeSwitchedSolver>(options);
}

template <class Preconditioner>
std::unique_ptr<LinearSolver> make_bicgstab(const LinearSolverOptions& options,
                                            std::string_view name) {
  return std::make_unique<BicgstabSolver<Preconditioner>>(options,
                                                          "Bi-CGSTAB (" + std::string(name) + ")");
}

// The names are the scene's (spec/linear_solver_options.cpp).
struct PreconditionerEntry {
  PreconditionerKind kind;
  std::unique_ptr<LinearSolver> (*make_bicgstab)(const LinearSolverOptions&, std::string_view);
};

constexpr std::array kPreconditioners{
    PreconditionerEntry{PreconditionerKind::jacobi, &make_bicgstab<JacobiPreconditioner>},
    PreconditionerEntry{PreconditionerKind::ilut, &make_bicgstab<IlutPreconditioner>},
    PreconditionerEntry{PreconditionerKind::boomeramg, &make_boomeramg},
    PreconditionerEntry{PreconditionerKind::automatic, &make_automatic},
};

std::unique_ptr<LinearSolver> make_jacobi(const LinearSolverOptions& options) {
  return make_bicgstab<JacobiPreconditioner>(options,
                                             preconditioner_name(PreconditionerKind::jacobi));
}

void check_options(const LinearSolverOptions& options) {
  if (!(options.tolerance > 0.0) || !std::isfinite(options.tolerance)) {
    throw std::invalid_argument("linear solver tolerance must be positive and finite, got " +
                                format_g(options.tolerance));
  }
  if (options.max_iterations < 0) {
    throw std::invalid_argument("linear solver max_iterations must not be negative, got " +
                                std::to_string(options.max_iterations));
  }
  if (!(options.ilut_drop_tolerance >= 0.0) || options.ilut_fill_factor < 1) {
    throw std::invalid_argument("ILUT needs drop tolerance >= 0 and fill factor >= 1, got " +
                                format_g(options.ilut_drop_tolerance) + " and " +
                                std::to_string(options.ilut_fill_factor));
  }
  if (options.amg_setup_reuse < 1 || !(options.amg_refresh_ratio >= 1.0) ||
      options.amg_min_rows < 1) {
    throw std::invalid_argument(
        "BoomerAMG needs setup reuse >= 1, refresh ratio >= 1 and min rows >= 1, got " +
        std::to_string(options.amg_setup_reuse) + ", " + format_g(options.amg_refresh_ratio) +
        " and " + std::to_string(options.amg_min_rows));
  }
}

}  // namespace

std::unique_ptr<LinearSolver> make_linear_solver(const LinearSolverOptions& options) {
  check_options(options);
  switch (options.kind) {
    case LinearSolverKind::direct:
      return std::make_unique<DirectSolver>(options);
    case LinearSolverKind::bicgstab:
      for (const auto& entry : kPreconditioners) {
        if (entry.kind == options.preconditioner) {
          return entry.make_bicgstab(options, preconditioner_name(entry.kind));
        }
      }
      throw std::invalid_argument("unknown preconditioner kind " +
                                  std::to_string(static_cast<int>(options.preconditioner)));
  }
  throw std::invalid_argument("unknown linear solver kind " +
                              std::to_string(static_cast<int>(options.kind)));
}

}  // namespace sluice
