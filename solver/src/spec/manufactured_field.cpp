// Closed-form manufactured fields; see manufactured_field.hpp.
#include "manufactured_field.hpp"

#include <cmath>
#include <stdexcept>

namespace sluice {

ManufacturedField2D::Kind manufactured_field_kind(const std::string& name) {
  if (name == "linear") return ManufacturedField2D::Kind::linear;
  if (name == "quadratic") return ManufacturedField2D::Kind::quadratic;
  if (name == "sin_cos") return ManufacturedField2D::Kind::sin_cos;
  throw std::invalid_argument("unknown manufactured field '" + name +
                              "' (known: linear, quadratic, sin_cos)");
}

double ManufacturedField2D::value(const Vec2& x) const {
  const auto& c = quadratic_coefficients;
  switch (kind) {
    case Kind::linear:
      return gradient_coefficients.dot(x) + constant;
    case Kind::quadratic:
      return c[0] * x.x() * x.x() + c[1] * x.x() * x.y() + c[2] * x.y() * x.y() + c[3] * x.x() +
             c[4] * x.y() + c[5];
    case Kind::sin_cos:
      return std::sin(wavenumber.x() * x.x() + phase.x()) * std::cos(wavenumber.y() * x.y() + phase.y());
  }
  return 0.0;
}

Vec2 ManufacturedField2D::gradient(const Vec2& x) const {
  const auto& c = quadratic_coefficients;
  switch (kind) {
    case Kind::linear:
      return gradient_coefficients;
    case Kind::quadratic:
      return {2.0 * c[0] * x.x() + c[1] * x.y() + c[3], c[1] * x.x() + 2.0 * c[2] * x.y() + c[4]};
    case Kind::sin_cos: {
      const double ax = wavenumber.x() * x.x() + phase.x(), ay = wavenumber.y() * x.y() + phase.y();
      return {wavenumber.x() * std::cos(ax) * std::cos(ay), -wavenumber.y() * std::sin(ax) * std::sin(ay)};
    }
  }
  return Vec2::Zero();
}

Mat<2> ManufacturedField2D::hessian(const Vec2& x) const {
  const auto& c = quadratic_coefficients;
  Mat<2> H = Mat<2>::Zero();
  switch (kind) {
    case Kind::linear:
      break;
    case Kind::quadratic:
      H << 2.0 * c[0], c[1], c[1], 2.0 * c[2];
      break;
    case Kind::sin_cos: {
      const double ax = wavenumber.x() * x.x() + phase.x(), ay = wavenumber.y() * x.y() + phase.y();
      const double kx = wavenumber.x(), ky = wavenumber.y();
      const double sxcy = std::sin(ax) * std::cos(ay);
      const double cxsy = std::cos(ax) * std::sin(ay);
      H << -kx * kx * sxcy, -kx * ky * cxsy, -kx * ky * cxsy, -ky * ky * sxcy;
      break;
    }
  }
  return H;
}

}  // namespace sluice
