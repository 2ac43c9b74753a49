// The k-epsilon closure at one point (seed paper eqs 1-4 and 13, Table 1), free of particles:
//   nu_T = C_mu k^2 / epsilon                                                      (eq. 2)
//   P    = min(sqrt(C_mu) k S, nu_T S^2),  S = sqrt(2 S_ij S_ij)                   (eq. 3)
//   G    = beta K_T grad T . g  (buoyancy_production in temperature_2d.hpp)        (eq. 4)
// and the step of eq. (13), first two lines, explicit in the sources and diffusion and implicit in
// the sinks (the sink eps^n k^{n+1} / k^n and C_eps2 (eps^n / k^n) eps^{n+1}):
//   k^{n+1}   = (k^n + dt (P + G + D_k)) / (1 + dt eps^n / k^n)
//   eps^{n+1} = (eps^n + dt ((eps^n / k^n)(C_eps1 P + C_eps3 G) + D_eps)) / (1 + dt C_eps2 eps^n / k^n)
// with C_eps3 = 1 where G <= 0, else 0 (section 2). Both stay positive whenever the explicit part
// does, whatever dt: the reason for the implicit sinks.
#pragma once

#include <algorithm>
#include <cmath>

#include "flow_spec.hpp"
#include "vec.hpp"

namespace sluice {

// eq. (2)
inline double eddy_viscosity(const TurbulenceSpec& c, double k, double epsilon) {
  return c.c_mu * k * k / epsilon;
}

// S = sqrt(2 S_ij S_ij) of the velocity gradient g (g(i, j) = du_i / dx_j), S_ij its symmetric part.
inline double strain_rate(const Mat<2>& g) {
  const Mat<2> s = 0.5 * (g + g.transpose());
  return std::sqrt(2.0 * (s.array() * s.array()).sum());
}

// eq. (3), the mixed linear-quadratic production of Guimet & Laurence.
inline double production(const TurbulenceSpec& c, double k, double epsilon, double strain) {
  return std::min(std::sqrt(c.c_mu) * k * strain, eddy_viscosity(c, k, epsilon) * strain * strain);
}

struct KEpsilonValues {
  double k = 0.0, epsilon = 0.0;
};

// One step of eq. (13), first two lines. P, G the production terms, d_k and d_eps the diffusion
// terms (1/rho) L{mu_k, k} and (1/rho) L{mu_eps, eps}, all at time n.
inline KEpsilonValues k_epsilon_step(const TurbulenceSpec& c, KEpsilonValues n, double dt, double P,
                                     double G, double d_k, double d_eps) {
  const double rate = n.epsilon / n.k;  // 1 / the turbulence time scale
  const double c_eps3 = G <= 0.0 ? 1.0 : 0.0;
  KEpsilonValues next;
  next.k = (n.k + dt * (P + G + d_k)) / (1.0 + dt * rate);
  next.epsilon = (n.epsilon + dt * (rate * (c.c_eps1 * P + c_eps3 * G) + d_eps)) / (1.0 + dt * c.c_eps2 * rate);
  next.k = std::max(next.k, c.k_min);
  next.epsilon = std::max(next.epsilon, c.epsilon_min);
  return next;
}

}  // namespace sluice
