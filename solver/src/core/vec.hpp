// Fixed-size vectors and matrices; the space dimension is a template parameter everywhere.
#pragma once

#include <Eigen/Dense>

namespace sluice {

template <int Dim>
using Vec = Eigen::Matrix<double, Dim, 1>;

template <int Dim>
using Mat = Eigen::Matrix<double, Dim, Dim>;

using Vec2 = Vec<2>;
using Vec3 = Vec<3>;

// 2-D cross product (z component), used for orientation and intersection tests.
inline double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace sluice
