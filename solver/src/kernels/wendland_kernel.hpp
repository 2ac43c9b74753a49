// Wendland C2 kernel with support 2h (Wendland 1995; seed paper section 3):
//   w(q) = alpha_D (1 - q/2)^4 (2q + 1),  q = r/h,
//   alpha_2 = 7 / (4 pi h^2),  alpha_3 = 21 / (16 pi h^3).
// Its derivative is w'(r) = -5 alpha_D (r / h^2) (1 - q/2)^3, so grad w needs no division by r.
#pragma once

#include <cmath>
#include <numbers>

#include "vec.hpp"

namespace sluice {

template <int Dim>
class WendlandC2 {
  static_assert(Dim == 2 || Dim == 3, "Wendland C2 is defined here for 2-D and 3-D");

 public:
  explicit WendlandC2(double h) : h_(h), inv_h_(1.0 / h), alpha_(normalisation(h)) {}

  double h() const { return h_; }
  double support() const { return 2.0 * h_; }
  double alpha() const { return alpha_; }

  double w(double r) const {
    const double q = r * inv_h_;
    if (q >= 2.0) return 0.0;
    const double c = 1.0 - 0.5 * q;
    const double c2 = c * c;
    return alpha_ * c2 * c2 * (2.0 * q + 1.0);
  }

  // w'(r) / r: the radial factor of grad w and of the Laplacian pair term r_ab . grad w_ab / r_ab^2.
  double dw_over_r(double r) const {
    const double q = r * inv_h_;
    if (q >= 2.0) return 0.0;
    const double c = 1.0 - 0.5 * q;
    return -5.0 * alpha_ * inv_h_ * inv_h_ * c * c * c;
  }

  // grad_a w(r_a - r_b), with r_ab = r_a - r_b.
  Vec<Dim> grad_w(const Vec<Dim>& r_ab) const { return dw_over_r(r_ab.norm()) * r_ab; }

 private:
  static double normalisation(double h) {
    if constexpr (Dim == 2) {
      return 7.0 / (4.0 * std::numbers::pi * h * h);
    } else {
      return 21.0 / (16.0 * std::numbers::pi * h * h * h);
    }
  }

  double h_;
  double inv_h_;
  double alpha_;
};

}  // namespace sluice
