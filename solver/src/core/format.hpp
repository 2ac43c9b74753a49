// Small text helpers for messages: points and numbers printed the same way everywhere.
#pragma once

#include <sstream>
#include <string>

#include "vec.hpp"

namespace sluice {

inline std::string format_number(double x) {
  std::ostringstream out;
  out.precision(10);
  out << x;
  return out.str();
}

template <int Dim>
std::string format_point(const Vec<Dim>& p) {
  std::string s = "(";
  for (int d = 0; d < Dim; ++d) s += (d ? ", " : "") + format_number(p[d]);
  return s + ")";
}

}  // namespace sluice
