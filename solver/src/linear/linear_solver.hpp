// Linear solvers for the pressure Poisson equation A p = B (Leroy et al. 2016, eqs 27-30): A is
// sparse and non-symmetric (20-60 nonzeros a row, 1e3-1e6 rows), hence preconditioned Bi-CGSTAB,
// with UMFPACK's sparse LU as the direct reference; hypre's Bi-CGSTAB with BoomerAMG for large A. Numerical failures come back in the report,
// never as exceptions, so a time loop can decide what to do with a step that failed.
#pragma once

#include <limits>
#include <memory>
#include <span>
#include <string>

#include "linear_solver_options.hpp"
#include "sparse_system.hpp"

namespace sluice {

struct SolveReport {
  bool converged = false;
  int iterations = 0;  // 0 for the direct solver
  // ||b - A x|| / ||b|| recomputed from the returned x, not the solver's estimate; 0 when b = 0,
  // NaN when the solve was refused (non-finite input).
  double relative_residual = std::numeric_limits<double>::quiet_NaN();
  double seconds = 0.0;  // wall time, preconditioner or factorisation included
  std::string message;
  double setup_seconds = 0.0;  // the part of seconds spent building the preconditioner (AMG only)
};

class LinearSolver {
 public:
  virtual ~LinearSolver();

  // x holds the initial guess on entry (Bi-CGSTAB starts from it; the direct solver ignores it)
  // and the solution on exit. converged is true only if the recomputed relative residual is
  // within the tolerance; otherwise x is the initial guess (input refused, factorisation failed)
  // or the last iterate. Throws std::invalid_argument only for a malformed call (sizes that do
  // not match, columns out of range), never for a numerical failure.
  virtual SolveReport solve(const SparseSystem& A, std::span<const double> b,
                            std::span<double> x) = 0;
};

std::unique_ptr<LinearSolver> make_linear_solver(const LinearSolverOptions& options);

}  // namespace sluice
