// Periodic directions of the domain: positions wrap into [lo, lo + length) and displacements take
// the minimum image, so a particle near one end sees its neighbours across the other.
#pragma once

#include <array>
#include <cmath>

#include "vec.hpp"

namespace sluice {

template <int Dim>
struct Periodicity {
  std::array<bool, Dim> periodic{};
  Vec<Dim> lo = Vec<Dim>::Zero();
  Vec<Dim> length = Vec<Dim>::Zero();

  bool any() const {
    for (bool p : periodic) {
      if (p) return true;
    }
    return false;
  }

  Vec<Dim> min_image(Vec<Dim> d) const {
    for (int k = 0; k < Dim; ++k) {
      if (periodic[k]) d[k] -= length[k] * std::round(d[k] / length[k]);
    }
    return d;
  }

  Vec<Dim> wrap(Vec<Dim> x) const {
    for (int k = 0; k < Dim; ++k) {
      if (periodic[k]) x[k] = lo[k] + (x[k] - lo[k]) - length[k] * std::floor((x[k] - lo[k]) / length[k]);
    }
    return x;
  }
};

}  // namespace sluice
