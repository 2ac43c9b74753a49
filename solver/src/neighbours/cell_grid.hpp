// Uniform grid of cells over a point set, with the points sorted by cell (a counting sort).
// Neighbour loops walk cells in memory order, which is what makes them fast (sorted data is
// 5-7x faster to sweep than unsorted on this machine). In a periodic direction the grid spans
// exactly one period (cells at least the search radius wide) and candidate cells wrap around.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "periodicity.hpp"
#include "vec.hpp"

namespace sluice {

template <int Dim>
class CellGrid {
 public:
  static constexpr double kMaxCells = 1e9;

  CellGrid(std::span<const Vec<Dim>> points, double cell_size, const Periodicity<Dim>& periodicity = {})
      : cell_size_(Vec<Dim>::Constant(cell_size)), periodicity_(periodicity) {
    if (!(cell_size > 0.0)) throw std::invalid_argument("CellGrid: cell size must be positive");
    Vec<Dim> lo = Vec<Dim>::Constant(0.0);
    Vec<Dim> hi = Vec<Dim>::Constant(0.0);
    if (!points.empty()) {
      lo = points[0];
      hi = points[0];
      for (const auto& p : points) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
    }
    origin_ = lo;
    // A particle flung far from the others (or to inf) would ask for more cells than memory
    // holds, or overflow the int extents: refused before anything is allocated.
    double n_cells_wanted = 1.0;
    for (int d = 0; d < Dim; ++d) {
      n_cells_wanted *= periodicity.periodic[d] ? periodicity.length[d] / cell_size
                                                : (hi[d] - lo[d]) / cell_size + 1.0;
    }
    if (!(n_cells_wanted <= kMaxCells)) {
      std::ostringstream n;
      n.precision(3);
      n << n_cells_wanted;
      throw std::length_error("CellGrid: the points span " + n.str() +
                              " cells (at most 1e9): a particle has gone far from the others");
    }
    std::int64_t n_cells = 1;
    for (int d = 0; d < Dim; ++d) {
      if (periodicity.periodic[d]) {
        // Whole cells per period, at least 3 so that -1, 0, +1 never alias.
        n_per_dim_[d] = std::max(3, static_cast<int>(std::floor(periodicity.length[d] / cell_size)));
        cell_size_[d] = periodicity.length[d] / n_per_dim_[d];
        origin_[d] = periodicity.lo[d];
      } else {
        n_per_dim_[d] = static_cast<int>(std::floor((hi[d] - lo[d]) / cell_size)) + 1;
      }
      n_cells *= n_per_dim_[d];
    }
    cell_start_.assign(static_cast<std::size_t>(n_cells) + 1, 0);
    std::vector<std::int64_t> cell_of_point(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      cell_of_point[i] = linear_index(cell_coords(points[i]));
      ++cell_start_[static_cast<std::size_t>(cell_of_point[i]) + 1];
    }
    for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
    sorted_.resize(points.size());
    std::vector<std::int64_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < points.size(); ++i) {
      sorted_[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of_point[i])]++)] =
          static_cast<int>(i);
    }
  }

  // Point indices in cell order: applying this permutation to particle data sorts it by cell.
  std::span<const int> sorted() const { return sorted_; }

  // Calls f(j) for every point j in the cells that overlap the box [x - radius, x + radius].
  template <class F>
  void visit_candidates(const Vec<Dim>& x, double radius, F&& f) const {
    if (periodicity_.any()) return visit_periodic(x, radius, f);
    std::array<int, Dim> lo{}, hi{};
    for (int d = 0; d < Dim; ++d) {
      lo[d] = clamp_coord(d, static_cast<std::int64_t>(std::floor((x[d] - radius - origin_[d]) / cell_size_[d])));
      hi[d] = clamp_coord(d, static_cast<std::int64_t>(std::floor((x[d] + radius - origin_[d]) / cell_size_[d])));
    }
    if constexpr (Dim == 2) {
      for (int j = lo[1]; j <= hi[1]; ++j) {
        // Cells of one row are contiguous: visit the whole run in one go.
        const auto first = linear_index({lo[0], j});
        const auto last = linear_index({hi[0], j});
        for (auto k = cell_start_[first]; k < cell_start_[last + 1]; ++k) f(sorted_[k]);
      }
    } else {
      for (int l = lo[2]; l <= hi[2]; ++l) {
        for (int j = lo[1]; j <= hi[1]; ++j) {
          const auto first = linear_index({lo[0], j, l});
          const auto last = linear_index({hi[0], j, l});
          for (auto k = cell_start_[first]; k < cell_start_[last + 1]; ++k) f(sorted_[k]);
        }
      }
    }
  }

 private:
  // Cell by cell, wrapping periodic coordinates; each cell is visited once even when the search
  // box is wider than the period.
  template <class F>
  void visit_periodic(const Vec<Dim>& x, double radius, F& f) const {
    std::array<std::vector<int>, Dim> coords;
    for (int d = 0; d < Dim; ++d) {
      auto lo = static_cast<std::int64_t>(std::floor((x[d] - radius - origin_[d]) / cell_size_[d]));
      auto hi = static_cast<std::int64_t>(std::floor((x[d] + radius - origin_[d]) / cell_size_[d]));
      if (periodicity_.periodic[d]) {
        hi = std::min(hi, lo + n_per_dim_[d] - 1);
        for (auto c = lo; c <= hi; ++c) coords[d].push_back(static_cast<int>(((c % n_per_dim_[d]) + n_per_dim_[d]) % n_per_dim_[d]));
      } else {
        for (auto c = clamp_coord(d, lo); c <= clamp_coord(d, hi); ++c) coords[d].push_back(c);
      }
    }
    auto visit_cell = [&](const std::array<int, Dim>& c) {
      const auto cell = linear_index(c);
      for (auto k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) f(sorted_[k]);
    };
    if constexpr (Dim == 2) {
      for (int j : coords[1]) for (int i : coords[0]) visit_cell({i, j});
    } else {
      for (int l : coords[2]) for (int j : coords[1]) for (int i : coords[0]) visit_cell({i, j, l});
    }
  }

  int clamp_coord(int d, std::int64_t c) const {
    return static_cast<int>(std::clamp<std::int64_t>(c, 0, n_per_dim_[d] - 1));
  }

  std::array<int, Dim> cell_coords(const Vec<Dim>& p) const {
    std::array<int, Dim> c{};
    for (int d = 0; d < Dim; ++d) {
      auto k = static_cast<std::int64_t>(std::floor((p[d] - origin_[d]) / cell_size_[d]));
      if (periodicity_.periodic[d]) k = ((k % n_per_dim_[d]) + n_per_dim_[d]) % n_per_dim_[d];
      c[d] = clamp_coord(d, k);
    }
    return c;
  }

  std::size_t linear_index(const std::array<int, Dim>& c) const {
    std::size_t index = 0;
    for (int d = Dim - 1; d >= 0; --d) index = index * static_cast<std::size_t>(n_per_dim_[d]) + c[d];
    return index;
  }

  Vec<Dim> cell_size_;
  Periodicity<Dim> periodicity_;
  Vec<Dim> origin_;
  std::array<int, Dim> n_per_dim_{};
  std::vector<std::int64_t> cell_start_;
  std::vector<int> sorted_;
};

}  // namespace sluice
