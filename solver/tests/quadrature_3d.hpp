// Reference quadratures for the 3-D gamma tests, independent of the closed forms and edge
// integrals under test: the integral of w over a triangle by a collapsed (Duffy) Gauss product
// rule on n_sub^2 sub-triangles (|grad gamma_as|, eq. 7), and the integral of w over a convex
// polyhedron (given by its planes) within the support, in spherical coordinates about the point
// (gamma_a, eq. 6), by nested adaptive Gauss-Legendre rules (slow: seconds a point), and gamma_a
// of any closed surface as the flux of the regular field G = (x - a) Psi(r) / r^3 through it
// (div G = w, no source at a since Psi(r) ~ w(0) r^3 / 3), by the same triangle rule.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "quadrature.hpp"
#include "vec.hpp"
#include "wendland_kernel.hpp"

namespace sluice::test {

// Psi(r) = integral_0^min(r, 2h) w s^2 ds; Psi(2h) = 1 / (4 pi).
inline double kernel_moment(double r, double h) {
  const double alpha = 21.0 / (16.0 * std::numbers::pi);
  const double q = std::min(r / h, 2.0), q3 = q * q * q;
  return alpha * q3 *
         (1.0 / 3.0 - q * q / 2.0 + 5.0 / 12.0 * q3 - 15.0 / 112.0 * q3 * q + q3 * q * q / 64.0);
}

// integral over the triangle (A, B, C) of f(x): a collapsed (Duffy) n_gauss^2 Gauss product rule on
// each of n_sub^2 sub-triangles.
template <class F>
double triangle_rule(const Vec3& A, const Vec3& B, const Vec3& C, int n_sub, int n_gauss, F&& f) {
  const GaussRule g = gauss_legendre(n_gauss);
  const Vec3 eu = (B - A) / n_sub, ev = (C - A) / n_sub;
  auto sub = [&](const Vec3& p, const Vec3& q, const Vec3& r) {
    double s = 0.0;
    for (int i = 0; i < n_gauss; ++i) {
      const double u = 0.5 * (1.0 + g.x[i]);
      for (int j = 0; j < n_gauss; ++j) {
        const double v = 0.5 * (1.0 + g.x[j]);
        s += 0.25 * g.w[i] * g.w[j] * u * f(Vec3(p + u * (q - p) + u * v * (r - q)));
      }
    }
    return s * (q - p).cross(r - p).norm();
  };
  double sum = 0.0;
  for (int i = 0; i < n_sub; ++i) {
    for (int j = 0; i + j < n_sub; ++j) {
      const Vec3 p = A + i * eu + j * ev;
      sum += sub(p, p + eu, p + ev);
      if (i + j + 1 < n_sub) sum += sub(p + eu, p + eu + ev, p + ev);
    }
  }
  return sum;
}

// integral over the triangle (A, B, C) of w(|a - x|).
inline double reference_triangle_integral(const Vec3& a, const Vec3& A, const Vec3& B,
                                          const Vec3& C, double h, int n_sub = 24,
                                          int n_gauss = 8) {
  const WendlandC2<3> kernel(h);
  return triangle_rule(A, B, C, n_sub, n_gauss,
                       [&](const Vec3& x) { return kernel.w((a - x).norm()); });
}

// gamma_a = sum over the triangles (counter-clockwise seen from the fluid) of the flux
// integral of z Psi(r) / r^3, with z = (a - x) . n_s: fine sub-triangles within 2h of a, one
// Gauss rule on the smooth 1 / (4 pi r^3) of the others.
template <class Mesh>
double reference_surface_gamma(const Vec3& a, const Mesh& mesh, double h, int n_sub = 24) {
  double sum = 0.0;
  for (std::size_t t = 0; t < mesh.n_triangles(); ++t) {
    const auto c = mesh.corners(t);
    const Vec3 n = (c[1] - c[0]).cross(c[2] - c[0]).normalized();
    const double z = (a - c[0]).dot(n);
    double nearest = std::numeric_limits<double>::infinity();
    for (const Vec3& v : c) nearest = std::min(nearest, (v - a).norm());
    const double size =
        std::max({(c[1] - c[0]).norm(), (c[2] - c[1]).norm(), (c[0] - c[2]).norm()});
    const bool near = nearest < 2.0 * h + size;
    sum += z * triangle_rule(c[0], c[1], c[2], near ? n_sub : 2, 8, [&](const Vec3& x) {
             const double r = (x - a).norm();
             return kernel_moment(r, h) / (r * r * r);
           });
  }
  return sum;
}

struct Plane {
  Vec3 point;
  Vec3 normal;  // unit, into the polyhedron
};

// gamma_a = integral of w over the convex polyhedron (intersection of the planes' inner sides)
// about a point a inside it: the integral over directions of Psi(min(exit distance, 2h)),
// Psi(r) = integral_0^r w s^2 ds in closed form.
inline double reference_convex_gamma(const Vec3& a, const std::vector<Plane>& planes, double h,
                                     double tol = 1e-11) {
  auto psi = [&](double r) { return kernel_moment(r, h); };
  const GaussRule g = gauss_legendre(8);
  auto over_phi = [&](double mu) {
    const double sin_t = std::sqrt(std::max(0.0, 1.0 - mu * mu));
    auto ray = [&](double phi) {
      const Vec3 dir(sin_t * std::cos(phi), sin_t * std::sin(phi), mu);
      double t = 2.0 * h;
      for (const Plane& p : planes) {
        const double along = p.normal.dot(dir);
        if (along < 0.0) t = std::min(t, p.normal.dot(a - p.point) / -along);
      }
      return psi(t);
    };
    return integrate_adaptive(g, 0.0, 2.0 * std::numbers::pi, ray, tol);
  };
  return integrate_adaptive(g, -1.0, 1.0, over_phi, tol);
}

}  // namespace sluice::test
