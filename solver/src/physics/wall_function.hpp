// The log law of the wall (seed paper eqs 38, 39; Launder & Spalding 1972), kappa and C_r from the
// scene (TurbulenceSpec, 0.41 and 5.2):
//   u / u_* = (1/kappa) ln(y u_* / nu) + C_r                                   (eq. 38, first line)
// Given the tangential speed u_t at distance y from a wall, u_* solves y+ (ln(y+)/kappa + C_r) =
// u_t y / nu for y+ = y u_* / nu by Newton's method (the left side is increasing and convex in y+).
// Below the crossing y+_c of the log law with the viscous sublayer's u+ = y+ (y+_c = 11.0 for the
// Table 1 constants) the sublayer holds: u_* = sqrt(nu u_t / y), the laminar wall shear.
// The depth-averaged log profile is eq. (39), U = u_* ((ln(u_* d / nu) - 1)/kappa + C_r), which
// gives u_* from U and d the same way; eq. (38) is also the inflow profile of k and epsilon.
#pragma once

#include <cmath>
#include <stdexcept>

#include "flow_spec.hpp"

namespace sluice {

// y+_c: the y+ where the log law meets u+ = y+ (fixed point of y = ln(y)/kappa + C_r).
inline double sublayer_edge(const TurbulenceSpec& c) {
  double y = 11.0;
  for (int i = 0; i < 100; ++i) {
    const double next = y - (y - std::log(y) / c.kappa - c.c_r) / (1.0 - 1.0 / (c.kappa * y));
    if (std::abs(next - y) < 1e-15 * y) return next;
    y = next;
  }
  return y;
}

namespace detail {
// z with z (ln(z) / kappa + b) = rhs (rhs > 0, z above exp(-kappa b - 1), where it is increasing);
// Newton from the right of the root, where it converges monotonically (convex function).
inline double solve_z_log_z(double rhs, double kappa, double b) {
  double z = std::max(rhs, std::exp(1.0 - kappa * b));  // z (ln z / kappa + b) >= rhs here
  for (int i = 0; i < 200; ++i) {
    const double f = z * (std::log(z) / kappa + b) - rhs;
    const double next = z - f / (std::log(z) / kappa + b + 1.0 / kappa);
    if (std::abs(next - z) <= 1e-15 * z) return next;
    z = next;
  }
  return z;
}
}  // namespace detail

// u_* of the log law (or of the sublayer below y+_c) for tangential speed u_t >= 0 at distance y > 0.
inline double wall_shear_velocity(const TurbulenceSpec& c, double u_t, double y, double nu) {
  if (u_t <= 0.0) return 0.0;
  const double y_c = sublayer_edge(c);
  const double re = u_t * y / nu;  // = y+ u+
  if (re <= y_c * y_c) return std::sqrt(nu * u_t / y);  // sublayer: u+ = y+
  return detail::solve_z_log_z(re, c.kappa, c.c_r) * nu / y;
}

// eq. (39) solved for u_*: the shear velocity of a log-law layer of depth d and mean velocity U > 0.
inline double depth_mean_shear_velocity(const TurbulenceSpec& c, double U, double d, double nu) {
  if (!(U > 0.0 && d > 0.0)) throw std::invalid_argument("eq. (39) needs U > 0 and d > 0");
  // z = u_* d / nu: z ((ln z - 1)/kappa + C_r) = U d / nu
  return detail::solve_z_log_z(U * d / nu, c.kappa, c.c_r - 1.0 / c.kappa) * nu / d;
}

struct LogLawState {
  double u = 0.0, k = 0.0, epsilon = 0.0;
};

// eq. (38) at distance y from the bed, depth d: u, k = u_*^2 / sqrt(C_mu) (1 - y/d),
// epsilon = u_*^3 / (kappa y) (1 - y/d). The factor (1 - y/d) is held at `floor` or above (0 is
// eq. 38 itself; > 0 keeps a layer's top turbulent), and u at y+ below y+_c is the sublayer's.
inline LogLawState log_law_profile(const TurbulenceSpec& c, double u_star, double y, double d,
                                   double nu, double floor = 0.0) {
  LogLawState s;
  const double y_plus = y * u_star / nu;
  s.u = y_plus <= sublayer_edge(c) ? u_star * y_plus : u_star * (std::log(y_plus) / c.kappa + c.c_r);
  const double f = std::max(1.0 - y / d, floor);
  s.k = u_star * u_star / std::sqrt(c.c_mu) * f;
  s.epsilon = u_star * u_star * u_star / (c.kappa * y) * f;
  return s;
}

}  // namespace sluice
