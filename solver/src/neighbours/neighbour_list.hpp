// Neighbour lists in compressed rows: for each particle a, the indices of the particles (or
// boundary segments) within the kernel support. Built in two OpenMP passes (count, then fill),
// so the result does not depend on the number of threads.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "cell_grid.hpp"
#include "periodicity.hpp"
#include "vec.hpp"

namespace sluice {

struct NeighbourList {
  std::vector<std::size_t> offset;  // n + 1 entries
  std::vector<int> index;

  std::size_t n_rows() const { return offset.empty() ? 0 : offset.size() - 1; }
  std::span<const int> of(std::size_t a) const {
    return {index.data() + offset[a], offset[a + 1] - offset[a]};
  }
};

// Builds rows for n_rows queries; accept(a, candidate_callback) enumerates the accepted neighbour
// indices of row a by calling the callback once per neighbour.
template <class Enumerate>
NeighbourList build_neighbour_list(std::size_t n_rows, Enumerate&& enumerate) {
  NeighbourList list;
  list.offset.assign(n_rows + 1, 0);
  const auto n = static_cast<std::ptrdiff_t>(n_rows);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t a = 0; a < n; ++a) {
    std::size_t count = 0;
    enumerate(static_cast<std::size_t>(a), [&count](int) { ++count; });
    list.offset[static_cast<std::size_t>(a) + 1] = count;
  }
  for (std::size_t a = 0; a < n_rows; ++a) list.offset[a + 1] += list.offset[a];
  list.index.resize(list.offset[n_rows]);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t a = 0; a < n; ++a) {
    std::size_t k = list.offset[static_cast<std::size_t>(a)];
    enumerate(static_cast<std::size_t>(a), [&](int b) { list.index[k++] = b; });
  }
  return list;
}

// All b != a with |r_a - r_b| < radius (minimum image in periodic directions).
template <int Dim>
NeighbourList find_particle_neighbours(std::span<const Vec<Dim>> x, double radius,
                                       const Periodicity<Dim>& periodicity = {}) {
  const CellGrid<Dim> grid(x, radius, periodicity);
  const double r2 = radius * radius;
  return build_neighbour_list(x.size(), [&](std::size_t a, auto&& emit) {
    grid.visit_candidates(x[a], radius, [&](int b) {
      if (static_cast<std::size_t>(b) != a && periodicity.min_image(x[a] - x[b]).squaredNorm() < r2) emit(b);
    });
  });
}

// Distance from p to the segment [p0, p1].
inline double distance_to_segment(const Vec2& p, const Vec2& p0, const Vec2& p1) {
  const Vec2 e = p1 - p0;
  const double len2 = e.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - p0).dot(e) / len2, 0.0, 1.0) : 0.0;
  return (p - (p0 + t * e)).norm();
}

// All segments s = [p0[s], p1[s]] whose distance to x[a] is below radius; in a periodic domain
// the particle is taken at its image nearest the segment's start.
inline NeighbourList find_segment_neighbours(std::span<const Vec2> x, std::span<const Vec2> p0,
                                             std::span<const Vec2> p1, double radius,
                                             const Periodicity<2>& periodicity = {}) {
  std::vector<Vec2> mid(p0.size());
  double max_half_length = 0.0;
  for (std::size_t s = 0; s < p0.size(); ++s) {
    mid[s] = 0.5 * (p0[s] + p1[s]);
    max_half_length = std::max(max_half_length, 0.5 * (p1[s] - p0[s]).norm());
  }
  std::vector<Vec2> mid_wrapped(mid.size());
  for (std::size_t s = 0; s < mid.size(); ++s) mid_wrapped[s] = periodicity.wrap(mid[s]);
  const CellGrid<2> grid(mid_wrapped, radius, periodicity);
  return build_neighbour_list(x.size(), [&](std::size_t a, auto&& emit) {
    grid.visit_candidates(x[a], radius + max_half_length, [&](int s) {
      const Vec2 image = p0[s] + periodicity.min_image(x[a] - p0[s]);
      if (distance_to_segment(image, p0[s], p1[s]) < radius) emit(s);
    });
  });
}

}  // namespace sluice
