// Temperature (seed paper eq. 1, last line; eq. 13, sixth line): on free particles
//   T_a^{n+1} = T_a^n + dt (kappa L_a{T^n} - G . v_a^n)
// with L the USAW Laplacian of eq. (12) (B = 1, kappa outside) and G the scene's mean gradient
// (TemperatureSpec). Explicit in time; its limit dt <= viscous h^2 / kappa is in the time-step rule
// beside the viscous one (ProjectionStep2D::allowed_dt). The wall terms mirror the viscous ones:
//   Dirichlet wall (boundary.temperature = T_w): the vertex particles hold T_w (both its end
//     vertices too, whichever polyline owns them; where two Dirichlet walls meet, the mean of their
//     values; an inlet's own vertices keep the inflow temperature) and the boundary term
//     of eq. (12) takes (dT/dn)_as = (T_a - T_s) / dr_as with dr_as = max(r_as . n_s, dr) (eq. 21,
//     as the wall shear of eq. 20);
//   Neumann wall (boundary.heat_flux = q, the flux into the fluid over rho c_p):
//     (dT/dn)_s = -q / kappa times the scale |s| / (2 sum_{a free} V_a |grad gamma_as|); adiabatic
//     (neither key): 0. The scale makes the fluid receive q |s| exactly: in the continuum
//     int_Omega |grad gamma_as| dV = |s| / 2, but the free particles start dr/2 and more from the
//     wall (the strip before them is the vertex particles', which do not evolve), and their sum
//     gives only 0.63 |s| / 2 at h/dr = 2 (measured: the heated channel took 63 % of its flux);
//     the scale corrects that share whatever h/dr and the lattice;
//   velocity opening (inlet): the vertex particles hold the inflow temperature, (dT/dn)_s = 0
//     (eqs 19, 20); what the opening releases carries it;
//   pressure opening (outlet): zero gradient, (dT/dn)_s = 0.
// Where the vertex particles impose nothing (Neumann walls, outlets) they take the weighted mean
//   T_v = sum_b V_b F_vb T_b / sum_b V_b F_vb over the free b, F_vb = w'(r_vb) / r_vb,
// the value for which their pair exchange with the fluid, sum_b V_b V_v F_vb (T_v - T_b), vanishes:
// the heat then crosses such a wall only through the imposed flux, and a closed adiabatic box
// conserves sum_a V_a gamma_a T_a to round-off (the pair terms between free particles are
// antisymmetric once multiplied by V_a gamma_a; unit test
// Temperature2D.AdiabaticBoxConservesItsHeatToRoundOff).
#pragma once

#include <vector>

#include "boundary_spec.hpp"
#include "flow_spec.hpp"
#include "usaw_discretisation_2d.hpp"

namespace sluice {

// eq. (4): the buoyancy production of turbulent kinetic energy, G = beta K_T grad T . g (K_T the
// turbulent diffusivity nu_T / Pr_T). Negative in a stable stratification (T rising against g). A
// hook for k-epsilon, which does not exist yet: with it, dk/dt gains G and deps/dt gains
// C_eps3 (eps / k) G with C_eps3 = 1 where G <= 0, else 0 (section 2).
inline double buoyancy_production(double beta, double turbulent_diffusivity, const Vec2& grad_t, const Vec2& g) {
  return beta * turbulent_diffusivity * grad_t.dot(g);
}

// The heat balance of one step, per unit depth (K m^2 and K m^2 / s; times rho c_p: J/m, W/m).
struct HeatReport {
  double content = 0.0;      // sum over free a of V_a gamma_a T_a after the step
  double wall_rate = 0.0;    // sum V_a gamma_a kappa L_a{T}: what the boundaries give the fluid
  double source_rate = 0.0;  // sum V_a gamma_a (-G . v_a)
  double t_min = 0.0, t_max = 0.0;  // over the free particles after the step
};

class Temperature2D {
 public:
  // thermal: per polyline of disc.mesh (the scene's boundaries, in order).
  Temperature2D(UsawDiscretisation2D& disc, const TemperatureSpec& spec,
                std::vector<ThermalBoundarySpec> thermal, double dr);

  // Switches the particles' temperature on: T = spec.initial on free particles, vertices as above.
  void initialise();

  // The vertex values of the step (Dirichlet values, or the no-exchange mean) and the scale of the
  // imposed fluxes, for the current positions.
  void set_vertex_temperatures();

  // dT/dt at free particle a: kappa L_a{T} - G . v_a.
  double rate(std::size_t a) const;

  // The diffusion part kappa L_a{T} alone.
  double diffusion(std::size_t a) const;

  // T^{n+1} = T^n + dt rate on every free particle, at the step's old positions and velocities,
  // with the vertex values of set_vertex_temperatures (called first, for the positions of the
  // step: the projection step does so before the buoyancy needs them); the report's content is at those positions too, so that
  // content^{n+1} - content^n = dt (wall_rate + source_rate) to round-off.
  HeatReport advance(double dt);

  // The Boussinesq factor 1 - beta (T_a - T_0) of eq. (1): the body force is g times it.
  double buoyancy_factor(std::size_t a) const {
    return 1.0 - spec_.expansion * (disc_.particles.temperature[a] - spec_.reference);
  }

  // sum over free a of V_a gamma_a T_a
  double heat_content() const;

  const TemperatureSpec& spec() const { return spec_; }

 private:
  enum class SegmentCondition { dirichlet, flux };
  UsawDiscretisation2D& disc_;
  TemperatureSpec spec_;
  std::vector<ThermalBoundarySpec> thermal_;
  double dr_;
  std::vector<SegmentCondition> segment_condition_;
  std::vector<double> segment_gradient_;  // flux segments: (dT/dn)_s
  std::vector<double> flux_scale_;        // per segment, this step (see above)
  std::vector<char> vertex_fixed_;        // per mesh vertex: holds an imposed value
  std::vector<double> vertex_value_;      // that value
  std::vector<double> increment_, diffusion_;  // dt rate and kappa L{T}, kept: no allocation per step
};

}  // namespace sluice
