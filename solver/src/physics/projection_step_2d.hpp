// One time step of the incompressible SPH scheme with USAW walls (seed paper section 4, eq. 13
// without k-epsilon and temperature), its stages in the paper's order:
//   1. time step from the rule of Violeau & Leroy 2015 (advective, viscous, body force);
//   1b. dry vertex particles (above a free surface) leave the sums for the step;
//   2. viscous prediction  v~ = v + dt (L{nu, u} + g), no-slip walls through the vertex values
//      and the wall shear (du/dn)_as = (u_a - u_s) / dr_as (eqs 20, 21); with temperature the
//      body force is Boussinesq's g (1 - beta (T^n - T_0)) (eq. 13, third line); with
//      time.viscous_step = "implicit" (I - dt nu L) v~ = v + dt g instead (implicit_viscous_2d.hpp);
//   2a. with k-epsilon (k_epsilon_2d.hpp): k, epsilon to n+1 from u^n (eq. 13, first two lines),
//       then nu_T^{n+1}; the prediction's viscous term is L{nu + nu_T, u} with the wall function;
//   2b. temperature T^{n+1} = T^n + dt kappa L{T^n} (eq. 13, sixth line; temperature_2d.hpp);
//   3. free surface: particles whose position divergence D{r} falls below a threshold get p = 0;
//   3b. openings: the pressure conditions of the step (Orlanski, Bernoulli;
//   open_boundaries_2d.hpp);
//   4. pressure Poisson equation L{p} = rho/dt D{v~} (eqs 27, 28) with the wall Neumann condition
//      (dp/dn)_s = rho/dt (v~_s - v_wall) . n_s (eq. 14), solved by Bi-CGSTAB or UMFPACK; the
//      Laplacian optionally made exact for linear fields (PressureOptions::consistent_laplacian;
//      the assembly in ppe_assembly_2d.hpp);
//   5. correction v = v~ - dt/rho G{p}: G+ (eq. 5) in the paper, G- renormalised by default here
//      (see PressureGradient in flow_spec.hpp);
//   5b. where the scene asks for it, the velocity filter u_a += eps sum_b phi_ab V_b w_ab (u_b - u_a)
//       (velocity_filter.hpp), which stabilises free surfaces at low viscosity;
//      within dr/2 of a wall the velocity into it is removed (a counted safeguard);
//   6. advection r += dt v, plus Fickian shifting (Lind et al. 2012) with the USAW concentration
//      gradient sum_b V_b grad w_ab - grad gamma_a, which vanishes on a uniform lattice at a wall
//      (within dr of a moving wall the shift's part into it is removed);
//   6b. openings: particles in and out, vertex masses (eqs 15-18, open_boundaries_2d.hpp);
//   7. neighbour lists and gamma for the new positions.
// Walls have a fixed shape: a wall vertex keeps its wall's velocity u_w (zero at rest; a sliding
// wall's is tangential, boundary_spec.hpp) and its predicted velocity is v~_v = u_w + dt g, so
// (dp/dn)_s = rho/dt (v~_s - u_w) . n_s = rho g . n_s and the hydrostatic state is exact.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>

#include "energy_budget.hpp"
#include "flow_spec.hpp"
#include "implicit_viscous_2d.hpp"
#include "k_epsilon_2d.hpp"
#include "linear_solver.hpp"
#include "open_boundaries_2d.hpp"
#include "ppe_assembly_2d.hpp"
#include "run_failure.hpp"
#include "temperature_2d.hpp"
#include "usaw_discretisation_2d.hpp"

namespace sluice {

struct StageSeconds {
  double neighbours = 0.0;
  double operators = 0.0;
  double ppe_assembly = 0.0;
  double ppe_solve = 0.0;
};

struct StepReport {
  double dt = 0.0;
  SolveReport ppe;
  int n_free_surface = 0;
  int n_held_off_walls = 0;  // particles whose velocity into a wall was removed (a safeguard)
  bool ppe_resolved = false;  // the PPE was solved twice: dt changed (see advance)
  EnergyBudget energy;
  StageSeconds seconds;
  HeatReport heat;  // scenes with temperature
  TurbulenceReport turbulence;  // scenes with k-epsilon
  SolveReport viscous;  // the implicit viscous step's two solves (time.viscous_step = "implicit")
};

class ProjectionStep2D {
 public:
  // thermal: the temperature conditions per polyline of disc.mesh (scenes with temperature).
  ProjectionStep2D(UsawDiscretisation2D& disc, const FlowSpec& flow, double dr,
                   std::vector<ThermalBoundarySpec> thermal = {});

  // Temperature, where the scene switches it on (else none: no T array, no cost).
  const std::optional<Temperature2D>& temperature() const { return temperature_; }
  std::optional<Temperature2D>& temperature() { return temperature_; }

  // k-epsilon, where the scene switches it on (else none: no k, epsilon arrays, no cost).
  const std::optional<KEpsilon2D>& turbulence() const { return turbulence_; }
  std::optional<KEpsilon2D>& turbulence() { return turbulence_; }

  // The time step the rule allows now.
  double allowed_dt() const;

  // Advances the particles from time to time + dt (dt at most allowed_dt(); the caller may shorten
  // it to land on an output time). Throws RunFailure.
  StepReport advance(double dt, std::int64_t step, double time);

  // Empties the open vertices that have no fluid beside them; once, at the start of a fresh run.
  void empty_dry_open_vertices();

  // The step before this one, for the lagged G{p^n} (a resumed run restores it).
  double previous_dt() const { return previous_dt_; }
  void set_previous_dt(double dt) { previous_dt_ = dt; }

  // A relative change of dt beyond which the lagged G{p^n} is recomputed from this step's pressure.
  static constexpr double kLaggedDtChange = 0.2;

  const OpenBoundaries2D& open_boundaries() const { return open_; }
  OpenBoundaries2D& open_boundaries() { return open_; }

 private:
  void mark_dry_vertices();
  double wetness(std::size_t vertex_particle) const;
  std::vector<double> segment_pressures() const;
  Vec2 pressure_gradient(PressureGradient kind, std::span<const double> p_s, std::size_t a) const;
  void invert_gradient_moments();
  void predict_velocity(double dt, std::int64_t step, StepReport& report);
  void predict_free_and_vertex_velocities(double dt, std::int64_t step, StepReport& report);
  void solve_viscous_implicitly(double dt, std::int64_t step, StepReport& report);
  Vec2 body_force_increment(double dt, std::size_t a) const;
  int detect_free_surface();
  void project_pressure(double dt, std::int64_t step, StepReport& report);
  SolveReport solve_pressure(double dt, StageSeconds& seconds);
  void correct_velocity(double dt, EnergyBudget& energy);
  void filter_velocities(EnergyBudget& energy);
  int keep_off_the_walls(EnergyBudget& energy);  // returns how many particles it held
  bool keep_off_the_walls(std::size_t a);
  // moving_only: only the walls that move (BoundaryMesh2D::segment_wall_velocity not zero)
  bool remove_part_into_walls(std::size_t a, Vec2& v, double within,
                              bool moving_only = false) const;
  void advect_and_shift(double dt, EnergyBudget& energy);
  void exchange_mass_at_openings(double dt, std::int64_t step, EnergyBudget& energy);
  void refresh_neighbours(std::int64_t step);
  void check_finite(std::int64_t step) const;

  UsawDiscretisation2D& disc_;
  const FlowSpec& flow_;
  double dr_;
  double previous_dt_ = 0.0;  // 0: no step yet
  bool any_moving_wall_ = false;  // a wall of the scene slides (boundary_spec.hpp)
  std::unique_ptr<LinearSolver> linear_solver_;
  std::unique_ptr<LinearSolver> viscous_solver_;  // time.viscous_step = "implicit" only
  ImplicitViscousSystem viscous_system_;          // reused from step to step
  std::vector<Vec2> viscous_solution_;
  OpenBoundaries2D open_;
  std::optional<Temperature2D> temperature_;
  std::optional<KEpsilon2D> turbulence_;
  std::vector<Vec2> predicted_;           // v~ on every particle
  std::vector<Vec2> viscous_increment_;  // dt nu L{u} of the prediction, for the energy budget
  std::vector<double> pressure_solution_;
  PressurePoissonSystem ppe_;  // reused from step to step
  std::vector<Vec2> previous_pressure_gradient_;  // G{p^n} for the consistent Laplacian
  std::vector<Vec2> shift_work_, deficit_work_;  // the shifting's, kept: no allocation per step
  std::vector<double> filter_weight_work_;       // the velocity filter's
  std::vector<Vec2> filter_change_work_;
  std::vector<Mat<2>> inverse_moment_;  // M_a^-1 of the renormalised gradient, this step's positions
};

}  // namespace sluice
