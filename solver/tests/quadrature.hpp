// Reference quadratures for the tests, independent of the closed forms under test:
// Gauss-Legendre rules (core/gauss_legendre.hpp), the area integral of w over a polygonal domain in polar coordinates
// (gamma, eq. 6) and the line integral of w along a segment (|grad gamma_as|, eq. 7).
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "gauss_legendre.hpp"
#include "vec.hpp"
#include "wendland_kernel.hpp"

namespace sluice::test {

using sluice::GaussRule;
using sluice::gauss_legendre;

template <class F>
double integrate(const GaussRule& g, double a, double b, F&& f) {
  double sum = 0.0;
  for (std::size_t i = 0; i < g.x.size(); ++i) sum += g.w[i] * f(0.5 * (a + b) + 0.5 * (b - a) * g.x[i]);
  return 0.5 * (b - a) * sum;
}

// Adaptive bisection until the rule and its two halves agree to tol (absolute).
template <class F>
double integrate_adaptive(const GaussRule& g, double a, double b, F&& f, double tol, int depth = 0) {
  const double whole = integrate(g, a, b, f);
  const double m = 0.5 * (a + b);
  const double left = integrate(g, a, m, f), right = integrate(g, m, b, f);
  if (std::abs(left + right - whole) < tol || depth > 30) return left + right;
  return integrate_adaptive(g, a, m, f, 0.5 * tol, depth + 1) +
         integrate_adaptive(g, m, b, f, 0.5 * tol, depth + 1);
}

using Loop = std::vector<Vec2>;

inline bool inside_loops(const Vec2& p, const std::vector<Loop>& loops) {
  bool inside = false;
  for (const auto& poly : loops) {
    for (std::size_t k = 0, j = poly.size() - 1; k < poly.size(); j = k++) {
      if ((poly[k].y() > p.y()) != (poly[j].y() > p.y()) &&
          p.x() < (poly[j].x() - poly[k].x()) * (p.y() - poly[k].y()) / (poly[j].y() - poly[k].y()) +
                      poly[k].x()) {
        inside = !inside;
      }
    }
  }
  return inside;
}

// gamma_a = integral of w over the domain (even-odd inside of the loops) within the support,
// in polar coordinates about a: exact radial Gauss rule on each inside interval of each ray,
// Gauss-Legendre in angle between the angles where the integrand has kinks.
inline double reference_gamma(const Vec2& a, const std::vector<Loop>& loops, double h) {
  const WendlandC2<2> kernel(h);
  const double R = 2.0 * h;
  std::vector<double> breaks = {0.0, 2.0 * std::numbers::pi};
  auto add_angle = [&](const Vec2& d) {
    double t = std::atan2(d.y(), d.x());
    if (t < 0) t += 2.0 * std::numbers::pi;
    breaks.push_back(t);
  };
  for (const auto& poly : loops) {
    for (std::size_t k = 0; k < poly.size(); ++k) {
      const Vec2 p = poly[k], q = poly[(k + 1) % poly.size()];
      if ((p - a).norm() < R) add_angle(p - a);
      const Vec2 e = q - p;
      // foot of the perpendicular and crossings with the support circle
      const double tf = std::clamp((a - p).dot(e) / e.squaredNorm(), 0.0, 1.0);
      add_angle(p + tf * e - a);
      const double B = e.dot(p - a), C = (p - a).squaredNorm() - R * R, A2 = e.squaredNorm();
      const double disc = B * B - A2 * C;
      if (disc > 0) {
        for (double sgn : {-1.0, 1.0}) {
          const double t = (-B + sgn * std::sqrt(disc)) / A2;
          if (t > 0 && t < 1) add_angle(p + t * e - a);
        }
      }
    }
  }
  std::sort(breaks.begin(), breaks.end());
  const GaussRule angular = gauss_legendre(12), radial = gauss_legendre(6);
  auto ray = [&](double theta) {
    const Vec2 dir(std::cos(theta), std::sin(theta));
    std::vector<double> r = {0.0};
    for (const auto& poly : loops) {
      for (std::size_t k = 0; k < poly.size(); ++k) {
        const Vec2 p = poly[k], e = poly[(k + 1) % poly.size()] - p;
        const double den = cross(dir, e);
        if (std::abs(den) < 1e-300) continue;
        const double t = cross(p - a, e) / den;   // distance along the ray
        const double u = cross(p - a, dir) / den;  // position along the edge
        if (t > 1e-14 * h && t < R && u >= 0 && u < 1) r.push_back(t);
      }
    }
    r.push_back(R);
    std::sort(r.begin(), r.end());
    double sum = 0.0;
    for (std::size_t i = 0; i + 1 < r.size(); ++i) {
      const double mid = 0.5 * (r[i] + r[i + 1]);
      if (r[i + 1] - r[i] < 1e-15 * h || !inside_loops(a + mid * dir, loops)) continue;
      sum += integrate(radial, r[i], r[i + 1], [&](double s) { return kernel.w(s) * s; });
    }
    return sum;
  };
  double total = 0.0;
  for (std::size_t i = 0; i + 1 < breaks.size(); ++i) {
    const double t0 = breaks[i], t1 = breaks[i + 1];
    if (t1 - t0 < 1e-15) continue;
    total += integrate_adaptive(angular, t0, t1, ray, 1e-14);
  }
  return total;
}

// integral of w(|r_a - r'|) along the segment v0 -> v1: the magnitude of grad gamma_as.
inline double reference_line_integral(const Vec2& a, const Vec2& v0, const Vec2& v1, double h) {
  const WendlandC2<2> kernel(h);
  const Vec2 e = v1 - v0;
  const double L = e.norm();
  const double t_foot = std::clamp((a - v0).dot(e) / (L * L), 0.0, 1.0);
  std::vector<double> breaks = {0.0, t_foot, 1.0};
  const double B = e.dot(v0 - a), C = (v0 - a).squaredNorm() - 4.0 * h * h, disc = B * B - L * L * C;
  if (disc > 0) {
    for (double sgn : {-1.0, 1.0}) {
      const double t = (-B + sgn * std::sqrt(disc)) / (L * L);
      if (t > 0 && t < 1) breaks.push_back(t);
    }
  }
  std::sort(breaks.begin(), breaks.end());
  const GaussRule g = gauss_legendre(30);
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < breaks.size(); ++i) {
    const int n_sub = 16;
    for (int k = 0; k < n_sub; ++k) {
      const double s0 = breaks[i] + (breaks[i + 1] - breaks[i]) * k / n_sub;
      const double s1 = breaks[i] + (breaks[i + 1] - breaks[i]) * (k + 1) / n_sub;
      sum += integrate(g, s0, s1, [&](double t) { return kernel.w((v0 + t * e - a).norm()); });
    }
  }
  return sum * L;
}

}  // namespace sluice::test
