// Lattice filling of 2-D fluid regions; see lattice_fill_2d.hpp.
#include "lattice_fill_2d.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "cell_grid.hpp"
#include "format.hpp"
#include "input_error.hpp"
#include "neighbour_list.hpp"

namespace sluice {
namespace {

struct Crossing {
  double x;
  int direction;  // +1 where the boundary goes up, -1 where it goes down
};

// Crossings of the horizontal line at height y with the mesh, sorted by x. Half-open in y so a
// vertex on the line is counted once.
std::vector<Crossing> row_crossings(const BoundaryMesh2D& mesh, double y) {
  std::vector<Crossing> out;
  for (std::size_t s = 0; s < mesh.n_segments(); ++s) {
    const Vec2 p = mesh.segment_start(s), q = mesh.segment_end(s);
    const bool up = p.y() <= y && y < q.y();
    const bool down = q.y() <= y && y < p.y();
    if (!up && !down) continue;
    out.push_back({p.x() + (y - p.y()) * (q.x() - p.x()) / (q.y() - p.y()), up ? 1 : -1});
  }
  std::sort(out.begin(), out.end(), [](const Crossing& a, const Crossing& b) { return a.x < b.x; });
  return out;
}

bool on_polygon_edge(const Vec2& p, const std::vector<Vec2>& poly, double tol) {
  for (std::size_t k = 0; k < poly.size(); ++k) {
    if (distance_to_segment(p, poly[k], poly[(k + 1) % poly.size()]) < tol) return true;
  }
  return false;
}

// Even-odd test; points on the polygon's edges count as inside.
bool in_polygon(const Vec2& p, const std::vector<Vec2>& poly, double tol) {
  bool inside = false;
  for (std::size_t k = 0, j = poly.size() - 1; k < poly.size(); j = k++) {
    const Vec2& a = poly[k];
    const Vec2& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside || on_polygon_edge(p, poly, tol);
}

std::string nearest_boundary(const Vec2& p, const BoundaryMesh2D& mesh) {
  double best = std::numeric_limits<double>::infinity();
  int line = -1;
  for (std::size_t s = 0; s < mesh.n_segments(); ++s) {
    const double d = distance_to_segment(p, mesh.segment_start(s), mesh.segment_end(s));
    if (d < best) best = d, line = mesh.segment_polyline[s];
  }
  return line < 0 ? std::string("?") : mesh.polyline_name[line];
}

}  // namespace

std::vector<Vec2> fill_fluid_2d(std::span<const FluidRegionSpec> regions, const BoundaryMesh2D& mesh,
                                double dr, const LatticeOptions& options, std::string_view source) {
  const std::string file(source);
  if (regions.empty()) throw InputError(file + ": no fluid region given");
  if (!(options.perturbation >= 0.0 && options.perturbation <= kMaxLatticePerturbation)) {
    throw InputError(file + ": lattice.perturbation = " + format_number(options.perturbation) +
                     " must lie in [0, " + format_number(kMaxLatticePerturbation) + "]");
  }
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity());
  Vec2 hi = -lo;
  for (const auto& region : regions) {
    if (region.polygon.size() < 3) {
      throw InputError(file + ": fluid region '" + region.name + "' needs a polygon of >= 3 points");
    }
    for (const auto& p : region.polygon) {
      if (!p.allFinite()) throw InputError(file + ": fluid region '" + region.name + "' has a non-finite point");
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  const Vec2 origin = options.origin.value_or(lo);
  const double tol = 1e-9 * dr;
  const auto seg_start = mesh.segment_starts();
  const auto seg_end = mesh.segment_ends();
  std::vector<Vec2> seg_mid(mesh.n_segments());
  double max_half = 0.0;
  for (std::size_t s = 0; s < mesh.n_segments(); ++s) {
    seg_mid[s] = mesh.segment_midpoint(s);
    max_half = std::max(max_half, 0.5 * mesh.segment_length[s]);
  }
  const CellGrid<2> segment_grid(seg_mid, dr);
  const double min_wall_distance = 0.5 * dr * (1.0 - 1e-9);
  auto wall_distance_ok = [&](const Vec2& p) {
    bool ok = true;
    segment_grid.visit_candidates(p, min_wall_distance + max_half, [&](int s) {
      if (distance_to_segment(p, seg_start[s], seg_end[s]) < min_wall_distance) ok = false;
    });
    return ok;
  };

  std::vector<Vec2> points;
  const long j_lo = static_cast<long>(std::ceil((lo.y() - origin.y()) / dr - 1e-9));
  const long j_hi = static_cast<long>(std::floor((hi.y() - origin.y()) / dr + 1e-9));
  const long i_lo = static_cast<long>(std::ceil((lo.x() - origin.x()) / dr - 1e-9));
  const long i_hi = static_cast<long>(std::floor((hi.x() - origin.x()) / dr + 1e-9));
  for (long j = j_lo; j <= j_hi; ++j) {
    const double y = origin.y() + static_cast<double>(j) * dr;
    const auto crossings = row_crossings(mesh, y);
    int winding_right = 0;  // winding number = sum of directions of crossings right of the point
    for (const auto& c : crossings) winding_right += c.direction;
    std::size_t next = 0;
    for (long i = i_lo; i <= i_hi; ++i) {
      const Vec2 p(origin.x() + static_cast<double>(i) * dr, y);
      while (next < crossings.size() && crossings[next].x <= p.x()) {
        winding_right -= crossings[next++].direction;
      }
      const bool in_region = std::any_of(regions.begin(), regions.end(), [&](const auto& r) {
        return in_polygon(p, r.polygon, tol);
      });
      if (!in_region || !wall_distance_ok(p)) continue;
      if (winding_right < 0) {
        throw InputError(file + ": fluid point " + format_point<2>(p) +
                         " lies on the outer side of the boundary loop through '" +
                         nearest_boundary(p, mesh) +
                         "': that loop is oriented clockwise around the fluid, so its normals "
                         "point out of the fluid (list its points counter-clockwise)");
      }
      if (winding_right > 1) {
        throw InputError(file + ": fluid point " + format_point<2>(p) +
                         " is enclosed by two boundary loops with the same orientation (near '" +
                         nearest_boundary(p, mesh) + "'): an obstacle must be listed clockwise");
      }
      if (winding_right == 1) points.push_back(p);
    }
  }
  if (points.empty()) {
    throw InputError(file + ": the fluid regions hold no lattice point inside the boundaries at dr = " +
                     format_number(dr));
  }
  if (options.perturbation > 0.0) {
    std::mt19937_64 rng(options.seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (auto& p : points) {
      const Vec2 shift(unit(rng), unit(rng));
      p += options.perturbation * dr * shift;
    }
  }
  return points;
}

}  // namespace sluice
