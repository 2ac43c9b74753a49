// hypre's Bi-CGSTAB with a BoomerAMG V-cycle as preconditioner, and the reuse of the AMG setup;
// see boomeramg_bicgstab.hpp. Debian's hypre is the MPI build (no OpenMP, no sequential
// interface), so MPI is started once per process, on a single rank, the first time it is needed.
#include "boomeramg_bicgstab.hpp"

#include <HYPRE.h>
#include <HYPRE_IJ_mv.h>
#include <HYPRE_parcsr_ls.h>
#include <HYPRE_utilities.h>
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace sluice {
namespace {

static_assert(sizeof(HYPRE_Int) == sizeof(int) && sizeof(HYPRE_BigInt) == sizeof(int) &&
                  sizeof(HYPRE_Real) == sizeof(double),
              "this wrapper hands int columns and double values to hypre without copying");

// MPI and hypre, started once and finalised at exit (after every solver, which is destroyed
// before function-local statics are). An MPI that the program started itself is left to it.
class HypreRuntime {
 public:
  static void ensure_started() { static const HypreRuntime runtime; }

 private:
  HypreRuntime() {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) {
      // Open MPI's singleton start forks a daemon unless told it runs alone, as it does here.
      setenv("OMPI_MCA_ess_singleton_isolated", "1", 0);
      int provided = 0;
      if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
        throw std::runtime_error("BoomerAMG: MPI_Init_thread failed");
      }
      owns_mpi_ = true;
    }
    HYPRE_Init();
  }
  ~HypreRuntime() {
    HYPRE_Finalize();
    int finalised = 0;
    MPI_Finalized(&finalised);
    if (owns_mpi_ && !finalised) MPI_Finalize();
  }
  bool owns_mpi_ = false;
};

// The preconditioner's setup in a solve that reuses the kept one.
HYPRE_Int keep_setup(HYPRE_Solver, HYPRE_Matrix, HYPRE_Vector, HYPRE_Vector) { return 0; }

HYPRE_IJMatrix make_matrix(const SparseSystem& A, const std::vector<HYPRE_BigInt>& rows) {
  const int n = static_cast<int>(A.n_rows());
  HYPRE_IJMatrix m = nullptr;
  HYPRE_IJMatrixCreate(MPI_COMM_SELF, 0, n - 1, 0, n - 1, &m);
  HYPRE_IJMatrixSetObjectType(m, HYPRE_PARCSR);
  std::vector<HYPRE_Int> n_columns(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    n_columns[static_cast<std::size_t>(i)] =
        static_cast<HYPRE_Int>(A.row_start[i + 1] - A.row_start[i]);
  }
  HYPRE_IJMatrixSetRowSizes(m, n_columns.data());
  HYPRE_IJMatrixInitialize(m);
  HYPRE_IJMatrixSetValues(m, n, n_columns.data(), rows.data(), A.column.data(), A.value.data());
  HYPRE_IJMatrixAssemble(m);
  return m;
}

HYPRE_IJVector make_vector(std::span<const double> v, const std::vector<HYPRE_BigInt>& rows) {
  const int n = static_cast<int>(v.size());
  HYPRE_IJVector h = nullptr;
  HYPRE_IJVectorCreate(MPI_COMM_SELF, 0, n - 1, &h);
  HYPRE_IJVectorSetObjectType(h, HYPRE_PARCSR);
  HYPRE_IJVectorInitialize(h);
  HYPRE_IJVectorSetValues(h, n, rows.data(), v.data());
  HYPRE_IJVectorAssemble(h);
  return h;
}

template <class T>
T object_of(HYPRE_IJMatrix m) {
  void* object = nullptr;
  HYPRE_IJMatrixGetObject(m, &object);
  return static_cast<T>(object);
}

template <class T>
T object_of(HYPRE_IJVector v) {
  void* object = nullptr;
  HYPRE_IJVectorGetObject(v, &object);
  return static_cast<T>(object);
}

}  // namespace

// The kept setup: the AMG hierarchy and the matrix it was built from. hypre's BoomerAMG solve
// swaps in the current matrix on the finest level and keeps the coarse levels of the setup;
// both matrices are kept alive while the hierarchy may point at them.
struct BoomerAmgBicgstab::Hypre {
  HYPRE_Solver amg = nullptr;
  HYPRE_IJMatrix setup_matrix = nullptr;
  HYPRE_IJMatrix current_matrix = nullptr;
  std::size_t n_rows = 0;
  std::vector<HYPRE_BigInt> rows;  // 0, 1, ..., n - 1: the global row numbers of the one rank
  int solves_on_setup = 0;
  int first_iterations = 0;
  bool stale = true;

  ~Hypre() { drop(); }

  void drop() {
    if (amg) HYPRE_BoomerAMGDestroy(amg);
    if (current_matrix && current_matrix != setup_matrix) HYPRE_IJMatrixDestroy(current_matrix);
    if (setup_matrix) HYPRE_IJMatrixDestroy(setup_matrix);
    amg = nullptr;
    current_matrix = setup_matrix = nullptr;
    stale = true;
  }
};

BoomerAmgBicgstab::BoomerAmgBicgstab(double tolerance, AmgSetupReuse reuse)
    : hypre_(std::make_unique<Hypre>()), tolerance_(tolerance), reuse_(reuse) {
  if (reuse.max_solves < 1 || !(reuse.iteration_ratio >= 1.0)) {
    throw std::invalid_argument(
        "BoomerAMG setup reuse needs max_solves >= 1 and iteration ratio >= 1");
  }
  HypreRuntime::ensure_started();
}

BoomerAmgBicgstab::~BoomerAmgBicgstab() = default;

int BoomerAmgBicgstab::reuse_iteration_limit(int first_iterations) const {
  return static_cast<int>(std::ceil(reuse_.iteration_ratio * std::max(first_iterations, 1)));
}

AmgSolveResult BoomerAmgBicgstab::solve(const SparseSystem& A, std::span<const double> b,
                                        std::span<double> x, int max_iterations, bool force_setup) {
  Hypre& h = *hypre_;
  AmgSolveResult result;
  if (force_setup || h.stale || h.n_rows != A.n_rows() || h.solves_on_setup >= reuse_.max_solves) {
    h.drop();
  }
  if (h.rows.size() != A.n_rows()) {  // kept from solve to solve: no allocation per step
    h.rows.resize(A.n_rows());
    std::iota(h.rows.begin(), h.rows.end(), 0);
  }
  const std::vector<HYPRE_BigInt>& rows = h.rows;
  HYPRE_IJMatrix matrix = make_matrix(A, rows);
  HYPRE_IJVector rhs = make_vector(b, rows);
  HYPRE_IJVector solution = make_vector(x, rows);
  const auto parcsr = object_of<HYPRE_ParCSRMatrix>(matrix);
  const auto par_b = object_of<HYPRE_ParVector>(rhs);
  const auto par_x = object_of<HYPRE_ParVector>(solution);

  result.set_up = h.amg == nullptr;
  if (result.set_up) {
    HYPRE_BoomerAMGCreate(&h.amg);
    HYPRE_BoomerAMGSetPrintLevel(h.amg, 0);
    HYPRE_BoomerAMGSetMaxIter(h.amg, 1);  // one V-cycle per application
    HYPRE_BoomerAMGSetTol(h.amg, 0.0);
    h.setup_matrix = matrix;
    h.n_rows = A.n_rows();
    h.solves_on_setup = 0;
  } else {
    if (h.current_matrix && h.current_matrix != h.setup_matrix)
      HYPRE_IJMatrixDestroy(h.current_matrix);
  }
  h.current_matrix = matrix;

  HYPRE_Solver krylov = nullptr;
  HYPRE_ParCSRBiCGSTABCreate(MPI_COMM_SELF, &krylov);
  HYPRE_BiCGSTABSetTol(krylov, tolerance_);
  // A reused setup gets the iterations the rule allows it; past them the caller sets up afresh.
  const int allowed = result.set_up
                          ? max_iterations
                          : std::min(max_iterations, reuse_iteration_limit(h.first_iterations));
  HYPRE_BiCGSTABSetMaxIter(krylov, allowed);
  HYPRE_BiCGSTABSetPrintLevel(krylov, 0);
  HYPRE_BiCGSTABSetPrecond(krylov, reinterpret_cast<HYPRE_PtrToSolverFcn>(HYPRE_BoomerAMGSolve),
                           result.set_up
                               ? reinterpret_cast<HYPRE_PtrToSolverFcn>(HYPRE_BoomerAMGSetup)
                               : reinterpret_cast<HYPRE_PtrToSolverFcn>(keep_setup),
                           h.amg);
  HYPRE_ClearAllErrors();
  const auto start = std::chrono::steady_clock::now();
  HYPRE_ParCSRBiCGSTABSetup(krylov, parcsr, par_b, par_x);
  if (result.set_up) {
    result.setup_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  HYPRE_ParCSRBiCGSTABSolve(krylov, parcsr, par_b, par_x);
  result.hypre_error = (HYPRE_GetError() & ~HYPRE_ERROR_CONV) != 0;
  HYPRE_ClearAllErrors();
  HYPRE_Int iterations = 0;
  HYPRE_BiCGSTABGetNumIterations(krylov, &iterations);
  HYPRE_ParCSRBiCGSTABDestroy(krylov);
  HYPRE_IJVectorGetValues(solution, static_cast<HYPRE_Int>(x.size()), rows.data(), x.data());
  HYPRE_IJVectorDestroy(solution);
  HYPRE_IJVectorDestroy(rhs);

  result.iterations = iterations;
  result.solves_on_setup = ++h.solves_on_setup;
  if (result.set_up) h.first_iterations = iterations;
  h.stale = result.hypre_error ||
            (!result.set_up && iterations >= reuse_iteration_limit(h.first_iterations));
  return result;
}

}  // namespace sluice
