// k-epsilon turbulence on the USAW particles (seed paper eqs 1-4 and 13, Table 1; the closure at a
// point is k_epsilon_closure.hpp, the log law wall_function.hpp). Per step, at the positions and
// velocities u^n of the step:
//   0. the vertices of a log-law inlet (profile = "log_law", log_law_inlet.hpp) below its depth d
//      take k and epsilon of eq. (38) at their height above its bed; the others:
//   1. wall vertices take the no-exchange means k_v = sum_b V_b F_vb k_b / sum_b V_b F_vb over the
//      free b (F_vb = w'(r_vb) / r_vb), the same for epsilon: their pair exchange with the fluid
//      vanishes, dk/dn = deps/dn = 0 at the wall (as Temperature2D's adiabatic walls); nu_T = 0 on
//      every vertex particle (section 2);
//   2. free particles: P_a of eq. (3) with S_a from the velocity gradient renormalised over the
//      free particles (exact for a linear field whatever the wall, which the log-law velocity
//      jump at the wall would otherwise dominate); D_k = (1/gamma_a) sum_b V_b (nu_k,a + nu_k,b)
//      (k_a - k_b) w'(r_ab)/r_ab, eq. (12) with nu_k = nu + nu_T / sigma_k, no boundary term
//      (zero flux), the same for epsilon with sigma_eps; the step of eq. (13) with implicit sinks;
//   3. the wall function in the first row (free particles nearer than 1.5 dr to a wall, at y_a
//      from it: the lattice's first row sits at dr, lattice_fill_2d.hpp): P_a = u_*^3 / (kappa y_a), u_* of the log law for the particle's tangential speed
//      relative to the wall, and epsilon_a = C_mu^{3/4} k_a^{3/2} / (kappa y_a) after the step
//      (Launder & Spalding 1974): in equilibrium (P = eps) k_a = u_*^2 / sqrt(C_mu);
//   4. nu_T^{n+1} = C_mu k^2 / eps on the free particles for the momentum equation, whose viscous
//      term becomes L{nu + nu_T, u} of eq. (12): the pairs between free particles (and open
//      vertices) with B_a + B_b, the wall vertices left out (their u = u_wall is the no-slip
//      value, which a log-law profile does not reach at the first row), and the wall's boundary
//      term carrying the wall function's shear stress instead of nu (u_a - u_s) / dr_as (eq. 20):
//        B_s (du/dn)_as = c_s u_*,as^2 t_as,
//      t_as the direction of the velocity relative to the wall, tangential to s, u_*,as of the log
//      law at y_as = max(r_as . n_s, dr / 2) (the particle's own distance: eq. 21's floor at dr
//      would evaluate the log law one half spacing too far out for the first row), and c_s =
//      |s| / (2 sum_{a free} V_a |grad gamma_as|) the scale with which the fluid receives exactly
//      the stress u_*^2 |s| (weights V_a gamma_a; Temperature2D's flux scale, for the same reason).
//      Openings keep the laminar boundary term with B = nu + nu_T,a.
// The buoyancy production G of eq. (4) enters through buoyancy_production (temperature_2d.hpp)
// where the scene has temperature: G = beta (nu_T / Pr_T) grad T . g, Pr_T = 0.85.
#pragma once

#include <span>
#include <vector>

#include "flow_spec.hpp"
#include "usaw_discretisation_2d.hpp"

namespace sluice {

// The wall shear of a step: sum over wall segments of the stress the fluid receives.
struct TurbulenceReport {
  double wall_force = 0.0;     // |sum_a V_a gamma_a (wall term)_a|, m^3/s^2 per unit depth
  double wall_length = 0.0;    // sum of |s| over the wall segments beside the fluid, m
  double nu_t_max = 0.0;       // m^2/s, after the step
  double k_max = 0.0;          // m^2/s^2
  // the mean shear velocity sqrt(wall_force / wall_length), m/s
  double u_star() const { return wall_length > 0.0 ? std::sqrt(wall_force / wall_length) : 0.0; }
};

class KEpsilon2D {
 public:
  KEpsilon2D(UsawDiscretisation2D& disc, const TurbulenceSpec& spec, const FluidProperties& fluid, double dr);

  // Switches k and epsilon on: the uniform start, or eq. (38) with the velocity along x where the
  // scene gives log_law_u_star (then the free particles' velocities are set too).
  void initialise();

  // Stages 1-3 above: k^{n+1}, eps^{n+1} from the velocities u^n, then nu_T^{n+1} and the wall
  // scale for the momentum term. grad_t_expansion: beta and the particles' T where temperature is
  // on (else beta = 0: no G).
  void advance(double dt, double expansion = 0.0);

  // nu_T^n and the scale for the positions of the step without advancing k (a resumed run's first
  // step calls advance, which does it; this is for allowed_dt and tests).
  void update_eddy_viscosity();

  // nu L{u} + the eddy part at free particle a: the viscous acceleration of eq. (13), third line.
  Vec2 viscous_acceleration(std::span<const Vec2> velocity, std::size_t a) const;

  // The wall shear the momentum term applies this step (after viscous_acceleration on all a).
  TurbulenceReport report(std::span<const Vec2> velocity) const;

  double max_eddy_viscosity() const;
  std::span<const double> eddy_viscosity() const { return nu_t_; }
  const TurbulenceSpec& spec() const { return spec_; }

  // The velocity gradient at a over the free particles, renormalised (exact for linear fields).
  Mat<2> velocity_gradient(std::span<const Vec2> velocity, std::size_t a) const;
  // Distance and unit normal (into the fluid) of the nearest wall segment in a's support; distance
  // +inf where none.
  double nearest_wall(std::size_t a, Vec2& normal, Vec2& wall_velocity) const;
  // u_* of the log law at free particle a against its nearest wall (0 where none).
  double first_row_shear_velocity(std::span<const Vec2> velocity, std::size_t a, double& y) const;

  static constexpr double kTurbulentPrandtl = 0.85;
  static constexpr double kFirstRow = 1.5;  // the wall function's row: y < 1.5 dr

 private:
  void set_vertex_values();
  Vec2 wall_stress(std::span<const Vec2> velocity, std::size_t a, int s) const;
  double scalar_diffusion(std::span<const double> field, double sigma, std::size_t a) const;

  UsawDiscretisation2D& disc_;
  TurbulenceSpec spec_;
  FluidProperties fluid_;
  double dr_;
  std::vector<double> nu_t_;        // per particle, 0 on vertices
  std::vector<double> wall_scale_;  // c_s per segment
  std::vector<double> k_next_, eps_next_;
  std::vector<double> log_law_bed_;  // per polyline: a log-law inlet's bed along -g (empty: none)
};

}  // namespace sluice
