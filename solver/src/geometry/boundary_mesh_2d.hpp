// 2-D boundary mesh: polylines given by coordinates, split into segments of length close to dr,
// with vertex particles at their ends (seed paper section 3, figure 1). Segments are oriented so
// that the fluid lies to the left of v0 -> v1; their unit normal n_s points into the fluid.
//
// Invalid geometry is rejected before anything is computed: a polyline that self-intersects or
// crosses another, leaves a gap (an end that joins nothing), meets another end to end (one of the
// two is reversed), or, when not refined, has a segment much longer than dr.
#pragma once

#include <array>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "boundary_spec.hpp"
#include "periodicity.hpp"
#include "vec.hpp"

namespace sluice {

// A segment not refined by Sluice must not exceed this many dr.
inline constexpr double kMaxSegmentOverDr = 1.5;

struct BoundaryMesh2D {
  std::vector<Vec2> vertex;
  std::vector<double> vertex_angle;   // interior angle on the fluid side, theta_v
  std::vector<double> vertex_volume;  // fluid volume of the truncated lattice cell at the vertex
  std::vector<std::array<int, 2>> vertex_segments;  // {incoming, outgoing}

  std::vector<std::array<int, 2>> segment_vertices;
  // End points as geometry: across a periodic boundary the end vertex is the start vertex of the
  // next period, so p1 is its image, one period away.
  std::vector<Vec2> segment_p0, segment_p1;
  std::vector<Vec2> segment_normal;  // unit, into the fluid
  std::vector<double> segment_length;
  std::vector<BoundaryKind> segment_kind;
  std::vector<int> segment_polyline;
  std::vector<std::string> polyline_name;
  std::vector<BoundaryKind> polyline_kind;
  std::vector<OpeningSpec> polyline_opening;
  // A vertex is a wall vertex when either of its segments is a wall (a vertex shared by a wall and
  // an opening stays a wall vertex: no-slip, fixed volume, no mass exchange); otherwise it belongs
  // to the opening of its segments, at vertex_arc (0 to 1) along that opening's polyline.
  std::vector<BoundaryKind> vertex_kind;
  std::vector<int> vertex_polyline;
  std::vector<double> vertex_arc;
  // Wall velocities (PolylineSpec::wall_velocity), zero on openings. A segment moves with its
  // polyline. A wall vertex moves with its wall segments where they agree; where two walls of
  // different velocities meet (a lid and a side wall of a cavity) it takes the part of their mean
  // that is tangential to both segments: the mean where they are collinear, zero at a corner, so
  // that no segment sees a velocity through itself (the corner singularity is left at rest).
  std::vector<Vec2> segment_wall_velocity;
  std::vector<Vec2> vertex_wall_velocity;

  std::size_t n_vertices() const { return vertex.size(); }
  std::size_t n_segments() const { return segment_vertices.size(); }
  Vec2 segment_start(std::size_t s) const { return segment_p0[s]; }
  Vec2 segment_end(std::size_t s) const { return segment_p1[s]; }
  Vec2 segment_midpoint(std::size_t s) const { return 0.5 * (segment_start(s) + segment_end(s)); }
  std::vector<Vec2> segment_starts() const;
  std::vector<Vec2> segment_ends() const;
};

// The work of the crossing check: the input edges' boxes are binned on a uniform grid (about as
// many cells as edges, a cell no smaller than the median edge) and only edges sharing a cell are
// compared, with the exact predicate, so a wall of n short edges costs O(n) comparisons, not
// n^2 / 2. pairs counts the comparisons of edges sharing a cell (crossing_check_work: before
// any is made, an upper bound the resource estimate budgets; what check_boundary_crossings made).
struct CrossingCheckWork {
  double cells = 0.0;
  double cell_entries = 0.0;  // sum over edges of the cells their boxes cover
  double pairs = 0.0;
};
CrossingCheckWork crossing_check_work(std::span<const PolylineSpec> polylines, double dr);

// Throws InputError naming the boundary, both segments and the point where two input edges cross,
// touch, overlap or fold back onto each other (the first such pair in input order); otherwise
// returns the work done. build_boundary_mesh_2d calls it.
CrossingCheckWork check_boundary_crossings(std::span<const PolylineSpec> polylines, double dr,
                                           std::string_view source);

// source names the file the polylines came from, for error messages. In a periodic direction an
// end of a polyline may join a start one period away (a wall running along a periodic channel).
BoundaryMesh2D build_boundary_mesh_2d(std::span<const PolylineSpec> polylines, double dr,
                                      std::string_view source, const Periodicity<2>& periodicity = {});

}  // namespace sluice
