// The fluid as a scene gives it: regions (closed polygons) filled with particles on a lattice,
// and the lattice's options. The lattice fill (geometry/lattice_fill_2d.hpp) takes these.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vec.hpp"

namespace sluice {

struct FluidRegionSpec {
  std::string name;
  std::vector<Vec2> polygon;  // a closed polygon, either orientation
};

struct LatticeOptions {
  std::optional<Vec2> origin;  // default: the lower-left corner of the fluid regions' bounding box
  double perturbation = 0.0;   // uniform random displacement, as a fraction of dr, per component
  std::uint64_t seed = 1;
};

inline constexpr double kMaxLatticePerturbation = 0.25;

}  // namespace sluice
