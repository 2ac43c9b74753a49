// Smooth fields with known derivatives, for operator consistency checks (method of manufactured
// solutions): value, gradient, Hessian and Laplacian in closed form.
#pragma once

#include <array>
#include <string>

#include "vec.hpp"

namespace sluice {

struct ManufacturedField2D {
  enum class Kind { linear, quadratic, sin_cos };
  Kind kind = Kind::sin_cos;
  Vec2 gradient_coefficients = Vec2::Zero();  // linear: phi = g . x + c0
  // quadratic: phi = cxx x^2 + cxy x y + cyy y^2 + cx x + cy y + c0
  std::array<double, 6> quadratic_coefficients{};
  Vec2 wavenumber = Vec2::Ones();  // sin_cos: phi = sin(kx x + px) cos(ky y + py)
  Vec2 phase = Vec2::Zero();
  double constant = 0.0;

  double value(const Vec2& x) const;
  Vec2 gradient(const Vec2& x) const;
  Mat<2> hessian(const Vec2& x) const;
  double laplacian(const Vec2& x) const { return hessian(x).trace(); }
};

// "linear", "quadratic" or "sin_cos"; throws std::invalid_argument for another name.
ManufacturedField2D::Kind manufactured_field_kind(const std::string& name);

}  // namespace sluice
