// Building and validating the 2-D boundary mesh; see boundary_mesh_2d.hpp.
#include "boundary_mesh_2d.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>

#include "format.hpp"
#include "input_error.hpp"
#include "neighbour_list.hpp"

namespace sluice {
namespace {

struct Edge {
  int polyline;
  int index;  // edge k joins input points k and k + 1 (mod n for closed polylines)
  Vec2 p, q;
};

std::string where(std::string_view source, const PolylineSpec& line) {
  return std::string(source) + ": boundary '" + line.name + "'";
}

void check_points(const PolylineSpec& line, double dr, std::string_view source) {
  const std::size_t n_min = line.closed ? 3 : 2;
  if (line.points.size() < n_min) {
    throw InputError(where(source, line) + ": needs at least " + std::to_string(n_min) +
                     " points, has " + std::to_string(line.points.size()));
  }
  const std::size_t n = line.points.size();
  const std::size_t n_edges = line.closed ? n : n - 1;
  for (std::size_t k = 0; k < n; ++k) {
    if (!line.points[k].allFinite()) {
      throw InputError(where(source, line) + ": point " + std::to_string(k) + " is not finite");
    }
  }
  for (std::size_t k = 0; k < n_edges; ++k) {
    const Vec2& p = line.points[k];
    const Vec2& q = line.points[(k + 1) % n];
    const double length = (q - p).norm();
    if (length < 1e-9 * dr) {
      throw InputError(where(source, line) + ": point " + std::to_string(k + 1) + " " +
                       format_point<2>(q) + " repeats the previous point (zero-length segment)");
    }
    if (!line.refine && length > kMaxSegmentOverDr * dr) {
      throw InputError(where(source, line) + ": segment " + std::to_string(k) + " from " +
                       format_point<2>(p) + " has length " + format_number(length) + " > " +
                       format_number(kMaxSegmentOverDr) + " dr = " +
                       format_number(kMaxSegmentOverDr * dr) +
                       " (set refine = true to split it)");
    }
  }
}

std::vector<Edge> collect_edges(std::span<const PolylineSpec> polylines) {
  std::vector<Edge> edges;
  for (std::size_t i = 0; i < polylines.size(); ++i) {
    const auto& pts = polylines[i].points;
    if (pts.size() < 2) continue;
    const std::size_t n_edges = polylines[i].closed ? pts.size() : pts.size() - 1;
    for (std::size_t k = 0; k < n_edges; ++k) {
      edges.push_back({static_cast<int>(i), static_cast<int>(k), pts[k], pts[(k + 1) % pts.size()]});
    }
  }
  return edges;
}

// The crossing check's broad phase: the edges' boxes, widened by tol, binned on a uniform grid
// whose side is the median edge's extent (doubled until the boxes cover at most 4 cells per edge
// on average, so a few long edges do not flood it), keeping only the occupied cells: along a
// wall of short edges each edge shares cells with a few neighbours only. Two edges are compared
// once, in the cell that holds the lower left corner of the overlap of their boxes.
struct EdgeGrid {
  std::vector<Vec2> lo, hi;  // per edge, widened by tol
  Vec2 origin = Vec2::Zero();
  double side = std::numeric_limits<double>::infinity();
  double nx = 1.0, ny = 1.0;
  std::vector<std::pair<std::uint64_t, int>> entries;  // (cell, edge), sorted

  // 0 for a NaN (a non-finite box, one cell); clamped to the grid.
  static double index(double t, double n) { return t >= 0.0 ? std::min(std::floor(t), n - 1.0) : 0.0; }
  double column(double x) const { return index((x - origin.x()) / side, nx); }
  double row(double y) const { return index((y - origin.y()) / side, ny); }
  std::uint64_t cell(double ix, double iy) const { return static_cast<std::uint64_t>(ix + nx * iy); }
};

EdgeGrid make_edge_grid(const std::vector<Edge>& edges, double tol) {
  EdgeGrid g;
  const std::size_t n = edges.size();
  g.lo.resize(n), g.hi.resize(n);
  Vec2 all_lo = Vec2::Constant(std::numeric_limits<double>::infinity()), all_hi = -all_lo;
  std::vector<double> extent(n);
  for (std::size_t e = 0; e < n; ++e) {
    g.lo[e] = edges[e].p.cwiseMin(edges[e].q).array() - tol;
    g.hi[e] = edges[e].p.cwiseMax(edges[e].q).array() + tol;
    all_lo = all_lo.cwiseMin(g.lo[e]), all_hi = all_hi.cwiseMax(g.hi[e]);
    extent[e] = (g.hi[e] - g.lo[e]).maxCoeff();
  }
  const Vec2 size = all_hi - all_lo;
  if (n > 0 && size.allFinite()) {  // otherwise one cell: every pair compared
    std::nth_element(extent.begin(), extent.begin() + n / 2, extent.end());
    g.origin = all_lo;
    for (double side = extent[n / 2]; std::isfinite(side) && side > 0.0; side *= 2.0) {
      g.side = side;
      g.nx = std::floor(size.x() / side) + 1.0, g.ny = std::floor(size.y() / side) + 1.0;
      if (g.nx * g.ny > 1e18) continue;  // cell numbers must fit 64 bits
      double covered = 0.0;
      for (std::size_t e = 0; e < n; ++e) {
        covered += (g.column(g.hi[e].x()) - g.column(g.lo[e].x()) + 1.0) *
                   (g.row(g.hi[e].y()) - g.row(g.lo[e].y()) + 1.0);
      }
      if (covered <= 4.0 * static_cast<double>(n) + 64.0) break;
    }
    if (!(std::isfinite(g.side) && g.side > 0.0)) g.side = std::numeric_limits<double>::infinity(), g.nx = g.ny = 1.0;
  }
  for (std::size_t e = 0; e < n; ++e) {
    for (double iy = g.row(g.lo[e].y()); iy <= g.row(g.hi[e].y()); iy += 1.0) {
      for (double ix = g.column(g.lo[e].x()); ix <= g.column(g.hi[e].x()); ix += 1.0) {
        g.entries.emplace_back(g.cell(ix, iy), static_cast<int>(e));
      }
    }
  }
  std::sort(g.entries.begin(), g.entries.end());
  return g;
}

// Calls visit(first, last) for each occupied cell's run of entries.
template <typename Visit>
void for_each_cell(const EdgeGrid& g, Visit&& visit) {
  for (std::size_t first = 0; first < g.entries.size();) {
    std::size_t last = first + 1;
    while (last < g.entries.size() && g.entries[last].first == g.entries[first].first) ++last;
    visit(first, last);
    first = last;
  }
}

CrossingCheckWork work_of(const EdgeGrid& g) {
  CrossingCheckWork w;
  w.cell_entries = static_cast<double>(g.entries.size());
  for_each_cell(g, [&](std::size_t first, std::size_t last) {
    const double m = static_cast<double>(last - first);
    w.cells += 1.0;
    w.pairs += 0.5 * m * (m - 1.0);
  });
  return w;
}

struct PairFailure {
  Vec2 at;
  const char* what;
};

// The exact test of one pair of input edges: crossings, touchings and overlaps. Edges sharing
// exactly one end point are neighbours along a chain: only a fold back onto each other is an
// error for them.
std::optional<PairFailure> compare_edges(const Edge& a, const Edge& b, double tol) {
  const bool share_pp = (a.p - b.p).norm() < tol, share_pq = (a.p - b.q).norm() < tol;
  const bool share_qp = (a.q - b.p).norm() < tol, share_qq = (a.q - b.q).norm() < tol;
  const int n_shared = share_pp + share_pq + share_qp + share_qq;
  if (n_shared >= 2) return PairFailure{a.p, "duplicates"};
  if (n_shared == 1) {
    const Vec2 a_other = (share_pp || share_pq) ? a.q : a.p;
    const Vec2 b_other = (share_pp || share_qp) ? b.q : b.p;
    if (distance_to_segment(a_other, b.p, b.q) < tol) return PairFailure{a_other, "folds back onto"};
    if (distance_to_segment(b_other, a.p, a.q) < tol) return PairFailure{b_other, "folds back onto"};
    return std::nullopt;
  }
  const Vec2 ea = a.q - a.p, eb = b.q - b.p;
  const double d1 = cross(ea, b.p - a.p), d2 = cross(ea, b.q - a.p);
  const double d3 = cross(eb, a.p - b.p), d4 = cross(eb, a.q - b.p);
  if (d1 * d2 < 0.0 && d3 * d4 < 0.0) return PairFailure{a.p + ea * (d3 / (d3 - d4)), "crosses"};
  for (const Vec2* end : {&b.p, &b.q}) {
    if (distance_to_segment(*end, a.p, a.q) < tol) return PairFailure{*end, "touches"};
  }
  for (const Vec2* end : {&a.p, &a.q}) {
    if (distance_to_segment(*end, b.p, b.q) < tol) return PairFailure{*end, "touches"};
  }
  return std::nullopt;
}

}  // namespace

CrossingCheckWork crossing_check_work(std::span<const PolylineSpec> polylines, double dr) {
  return work_of(make_edge_grid(collect_edges(polylines), 1e-6 * dr));
}

// Rejects crossings, touchings and overlaps between input edges. Of several, the one reported is
// the first pair in input order, as a comparison of every pair would find it.
CrossingCheckWork check_boundary_crossings(std::span<const PolylineSpec> polylines, double dr,
                                           std::string_view source) {
  const double tol = 1e-6 * dr;
  const auto edges = collect_edges(polylines);
  const EdgeGrid g = make_edge_grid(edges, tol);
  CrossingCheckWork work = work_of(g);
  work.pairs = 0.0;
  std::optional<std::pair<int, int>> worst;  // the first failing pair in input order
  std::optional<PairFailure> failure;
  for_each_cell(g, [&](std::size_t first, std::size_t last) {
    const std::uint64_t here = g.entries[first].first;
    for (std::size_t u = first; u < last; ++u) {
      const int i = g.entries[u].second;
      for (std::size_t w = u + 1; w < last; ++w) {
        const int j = g.entries[w].second;
        work.pairs += 1.0;
        const Vec2 lo = g.lo[i].cwiseMax(g.lo[j]), hi = g.hi[i].cwiseMin(g.hi[j]);
        if ((hi - lo).minCoeff() < 0.0) continue;                     // the boxes are apart
        if (g.cell(g.column(lo.x()), g.row(lo.y())) != here) continue;  // compared in another cell
        if (worst && std::pair(i, j) > *worst) continue;
        if (auto f = compare_edges(edges[i], edges[j], tol)) worst = std::pair(i, j), failure = f;
      }
    }
  });
  if (worst) {
    const Edge& a = edges[worst->first];
    const Edge& b = edges[worst->second];
    throw InputError(where(source, polylines[a.polyline]) + ": segment " + std::to_string(a.index) +
                     " " + failure->what + " segment " + std::to_string(b.index) + " of boundary '" +
                     polylines[b.polyline].name + "' at " + format_point<2>(failure->at) +
                     " (boundaries must not self-intersect or cross)");
  }
  return work;
}

namespace {

std::vector<Vec2> refined_points(const PolylineSpec& line, double dr) {
  std::vector<Vec2> out;
  const std::size_t n = line.points.size();
  const std::size_t n_edges = line.closed ? n : n - 1;
  for (std::size_t k = 0; k < n_edges; ++k) {
    const Vec2& p = line.points[k];
    const Vec2& q = line.points[(k + 1) % n];
    const long m = line.refine ? std::max(1L, std::lround((q - p).norm() / dr)) : 1L;
    for (long i = 0; i < m; ++i) out.push_back(p + (q - p) * (static_cast<double>(i) / m));
  }
  if (!line.closed) out.push_back(line.points.back());
  return out;
}

// For each open polyline, the polyline whose start its end joins.
std::vector<int> find_successors(std::span<const PolylineSpec> polylines, double tol,
                                 std::string_view source, const Periodicity<2>& periodicity) {
  const std::size_t n = polylines.size();
  std::vector<int> successor(n, -1);
  auto front = [&](std::size_t i) { return polylines[i].points.front(); };
  auto back = [&](std::size_t i) { return polylines[i].points.back(); };
  for (std::size_t i = 0; i < n; ++i) {
    if (polylines[i].closed) continue;
    for (const bool at_end : {true, false}) {
      const Vec2 p = at_end ? back(i) : front(i);
      std::vector<std::size_t> joins, reversed;
      double nearest = std::numeric_limits<double>::infinity();
      std::optional<std::size_t> nearest_line;
      for (std::size_t j = 0; j < n; ++j) {
        if (polylines[j].closed) continue;
        const Vec2 other_join = at_end ? front(j) : back(j);
        const Vec2 other_same = at_end ? back(j) : front(j);
        // A polyline joins itself only across a period (a wall along a periodic channel).
        const bool across = (p - other_join).norm() >= tol;
        if (periodicity.min_image(p - other_join).norm() < tol && (j != i || across)) joins.push_back(j);
        if (j == i) continue;
        if (periodicity.min_image(p - other_same).norm() < tol) reversed.push_back(j);
        for (const Vec2& q : {other_join, other_same}) {
          if ((p - q).norm() < nearest) nearest = (p - q).norm(), nearest_line = j;
        }
      }
      const std::string end_name = at_end ? "ends" : "starts";
      if (joins.size() > 1) {
        throw InputError(where(source, polylines[i]) + ": " + end_name + " at " +
                         format_point<2>(p) + " where more than one other boundary joins (a branch)");
      }
      if (joins.empty() && !reversed.empty()) {
        throw InputError(where(source, polylines[i]) + " and boundary '" +
                         polylines[reversed.front()].name + "' both " + end_name + " at " +
                         format_point<2>(p) +
                         ": one of them is reversed (its normals would point out of the fluid)");
      }
      if (joins.empty()) {
        std::string msg = where(source, polylines[i]) + ": " + end_name + " at " +
                          format_point<2>(p) + " without joining another boundary (a gap)";
        if (nearest_line) {
          msg += "; the nearest free end belongs to boundary '" + polylines[*nearest_line].name +
                 "', " + format_number(nearest) + " away";
        }
        throw InputError(msg);
      }
      if (at_end) successor[i] = static_cast<int>(joins.front());
    }
  }
  return successor;
}

}  // namespace

std::vector<Vec2> BoundaryMesh2D::segment_starts() const {
  std::vector<Vec2> out(n_segments());
  for (std::size_t s = 0; s < n_segments(); ++s) out[s] = segment_start(s);
  return out;
}

std::vector<Vec2> BoundaryMesh2D::segment_ends() const {
  std::vector<Vec2> out(n_segments());
  for (std::size_t s = 0; s < n_segments(); ++s) out[s] = segment_end(s);
  return out;
}

BoundaryMesh2D build_boundary_mesh_2d(std::span<const PolylineSpec> input, double dr,
                                      std::string_view source, const Periodicity<2>& periodicity) {
  if (!(dr > 0.0)) throw InputError(std::string(source) + ": dr must be positive");
  const double tol = 1e-6 * dr;
  // An open polyline whose last point repeats its first is a closed one.
  std::vector<PolylineSpec> polylines(input.begin(), input.end());
  for (auto& line : polylines) {
    if (line.points.size() > 3 && (line.points.front() - line.points.back()).norm() < tol) {
      line.points.pop_back();
      line.closed = true;
    }
    check_points(line, dr, source);
  }
  check_boundary_crossings(polylines, dr, source);
  const auto successor = find_successors(polylines, tol, source, periodicity);

  BoundaryMesh2D mesh;
  std::vector<std::vector<Vec2>> points(polylines.size());
  std::vector<int> first_vertex(polylines.size());
  for (std::size_t i = 0; i < polylines.size(); ++i) {
    points[i] = refined_points(polylines[i], dr);
    first_vertex[i] = static_cast<int>(mesh.vertex.size());
    const std::size_t n_own = polylines[i].closed ? points[i].size() : points[i].size() - 1;
    double total = 0.0;
    for (std::size_t k = 0; k + 1 < points[i].size(); ++k) total += (points[i][k + 1] - points[i][k]).norm();
    if (polylines[i].closed) total += (points[i].front() - points[i].back()).norm();
    double arc = 0.0;
    for (std::size_t k = 0; k < n_own; ++k) {
      mesh.vertex.push_back(points[i][k]);
      mesh.vertex_polyline.push_back(static_cast<int>(i));
      mesh.vertex_arc.push_back(arc / total);
      if (k + 1 < points[i].size()) arc += (points[i][k + 1] - points[i][k]).norm();
    }
    mesh.polyline_name.push_back(polylines[i].name);
    mesh.polyline_kind.push_back(polylines[i].kind);
    mesh.polyline_opening.push_back(polylines[i].opening);
    if (polylines[i].kind != BoundaryKind::wall && polylines[i].closed) {
      throw InputError(where(source, polylines[i]) + ": an opening must be an open polyline between two walls, not a closed loop");
    }
  }
  for (std::size_t i = 0; i < polylines.size(); ++i) {
    const std::size_t n_pts = points[i].size();
    const std::size_t n_seg = polylines[i].closed ? n_pts : n_pts - 1;
    for (std::size_t k = 0; k < n_seg; ++k) {
      const int v0 = first_vertex[i] + static_cast<int>(k);
      int v1 = first_vertex[i] + static_cast<int>(k + 1);
      if (polylines[i].closed && k + 1 == n_pts) v1 = first_vertex[i];
      if (!polylines[i].closed && k + 1 == n_seg) v1 = first_vertex[successor[i]];
      const Vec2 p0 = points[i][k], p1 = points[i][(k + 1) % n_pts];
      const Vec2 e = p1 - p0;
      mesh.segment_vertices.push_back({v0, v1});
      mesh.segment_p0.push_back(p0);
      mesh.segment_p1.push_back(p1);
      mesh.segment_length.push_back(e.norm());
      mesh.segment_normal.push_back(Vec2(-e.y(), e.x()) / e.norm());
      mesh.segment_kind.push_back(polylines[i].kind);
      mesh.segment_polyline.push_back(static_cast<int>(i));
      mesh.segment_wall_velocity.push_back(
          polylines[i].kind == BoundaryKind::wall ? polylines[i].wall_velocity : Vec2::Zero());
    }
  }
  mesh.vertex_segments.assign(mesh.n_vertices(), {-1, -1});
  for (std::size_t s = 0; s < mesh.n_segments(); ++s) {
    mesh.vertex_segments[mesh.segment_vertices[s][1]][0] = static_cast<int>(s);
    mesh.vertex_segments[mesh.segment_vertices[s][0]][1] = static_cast<int>(s);
  }
  mesh.vertex_kind.assign(mesh.n_vertices(), BoundaryKind::wall);
  for (std::size_t v = 0; v < mesh.n_vertices(); ++v) {
    const auto [s_in, s_out] = mesh.vertex_segments[v];
    const BoundaryKind k_in = mesh.segment_kind[s_in], k_out = mesh.segment_kind[s_out];
    if (k_in == BoundaryKind::wall || k_out == BoundaryKind::wall) continue;
    const int l_in = mesh.segment_polyline[s_in], l_out = mesh.segment_polyline[s_out];
    if (l_in != l_out) {
      throw InputError(where(source, polylines[l_out]) + " touches opening '" + polylines[l_in].name + "' at " +
                       format_point<2>(mesh.vertex[v]) + " without a wall vertex between them");
    }
    mesh.vertex_kind[v] = k_out;
    mesh.vertex_polyline[v] = l_out;
  }
  mesh.vertex_wall_velocity.assign(mesh.n_vertices(), Vec2::Zero());
  for (std::size_t v = 0; v < mesh.n_vertices(); ++v) {
    if (mesh.vertex_kind[v] != BoundaryKind::wall) continue;
    const auto [s_in, s_out] = mesh.vertex_segments[v];
    const bool wall_in = mesh.segment_kind[s_in] == BoundaryKind::wall;
    const bool wall_out = mesh.segment_kind[s_out] == BoundaryKind::wall;
    const Vec2 u_in = mesh.segment_wall_velocity[s_in], u_out = mesh.segment_wall_velocity[s_out];
    if (!wall_in || !wall_out || u_in == u_out) {
      // one wall beside an opening, or two walls that move together
      mesh.vertex_wall_velocity[v] = wall_in ? u_in : u_out;
      continue;
    }
    const Vec2 e_in = (mesh.segment_end(s_in) - mesh.segment_start(s_in)).normalized();
    const Vec2 e_out = (mesh.segment_end(s_out) - mesh.segment_start(s_out)).normalized();
    const bool collinear = std::abs(cross(e_in, e_out)) < 1e-9 && e_in.dot(e_out) > 0.0;
    mesh.vertex_wall_velocity[v] = collinear ? Vec2(0.5 * (u_in + u_out)) : Vec2(Vec2::Zero());
  }
  mesh.vertex_angle.resize(mesh.n_vertices());
  mesh.vertex_volume.resize(mesh.n_vertices());
  for (std::size_t v = 0; v < mesh.n_vertices(); ++v) {
    const auto [s_in, s_out] = mesh.vertex_segments[v];
    const Vec2 e_in = mesh.segment_end(s_in) - mesh.segment_start(s_in);
    const Vec2 e_out = mesh.segment_end(s_out) - mesh.segment_start(s_out);
    // Interior angle = pi minus the left turn from e_in to e_out (pi/2 at a convex box corner).
    const double theta = std::numbers::pi - std::atan2(cross(e_in, e_out), e_in.dot(e_out));
    mesh.vertex_angle[v] = theta;
    // The truncated lattice cell: half a cell per unit length on a flat wall, scaled by the angle,
    // so a box of side N dr holds exactly N^2 dr^2 with free particles on the lattice inside.
    const double mean_length = 0.5 * (mesh.segment_length[s_in] + mesh.segment_length[s_out]);
    mesh.vertex_volume[v] = (theta / std::numbers::pi) * mean_length * 0.5 * dr;
  }
  return mesh;
}

}  // namespace sluice
