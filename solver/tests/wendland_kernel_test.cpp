// Wendland C2 kernel: normalisation, moments, gradient and compact support, by quadrature.
#include "wendland_kernel.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "quadrature.hpp"

namespace sluice {
namespace {

constexpr double kPi = std::numbers::pi;

// integral over the plane of f(r) w(r), in polar coordinates (exact: w is a polynomial in r).
template <class F>
double radial_moment_2d(const WendlandC2<2>& k, F&& f) {
  return 2.0 * kPi * test::integrate(test::gauss_legendre(12), 0.0, k.support(),
                                     [&](double r) { return f(r) * k.w(r) * r; });
}

TEST(WendlandKernel, NormalisedIn2D) {
  for (double h : {0.1, 1.0, 3.7}) {
    EXPECT_NEAR(radial_moment_2d(WendlandC2<2>(h), [](double) { return 1.0; }), 1.0, 1e-13);
  }
}

TEST(WendlandKernel, NormalisedIn3D) {
  for (double h : {0.1, 1.0, 3.7}) {
    const WendlandC2<3> k(h);
    const double m0 = 4.0 * kPi * test::integrate(test::gauss_legendre(12), 0.0, k.support(),
                                                  [&](double r) { return k.w(r) * r * r; });
    EXPECT_NEAR(m0, 1.0, 1e-13);
  }
}

// Second moment: int x^2 w dA = (1/2) int r^2 w dA = 5 h^2 / 18, from
// int_0^2 q^3 (1 - q/2)^4 (2q + 1) dq = 10 / 63 (exact rational integration).
TEST(WendlandKernel, SecondMomentIn2D) {
  const double h = 0.7;
  const double m2 = 0.5 * radial_moment_2d(WendlandC2<2>(h), [](double r) { return r * r; });
  EXPECT_NEAR(m2, 5.0 * h * h / 18.0, 1e-14);
}

// Zero first moment and int x_i d_j w dA = -delta_ij, on a polar grid (trapezoid in angle is
// exact for these trigonometric polynomials).
TEST(WendlandKernel, FirstMomentsIn2D) {
  const WendlandC2<2> k(0.3);
  const auto radial = test::gauss_legendre(12);
  const int n_theta = 16;
  Vec2 first = Vec2::Zero();
  Mat<2> x_grad = Mat<2>::Zero();
  for (int i = 0; i < n_theta; ++i) {
    const double t = 2.0 * kPi * (i + 0.3) / n_theta;
    const Vec2 dir(std::cos(t), std::sin(t));
    for (int c = 0; c < 2; ++c) {
      first[c] += test::integrate(radial, 0.0, k.support(), [&](double r) { return r * dir[c] * k.w(r) * r; });
      for (int d = 0; d < 2; ++d) {
        x_grad(c, d) += test::integrate(radial, 0.0, k.support(), [&](double r) {
          return r * dir[c] * k.grad_w(r * dir)[d] * r;
        });
      }
    }
  }
  first *= 2.0 * kPi / n_theta;
  x_grad *= 2.0 * kPi / n_theta;
  EXPECT_NEAR(first.norm(), 0.0, 1e-14);
  EXPECT_NEAR((x_grad + Mat<2>::Identity()).norm(), 0.0, 1e-13);
}

TEST(WendlandKernel, GradientMatchesFiniteDifference) {
  const WendlandC2<3> k(0.5);
  const Vec3 r(0.3, -0.2, 0.45);
  const double eps = 1e-6;
  for (int d = 0; d < 3; ++d) {
    Vec3 dp = r, dm = r;
    dp[d] += eps;
    dm[d] -= eps;
    const double fd = (k.w(dp.norm()) - k.w(dm.norm())) / (2.0 * eps);
    EXPECT_NEAR(k.grad_w(r)[d], fd, 1e-7);
  }
}

TEST(WendlandKernel, CompactSupport) {
  const WendlandC2<2> k(0.25);
  EXPECT_GT(k.w(0.4999), 0.0);
  EXPECT_EQ(k.w(0.5), 0.0);
  EXPECT_EQ(k.w(0.7), 0.0);
  EXPECT_EQ(k.grad_w(Vec2(0.6, 0.0)).norm(), 0.0);
  EXPECT_NEAR(k.w(0.0), 7.0 / (4.0 * kPi * 0.25 * 0.25), 1e-12);
}

}  // namespace
}  // namespace sluice
