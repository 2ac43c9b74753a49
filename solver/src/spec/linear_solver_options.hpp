// The PPE solver as a scene chooses it (linear/linear_solver.hpp solves with these): the kind,
// the preconditioner of Bi-CGSTAB, the tolerance and limits, and the names a scene gives them.
#pragma once

#include <string>
#include <string_view>

namespace sluice {

enum class LinearSolverKind { bicgstab, direct };

// Used by Bi-CGSTAB only. A new preconditioner is one enum value here and its name in
// linear_solver_options.cpp, plus one class (and its row in the table) in linear/linear_solver.cpp.
// boomeramg is hypre's Bi-CGSTAB with an algebraic-multigrid V-cycle (linear/boomeramg_bicgstab);
// automatic is Jacobi below amg_min_rows rows and BoomerAMG from there (bench/RESULTS.md).
enum class PreconditionerKind { jacobi, ilut, boomeramg, automatic };

struct LinearSolverOptions {
  LinearSolverKind kind = LinearSolverKind::bicgstab;
  PreconditionerKind preconditioner = PreconditionerKind::automatic;
  double tolerance = 1e-8;  // on ||b - A x|| / ||b||, for the direct solver too
  int max_iterations = 10000;
  double ilut_drop_tolerance = 1e-4;
  int ilut_fill_factor = 10;
  // BoomerAMG: solves on one AMG setup before it is rebuilt (1: every solve), and the iteration
  // ratio to the first solve on the setup that a solve on it may reach before the setup is rebuilt
  // (linear/boomeramg_bicgstab.hpp). Values and the size from bench/RESULTS.md (AMG setup reuse).
  int amg_setup_reuse = 10;
  double amg_refresh_ratio = 2.0;
  int amg_min_rows = 30000;  // automatic: the smallest system solved with BoomerAMG
};

// "bicgstab", "direct"; throws std::invalid_argument listing the known names.
LinearSolverKind linear_solver_kind(const std::string& name);
// "jacobi", "ilut", "boomeramg", "auto"; throws std::invalid_argument listing the known names.
PreconditionerKind preconditioner_kind(const std::string& name);
// The name preconditioner_kind reads as kind.
std::string_view preconditioner_name(PreconditionerKind kind);

}  // namespace sluice
