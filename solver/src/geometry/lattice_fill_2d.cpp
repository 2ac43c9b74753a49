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
  double y;
  int direction;  // +1 where the boundary runs towards -x, -1 where it runs towards +x
};

// Crossings of the vertical line at abscissa x with the mesh, sorted by y; a counter-clockwise
// loop runs towards -x above its interior. Half-open in x so a vertex on the line counts once.
std::vector<Crossing> column_crossings(const BoundaryMesh2D& mesh, double x) {
  std::vector<Crossing> out;
  for (std::size_t s = 0; s < mesh.n_segments(); ++s) {
    // Boundaries of a periodic domain lie within one period (checked by the scene reader).
    const Vec2 p = mesh.segment_start(s), q = mesh.segment_end(s);
    const bool left = q.x() <= x && x < p.x();
    const bool right = p.x() <= x && x < q.x();
    if (!left && !right) continue;
    out.push_back({p.y() + (x - p.x()) * (q.y() - p.y()) / (q.x() - p.x()), left ? 1 : -1});
  }
  std::sort(out.begin(), out.end(), [](const Crossing& a, const Crossing& b) { return a.y < b.y; });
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

bool in_fluid_domain_2d(const BoundaryMesh2D& mesh, const Vec2& p, double on_wall,
                        const Periodicity<2>& periodicity) {
  const Vec2 x = periodicity.wrap(p);
  for (std::size_t s = 0; s < mesh.n_segments(); ++s) {
    const Vec2 image = mesh.segment_start(s) + periodicity.min_image(x - mesh.segment_start(s));
    if (distance_to_segment(image, mesh.segment_start(s), mesh.segment_end(s)) <= on_wall) return true;
  }
  int winding_above = 0;
  for (const auto& c : column_crossings(mesh, x.x())) {
    if (c.y > x.y()) winding_above += c.direction;
  }
  return winding_above == 1;
}

std::vector<Vec2> fill_fluid_2d(std::span<const FluidRegionSpec> regions, const BoundaryMesh2D& mesh,
                                double dr, const LatticeOptions& options, std::string_view source,
                                const Periodicity<2>& periodicity, std::vector<std::string>* warnings) {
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
  Vec2 origin = options.origin.value_or(lo);
  if (periodicity.periodic[0]) {
    const double n = periodicity.length.x() / dr;
    if (std::abs(n - std::round(n)) > 1e-6) {
      throw InputError(file + ": the periodic length " + format_number(periodicity.length.x()) +
                       " is not a whole number of dr = " + format_number(dr));
    }
    // One period of lattice columns, none on the far end (it is the near end's image).
    origin.x() = periodicity.lo.x() + (options.origin ? std::fmod(options.origin->x() - periodicity.lo.x(), dr) : 0.0);
    lo.x() = periodicity.lo.x();
    hi.x() = periodicity.lo.x() + periodicity.length.x() - 0.5 * dr;
  }
  const double tol = 1e-9 * dr;
  const auto seg_start = mesh.segment_starts();
  const auto seg_end = mesh.segment_ends();
  std::vector<Vec2> seg_mid(mesh.n_segments());
  double max_half = 0.0;
  for (std::size_t s = 0; s < mesh.n_segments(); ++s) {
    seg_mid[s] = periodicity.wrap(mesh.segment_midpoint(s));
    max_half = std::max(max_half, 0.5 * mesh.segment_length[s]);
  }
  const CellGrid<2> segment_grid(seg_mid, dr, periodicity);
  const double min_wall_distance = 0.5 * dr * (1.0 - 1e-9);
  auto wall_distance_ok = [&](const Vec2& p) {
    bool ok = true;
    segment_grid.visit_candidates(p, min_wall_distance + max_half, [&](int s) {
      const Vec2 image = seg_start[s] + periodicity.min_image(p - seg_start[s]);
      if (distance_to_segment(image, seg_start[s], seg_end[s]) < min_wall_distance) ok = false;
    });
    return ok;
  };
  // Per region: its lattice points kept, and those dropped because they lie outside the walls
  // (not those within dr/2 of a wall, which the vertex particles' volume stands for).
  std::vector<std::size_t> n_kept(regions.size(), 0), n_outside(regions.size(), 0);
  std::vector<char> in_region(regions.size());
  auto in_some_region = [&](Vec2 p) {
    bool any = false;
    for (std::size_t r = 0; r < regions.size(); ++r) {
      in_region[r] = in_polygon(p, regions[r].polygon, tol);
      any = any || in_region[r];
    }
    return any;
  };

  std::vector<Vec2> points;
  const long i_lo = static_cast<long>(std::ceil((lo.x() - origin.x()) / dr - 1e-9));
  const long i_hi = static_cast<long>(std::floor((hi.x() - origin.x()) / dr + 1e-9));
  const long j_lo = static_cast<long>(std::ceil((lo.y() - origin.y()) / dr - 1e-9));
  const long j_hi = static_cast<long>(std::floor((hi.y() - origin.y()) / dr + 1e-9));
  for (long i = i_lo; i <= i_hi; ++i) {
    const double x = origin.x() + static_cast<double>(i) * dr;
    const auto crossings = column_crossings(mesh, x);
    int winding_above = 0;  // winding number = sum of directions of the crossings above the point
    for (const auto& c : crossings) winding_above += c.direction;
    std::size_t next = 0;
    for (long j = j_lo; j <= j_hi; ++j) {
      const Vec2 p(x, origin.y() + static_cast<double>(j) * dr);
      while (next < crossings.size() && crossings[next].y <= p.y()) {
        winding_above -= crossings[next++].direction;
      }
      if (!in_some_region(p) || !wall_distance_ok(p)) continue;
      if (winding_above < 0) {
        throw InputError(file + ": fluid point " + format_point<2>(p) +
                         " lies on the outer side of the boundary loop through '" +
                         nearest_boundary(p, mesh) +
                         "': that loop is oriented clockwise around the fluid, so its normals "
                         "point out of the fluid (list its points counter-clockwise)");
      }
      if (winding_above > 1) {
        throw InputError(file + ": fluid point " + format_point<2>(p) +
                         " is enclosed by two boundary loops with the same orientation (near '" +
                         nearest_boundary(p, mesh) + "'): an obstacle must be listed clockwise");
      }
      if (winding_above == 1) points.push_back(p);
      for (std::size_t r = 0; r < regions.size(); ++r) {
        if (in_region[r]) ++(winding_above == 1 ? n_kept : n_outside)[r];
      }
    }
  }
  // A region wholly outside the walls is a mistake; one partly outside is how a box is trimmed
  // to a wall that does not follow the lattice (the inclined wall of verification/hydrostatic_tank).
  for (std::size_t r = 0; r < regions.size(); ++r) {
    const std::string name = file + ": fluid region '" + regions[r].name + "'";
    if (n_kept[r] == 0 && n_outside[r] > 0) {
      throw InputError(name + " lies outside the boundaries: all " + std::to_string(n_outside[r]) +
                       " of its lattice points at dr = " + format_number(dr) +
                       " are outside every wall loop, so it would hold no particle");
    }
    if (n_outside[r] > 0 && warnings) {
      const double share = 100.0 * static_cast<double>(n_outside[r]) /
                           static_cast<double>(n_outside[r] + n_kept[r]);
      warnings->push_back(name + ": " + std::to_string(n_outside[r]) + " of its " +
                          std::to_string(n_outside[r] + n_kept[r]) + " lattice points (" +
                          format_number(std::round(share * 10.0) / 10.0) +
                          " %) lie outside the boundaries and are dropped");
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
      p = periodicity.wrap(p + options.perturbation * dr * shift);
    }
  }
  return points;
}

}  // namespace sluice
