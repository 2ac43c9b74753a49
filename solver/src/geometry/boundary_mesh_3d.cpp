// Closed triangle surfaces into a boundary mesh; see boundary_mesh_3d.hpp.
#include "boundary_mesh_3d.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <sstream>
#include <tuple>
#include <utility>

#include "input_error.hpp"

namespace sluice {
namespace {

constexpr double kPi = std::numbers::pi;

std::string where(std::string_view source, const TriangleSurface3D& s) {
  return std::string(source) + ": surface '" + s.name + "'";
}

std::string point_text(const Vec3& p) {
  std::ostringstream out;
  out << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return out.str();
}

// Nearest point of the triangle to p (Ericson, Real-Time Collision Detection, section 5.1.5).
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// Interior dihedral angle at the edge shared by triangles ta and tb, measured through the fluid:
// pi on a flat wall, pi/2 at a convex box edge, 3 pi/2 at a re-entrant one.
double dihedral_angle(const BoundaryMesh3D& m, int ta, int tb, int v0, int v1) {
  const Vec3 e = (m.vertex[v1] - m.vertex[v0]).normalized();
  auto into = [&](int t) {
    int other = 0;
    for (const int v : m.triangle[t])
      if (v != v0 && v != v1) other = v;
    Vec3 u = m.vertex[other] - m.vertex[v0];
    u -= u.dot(e) * e;
    return Vec3(u.normalized());
  };
  const Vec3 ua = into(ta), ub = into(tb);
  double phi = std::atan2(ub.dot(m.triangle_normal[ta]), ub.dot(ua));
  if (phi < 0.0) phi += 2.0 * kPi;
  return phi;
}

}  // namespace

Vec3 BoundaryMesh3D::centroid(std::size_t t) const {
  const auto c = corners(t);
  return (c[0] + c[1] + c[2]) / 3.0;
}

double triangle_solid_angle(const Vec3& a, const Vec3& v0, const Vec3& v1, const Vec3& v2) {
  const Vec3 r0 = v0 - a, r1 = v1 - a, r2 = v2 - a;
  const double l0 = r0.norm(), l1 = r1.norm(), l2 = r2.norm();
  const double triple = r0.dot(r1.cross(r2));
  const double denom = l0 * l1 * l2 + r0.dot(r1) * l2 + r0.dot(r2) * l1 + r1.dot(r2) * l0;
  // triple < 0 on the side the normal points to; in the plane (triple = 0) the limit along the
  // normal from that side is 2 pi inside the triangle (denom < 0), pi on an edge (denom = 0 to
  // round-off, a off the vertices) and 0 outside it (at a vertex it depends on the direction: 0
  // here).
  if (triple == 0.0) {
    const bool on_edge =
        std::abs(denom) <= 1e-12 * l0 * l1 * l2 && l0 > 0.0 && l1 > 0.0 && l2 > 0.0;
    if (on_edge) return kPi;
    return denom < 0.0 ? 2.0 * kPi : 0.0;
  }
  return -2.0 * std::atan2(triple, denom);
}

double vertex_volume_3d(double solid_angle, double mean_adjacent_area, double dr) {
  return solid_angle / (4.0 * kPi) * 2.0 * mean_adjacent_area * dr;
}

TriangleSurface3D refine_surface(const TriangleSurface3D& surface, double dr) {
  double longest = 0.0;
  for (const auto& t : surface.triangle) {
    for (int k = 0; k < 3; ++k) {
      longest = std::max(longest, (surface.vertex[t[(k + 1) % 3]] - surface.vertex[t[k]]).norm());
    }
  }
  const int m = std::max(1, static_cast<int>(std::ceil(longest / dr - 1e-9)));
  if (m == 1) return surface;
  TriangleSurface3D out{surface.name, surface.vertex, {}, surface.fluid};
  // Points on an input edge are shared with the neighbour across it: keyed by the edge's ordered
  // vertex pair and the position along it from the smaller vertex.
  std::map<std::tuple<int, int, int>, int> edge_point;
  auto on_edge = [&](int a, int b, int k) {  // the point k/m of the way from a to b
    if (k == 0) return a;
    if (k == m) return b;
    const bool swap = a > b;
    const auto key = swap ? std::make_tuple(b, a, m - k) : std::make_tuple(a, b, k);
    const auto it = edge_point.find(key);
    if (it != edge_point.end()) return it->second;
    const Vec3 p =
        surface.vertex[a] + (static_cast<double>(k) / m) * (surface.vertex[b] - surface.vertex[a]);
    out.vertex.push_back(p);
    edge_point.emplace(key, static_cast<int>(out.vertex.size()) - 1);
    return static_cast<int>(out.vertex.size()) - 1;
  };
  for (const auto& t : surface.triangle) {
    // Lattice point (i, j) with i + j <= m: v0 + (i/m)(v1 - v0) + (j/m)(v2 - v0).
    std::vector<int> id((m + 1) * (m + 1), -1);
    auto at = [&](int i, int j) -> int& { return id[i * (m + 1) + j]; };
    for (int i = 0; i <= m; ++i) {
      for (int j = 0; i + j <= m; ++j) {
        if (j == 0) {
          at(i, j) = on_edge(t[0], t[1], i);
        } else if (i == 0) {
          at(i, j) = on_edge(t[0], t[2], j);
        } else if (i + j == m) {
          at(i, j) = on_edge(t[1], t[2], j);
        } else {
          const Vec3& v0 = surface.vertex[t[0]];
          out.vertex.push_back(v0 + (static_cast<double>(i) / m) * (surface.vertex[t[1]] - v0) +
                               (static_cast<double>(j) / m) * (surface.vertex[t[2]] - v0));
          at(i, j) = static_cast<int>(out.vertex.size()) - 1;
        }
      }
    }
    for (int i = 0; i < m; ++i) {
      for (int j = 0; i + j < m; ++j) {
        out.triangle.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
        if (i + j + 1 < m) out.triangle.push_back({at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
      }
    }
  }
  return out;
}

BoundaryMesh3D build_boundary_mesh_3d(std::span<const TriangleSurface3D> surfaces, double dr,
                                      std::string_view source) {
  BoundaryMesh3D mesh;
  for (std::size_t si = 0; si < surfaces.size(); ++si) {
    const TriangleSurface3D& s = surfaces[si];
    const int n_v = static_cast<int>(s.vertex.size());
    if (s.triangle.empty()) throw InputError(where(source, s) + " has no triangles");
    double extent = 0.0;
    for (const Vec3& v : s.vertex) extent = std::max(extent, (v - s.vertex.front()).norm());
    // Directed edges: each must appear once, and its reverse once.
    std::map<std::pair<int, int>, int> directed;
    double six_volume = 0.0;
    for (std::size_t t = 0; t < s.triangle.size(); ++t) {
      const auto& tri = s.triangle[t];
      for (const int v : tri) {
        if (v < 0 || v >= n_v) {
          throw InputError(where(source, s) + ": triangle " + std::to_string(t) +
                           " has vertex index " + std::to_string(v) + " (the surface has " +
                           std::to_string(n_v) + " vertices)");
        }
      }
      const Vec3 &a = s.vertex[tri[0]], &b = s.vertex[tri[1]], &c = s.vertex[tri[2]];
      if ((b - a).cross(c - a).norm() <= 1e-12 * extent * extent) {
        throw InputError(where(source, s) + ": triangle " + std::to_string(t) + " at " +
                         point_text(a) + " is degenerate (zero area)");
      }
      six_volume += a.dot(b.cross(c));
      for (int k = 0; k < 3; ++k) {
        const std::pair<int, int> e{tri[k], tri[(k + 1) % 3]};
        const auto [it, fresh] = directed.emplace(e, static_cast<int>(t));
        if (!fresh) {
          throw InputError(
              where(source, s) + ": triangles " + std::to_string(it->second) + " and " +
              std::to_string(t) + " run the edge " + point_text(s.vertex[e.first]) + " - " +
              point_text(s.vertex[e.second]) +
              " the same way (inconsistent orientation, or an edge of more than two triangles)");
        }
      }
    }
    for (const auto& [e, t] : directed) {
      if (!directed.contains({e.second, e.first})) {
        throw InputError(where(source, s) + " is not closed: the edge " +
                         point_text(s.vertex[e.first]) + " - " + point_text(s.vertex[e.second]) +
                         " of triangle " + std::to_string(t) + " belongs to no other triangle");
      }
    }
    // six_volume > 0 for normals (v1 - v0) x (v2 - v0) pointing out of the enclosed volume.
    const bool out_normals = six_volume > 0.0;
    const bool flip = (s.fluid == FluidSide::inside) == out_normals;
    const int base = static_cast<int>(mesh.vertex.size());
    mesh.surface_name.push_back(s.name);
    for (const Vec3& v : s.vertex) {
      mesh.vertex.push_back(v);
      mesh.vertex_surface.push_back(static_cast<int>(si));
    }
    for (auto tri : s.triangle) {
      if (flip) std::swap(tri[1], tri[2]);
      for (int& v : tri) v += base;
      mesh.triangle.push_back(tri);
      mesh.triangle_surface.push_back(static_cast<int>(si));
    }
  }
  const std::size_t n_v = mesh.n_vertices(), n_t = mesh.n_triangles();
  mesh.triangle_normal.resize(n_t);
  mesh.triangle_area.resize(n_t);
  std::vector<double> area_sum(n_v, 0.0);
  std::vector<int> n_adjacent(n_v, 0);
  std::map<std::pair<int, int>, int> edge_triangle;  // directed edge -> its triangle
  for (std::size_t t = 0; t < n_t; ++t) {
    const auto c = mesh.corners(t);
    const Vec3 cross = (c[1] - c[0]).cross(c[2] - c[0]);
    mesh.triangle_area[t] = 0.5 * cross.norm();
    mesh.triangle_normal[t] = cross.normalized();
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.triangle[t][k];
      area_sum[v] += mesh.triangle_area[t];
      ++n_adjacent[v];
      edge_triangle[{v, mesh.triangle[t][(k + 1) % 3]}] = static_cast<int>(t);
    }
  }
  // Omega_v = sum of the dihedral angles of the edges at v - (n - 2) pi, n edges (Gauss-Bonnet
  // on the unit sphere: the fluid cone at v is a spherical polygon with those interior angles).
  std::vector<double> dihedral_sum(n_v, 0.0);
  std::vector<int> n_edges(n_v, 0);
  for (const auto& [e, t] : edge_triangle) {
    if (e.first > e.second) continue;
    const double phi =
        dihedral_angle(mesh, t, edge_triangle.at({e.second, e.first}), e.first, e.second);
    for (const int v : {e.first, e.second}) {
      dihedral_sum[v] += phi;
      ++n_edges[v];
    }
  }
  mesh.vertex_solid_angle.resize(n_v);
  mesh.vertex_area.resize(n_v);
  mesh.vertex_volume.resize(n_v);
  for (std::size_t v = 0; v < n_v; ++v) {
    mesh.vertex_solid_angle[v] = dihedral_sum[v] - (n_edges[v] - 2) * kPi;
    mesh.vertex_area[v] = area_sum[v] / 3.0;
    const double mean_area = n_adjacent[v] > 0 ? area_sum[v] / n_adjacent[v] : 0.0;
    mesh.vertex_volume[v] = vertex_volume_3d(mesh.vertex_solid_angle[v], mean_area, dr);
  }
  return mesh;
}

std::array<double, 3> beta_weights_3d(const Vec3& r_a, const Vec3& v0, const Vec3& v1,
                                      const Vec3& v2) {
  const Vec3 p = closest_point_on_triangle(r_a, v0, v1, v2);
  const Vec3 n = (v1 - v0).cross(v2 - v0);
  const double twice_area = n.squaredNorm();
  // eq. (17) with p_i = r_{p v_i}: sub-triangle areas (times |n|) opposite each vertex.
  const double b0 = (v1 - p).cross(v2 - p).dot(n) / twice_area;
  const double b1 = (v2 - p).cross(v0 - p).dot(n) / twice_area;
  const double c0 = std::max(b0, 0.0), c1 = std::max(b1, 0.0), c2 = std::max(1.0 - b0 - b1, 0.0);
  const double sum = c0 + c1 + c2;
  return {c0 / sum, c1 / sum, c2 / sum};
}

double distance_to_triangle(const Vec3& p, const Vec3& v0, const Vec3& v1, const Vec3& v2) {
  return (p - closest_point_on_triangle(p, v0, v1, v2)).norm();
}

}  // namespace sluice
