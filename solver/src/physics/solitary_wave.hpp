// The solitary wave an inlet generates (seed paper section 7.2, eqs 32-33; first-order
// Boussinesq / KdV, shared/reference_data/README.md): at the inlet, x = x_inlet,
//   eta(t) = A sech^2[k (x_inlet - C t - x0)],  k = sqrt(3 A / (4 d^3)),  C = sqrt(g (d + A)),
// with x0 = x_inlet - 4 / k (shared/seed/NOTES.md: the crest starts 4 / k upstream of the inlet, so
// that eta(0) = A sech^2(4) = 1.3e-3 A), the depth d_t = d + eta, and over it, eq. (33),
//   u_x = C eta / d_t (uniform: the depth-mean velocity),  u_z = (z / d_t) d eta / dt,
// z measured from the bed.
#pragma once

#include <cmath>

#include "vec.hpp"

namespace sluice {

struct SolitaryWave {
  double amplitude = 0.0;  // A, m
  double depth = 0.0;      // d, the still-water depth at the inlet, m
  double g = 9.81;         // |gravity|, m/s^2

  double k() const { return std::sqrt(3.0 * amplitude / (4.0 * depth * depth * depth)); }
  double celerity() const { return std::sqrt(g * (depth + amplitude)); }
  // The phase k (x_inlet - C t - x0) = 4 - k C t.
  double phase(double t) const { return 4.0 - k() * celerity() * t; }
  double eta(double t) const {
    const double c = std::cosh(phase(t));
    return amplitude / (c * c);
  }
  // d eta / dt = 2 A k C sech^2 tanh of the phase (d phase / dt = -k C).
  double eta_rate(double t) const { return 2.0 * k() * celerity() * eta(t) * std::tanh(phase(t)); }
  double total_depth(double t) const { return depth + eta(t); }
  // Eq. (33) at height z above the bed: (u_x along the inlet's inward normal, u_z up); zero above
  // the free surface, where the inlet is dry.
  Vec2 velocity(double z, double t) const {
    const double d_t = total_depth(t);
    if (z > d_t) return Vec2::Zero();
    return {celerity() * eta(t) / d_t, z / d_t * eta_rate(t)};
  }
};

}  // namespace sluice
