// The pressure Poisson equation of the projection step (seed paper eqs 27-29) as a sparse system
// A p = B. Eq. (28) for walls, every row multiplied by -gamma_a so that the matrix has a positive
// diagonal and non-positive off-diagonal entries (Jacobi and ILU like that):
//   sum_b c_ab (p_a - p_b) = -gamma_a rho/dt D_a{v~} - 2 sum_s (dp/dn)_s |grad gamma_as|,
// c_ab = -2 V_b w'(r_ab)/r_ab > 0, (dp/dn)_s = rho/dt (v~_s - v_wall) . n_s (eq. 14). Pressure
// openings add (dp/dn)_s = (p_a - p_s) / dr_as (eq. 28); free-surface rows are p = 0 and open
// vertices' rows their prescribed pressure (eq. 29), kept as identity rows. Optionally (the
// consistent Laplacian, PressureOptions) -2 G{p^n}_a . d_a is added to the right-hand side, which
// makes every row exact for linear pressure fields next to walls and free surfaces. Without any
// row of known pressure the pressure is fixed to 0 at one particle (Neumann walls only determine
// it up to a constant) and the right-hand side is made compatible.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "flow_spec.hpp"
#include "open_boundaries_2d.hpp"
#include "sparse_system.hpp"
#include "usaw_discretisation_2d.hpp"

namespace sluice {

struct PressurePoissonSystem {
  SparseSystem matrix;
  std::vector<double> rhs;
  std::vector<char> known_pressure;  // per row: free surface or open vertex, an identity row
  // Without any row of known pressure: the row fixed to p = 0.
  std::optional<std::size_t> pinned_row;
};

// predicted: v~ on every particle; previous_gradient: G{p^n} on every particle, read only for the
// consistent Laplacian. The system's storage is reused from call to call.
void assemble_pressure_poisson_2d(const UsawDiscretisation2D& disc,
                                  const OpenBoundaries2D& openings, const PressureOptions& options,
                                  double rho, double dt, double dr, std::span<const Vec2> predicted,
                                  std::span<const Vec2> previous_gradient,
                                  PressurePoissonSystem& system);

}  // namespace sluice
