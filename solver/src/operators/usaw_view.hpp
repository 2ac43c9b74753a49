// What the USAW operators read: particle positions, volumes and gamma, the particle-particle and
// particle-segment neighbour lists, and grad gamma_as stored per particle-segment pair.
#pragma once

#include <span>

#include "neighbour_list.hpp"
#include "periodicity.hpp"
#include "vec.hpp"
#include "wendland_kernel.hpp"

namespace sluice {

template <int Dim>
struct UsawView {
  std::span<const Vec<Dim>> position;
  std::span<const double> volume;
  std::span<const double> gamma;
  const NeighbourList& particle_pairs;
  const NeighbourList& segment_pairs;
  std::span<const Vec<Dim>> grad_gamma;  // aligned with segment_pairs.index
  const WendlandC2<Dim>& kernel;
  const Periodicity<Dim>& periodicity;

  // r_ab = r_a - r_b, the minimum image in periodic directions.
  Vec<Dim> r_ab(std::size_t a, std::size_t b) const { return periodicity.min_image(position[a] - position[b]); }
};

}  // namespace sluice
