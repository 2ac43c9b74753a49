// The implicit viscous step (time.viscous_step = "implicit"): backward Euler on the viscous part of
// the prediction (eq. 13, third line, B = nu constant),
//   (I - dt nu L) v~ = v^n + dt f,
// L the USAW Laplacian of eq. (12) with the wall shear of eqs (20), (21) exactly as the explicit
// step evaluates it (viscous_term_2d.hpp), solved per velocity component with the scene's
// LinearSolver interface, warm-started from v^n.
//
// The matrix. Row a of L{u}_a (eq. 12, B = 1, the 2 of B_a + B_b included):
//   L{u}_a = 1/gamma_a [ sum_b c_ab (u_a - u_b) - sum_s 2 |grad gamma_as| (du/dn)_as ],
//   c_ab = 2 V_b w'(r_ab) / r_ab (<= 0),
//   (du/dn)_as = (u_a - u_s) / dr_as, dr_as = max(r_as . n_s, dr) on a wall or a velocity
//   opening (u_s the wall's velocity, or the mean of the opening's two vertex values), 0 on a
//   pressure opening (eq. 25).
// The unknowns are the free particles' velocities; the vertex particles' velocities and u_s are
// Dirichlet data, their values of v^n as the explicit step takes them (a wall vertex carries its
// wall's velocity, constant in time; an open vertex its opening's of step n). With
// d_a = dt nu / gamma_a, row a (a free) of (I - dt nu L) is
//   diagonal:          1 + d_a [ sum_b (-c_ab) + sum_{s wall, velocity} 2 |grad gamma_as| / dr_as ]
//   column b, b free:  d_a c_ab                                   (<= 0: an M-matrix, strictly
//                                                                  diagonally dominant by the 1)
// and its right-hand side, the known terms moved over:
//   b_a = v_a^n + dt f_a + d_a [ sum_{b vertex} (-c_ab) u_b + sum_{s wall, velocity} 2 |grad gamma_as| u_s / dr_as ].
// A vertex particle's row is the identity with its own velocity on the right (its value is not
// used: the caller keeps its predicted vertex velocity). The pair b = a adds c_aa (u_a - u_a) = 0
// and is left out. At small dt the solution differs from the explicit v^n + dt (nu L{v^n} + f) by
// dt^2 nu^2 L{L{v}} + O(dt^3) per step.
#pragma once

#include <span>
#include <vector>

#include "linear_solver.hpp"
#include "sparse_system.hpp"
#include "usaw_discretisation_2d.hpp"

namespace sluice {

struct ImplicitViscousSystem {
  SparseSystem matrix;                  // I - dt nu L, one row per particle
  std::vector<double> rhs_x, rhs_y;     // b per component
};

// explicit_part: v^n + dt f on the free particles (other entries are not read); velocity: v^n on
// every particle (the vertex particles' values are the Dirichlet data).
void assemble_implicit_viscous_2d(const UsawDiscretisation2D& disc, std::span<const Vec2> velocity,
                                  std::span<const Vec2> explicit_part, double nu, double dt, double dr,
                                  ImplicitViscousSystem& system);

// Solves both components into v (its entries on entry are the initial guess, v^n: the warm
// start). The report is the x component's with the y component's iterations added and the
// larger residual; converged only if both are.
SolveReport solve_implicit_viscous_2d(LinearSolver& solver, const ImplicitViscousSystem& system,
                                      std::span<Vec2> v);

// The solver of the viscous system: Jacobi-preconditioned Bi-CGSTAB (the matrix is strictly
// diagonally dominant), relative residual 1e-10.
LinearSolverOptions implicit_viscous_solver_options();

}  // namespace sluice
