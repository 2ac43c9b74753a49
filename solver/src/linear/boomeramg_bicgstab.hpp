// hypre's Bi-CGSTAB preconditioned by one BoomerAMG V-cycle (algebraic multigrid), for the PPE
// A p = B (Leroy et al. 2016, eqs 27-30) at sizes where Jacobi's iteration count, which grows
// like the square root of the number of rows, makes Bi-CGSTAB slow. The AMG setup (coarsening,
// interpolation, Galerkin products) costs a few solves, so it is kept across solves and rebuilt
// by the rule in AmgSetupReuse. hypre and MPI stay inside this module: the header sees neither.
#pragma once

#include <memory>
#include <span>

#include "sparse_system.hpp"

namespace sluice {

// When a kept setup is rebuilt: after max_solves solves on it (the one right after the setup
// included; 1 rebuilds it for every solve), or when the number of rows changed (the hierarchy no
// longer fits). A solve on a reused setup may take ceil(iteration_ratio x the iterations of the
// first solve on it); one that needs that many drops the setup, and one that does not converge
// within them is left to the caller to repeat on a fresh setup.
struct AmgSetupReuse {
  int max_solves = 1;
  double iteration_ratio = 2.0;
};

struct AmgSolveResult {
  int iterations = 0;
  bool set_up = false;         // this solve built a new AMG setup
  int solves_on_setup = 0;     // this solve's place on its setup, 1 right after the setup
  double setup_seconds = 0.0;  // spent building the setup, 0 when it was reused
  bool hypre_error = false;    // hypre returned an error other than "did not converge"
};

class BoomerAmgBicgstab {
 public:
  BoomerAmgBicgstab(double tolerance, AmgSetupReuse reuse);
  ~BoomerAmgBicgstab();
  BoomerAmgBicgstab(const BoomerAmgBicgstab&) = delete;
  BoomerAmgBicgstab& operator=(const BoomerAmgBicgstab&) = delete;

  // Iterates from x (the warm start) to at most max_iterations; x is the last iterate on exit.
  // Drops a kept setup first if the reuse rule says so (or force_setup). Expects a well-formed,
  // finite system with b != 0.
  AmgSolveResult solve(const SparseSystem& A, std::span<const double> b, std::span<double> x,
                       int max_iterations, bool force_setup = false);

 private:
  int reuse_iteration_limit(int first_iterations) const;

  struct Hypre;
  std::unique_ptr<Hypre> hypre_;
  double tolerance_;
  AmgSetupReuse reuse_;
};

}  // namespace sluice
