// The mechanical energy budget of one projection step (free particles only): kinetic energy
// E_k = sum_a rho V_a |u_a|^2 / 2 and potential energy E_p = -sum_a rho V_a g . r_a, and what each
// stage of the step adds to them. The stages change either the velocities (viscous prediction, body
// force, pressure correction, the velocity filter, the wall safeguard) or the positions (advection, shifting), or the
// particle set (openings), so
//   (E_k + E_p)^{n+1} - (E_k + E_p)^n = sum of the terms below
// to round-off. In the continuum the body-force work and the potential lost by advection cancel and
// the pressure does no work (div u = 0, p = 0 at the surface, u . n = 0 at walls): what is left is
// the viscous dissipation. A term that is positive on average is what feeds a growing motion.
#pragma once

#include <span>

#include "particles.hpp"

namespace sluice {

struct EnergyBudget {
  double kinetic = 0.0;              // E_k at the end of the step
  double potential = 0.0;            // E_p at the end of the step
  double work_viscous = 0.0;         // E_k(u + dt nu L{u}) - E_k(u)
  double work_body_force = 0.0;      // E_k(v~) - E_k(u + dt nu L{u})
  double work_pressure = 0.0;        // E_k(v~ - dt/rho G{p}) - E_k(v~)
  double safeguard = 0.0;            // kinetic energy the wall safeguard removed (<= 0)
  double filter = 0.0;               // kinetic energy the velocity filter removed (<= 0)
  double potential_advection = 0.0;  // E_p change by r += dt u
  double potential_shifting = 0.0;   // E_p change by the shifting displacement
  double openings = 0.0;             // E_k + E_p of particles created minus removed at openings
};

// sum_a rho V_a |u_a|^2 / 2 over the free particles of velocity field u.
template <int Dim>
double kinetic_energy(const Particles<Dim>& p, std::span<const Vec<Dim>> u, double rho) {
  double e = 0.0;
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (p.kind[a] == ParticleKind::free) e += 0.5 * rho * p.volume[a] * u[a].squaredNorm();
  }
  return e;
}

// E_k(u + du) - E_k(u) = sum_a rho V_a (u_a . du_a + |du_a|^2 / 2) over the free particles, without
// the cancellation of the difference of two sums.
template <int Dim>
double kinetic_energy_change(const Particles<Dim>& p, std::span<const Vec<Dim>> u,
                             std::span<const Vec<Dim>> du, double rho) {
  double e = 0.0;
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (p.kind[a] == ParticleKind::free) e += rho * p.volume[a] * (u[a].dot(du[a]) + 0.5 * du[a].squaredNorm());
  }
  return e;
}

// -sum_a rho V_a g . dx_a over the free particles: the potential energy that displacements dx add.
template <int Dim>
double potential_change(const Particles<Dim>& p, std::span<const Vec<Dim>> dx, double rho,
                        const Vec<Dim>& g) {
  double e = 0.0;
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (p.kind[a] == ParticleKind::free) e -= rho * p.volume[a] * g.dot(dx[a]);
  }
  return e;
}

// -sum_a rho V_a g . r_a over the free particles.
template <int Dim>
double potential_energy(const Particles<Dim>& p, double rho, const Vec<Dim>& g) {
  return potential_change<Dim>(p, p.position, rho, g);
}

}  // namespace sluice
