// 3-D boundary mesh: closed surfaces of triangles (the segments s of the seed paper, section 3)
// with vertex particles at their corners. Each triangle is stored counter-clockwise as seen from
// the fluid, so its unit normal n_s = (v1 - v0) x (v2 - v0) / |...| points into the fluid.
//
// A surface is accepted only when it is closed and consistently oriented: every edge is shared by
// exactly two triangles that run along it in opposite directions, and no triangle is degenerate.
// Its global orientation is then set from the side the fluid is on (the volume it encloses is
// negative with normals into an enclosed fluid). Self-intersections are not checked.
//
// Per vertex: the solid angle Omega_v of the fluid seen from the vertex (the 3-D theta_v: 2 pi on
// a flat wall, pi/2 at a box corner), its share of the surface A_v (a third of each adjacent
// triangle: the weight of S_s in the vertex flux of eq. 15) and its volume V_v, the fluid part of
// a lattice cell at the vertex (vertex_volume_3d).
#pragma once

#include <array>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "vec.hpp"

namespace sluice {

enum class FluidSide {
  inside,   // the surface encloses the fluid (a tank, a pipe)
  outside,  // the surface bounds a solid immersed in the fluid
};

// One closed surface as given: vertices and triangles by vertex index, in either orientation.
struct TriangleSurface3D {
  std::string name;
  std::vector<Vec3> vertex;
  std::vector<std::array<int, 3>> triangle;
  FluidSide fluid = FluidSide::inside;
};

struct BoundaryMesh3D {
  std::vector<Vec3> vertex;
  std::vector<double> vertex_solid_angle;  // Omega_v, on the fluid side
  std::vector<double> vertex_area;         // A_v, a third of the adjacent triangles' areas
  std::vector<double> vertex_volume;       // V_v
  std::vector<int> vertex_surface;

  std::vector<std::array<int, 3>> triangle;  // counter-clockwise seen from the fluid
  std::vector<Vec3> triangle_normal;         // unit, into the fluid
  std::vector<double> triangle_area;
  std::vector<int> triangle_surface;
  std::vector<std::string> surface_name;

  std::size_t n_vertices() const { return vertex.size(); }
  std::size_t n_triangles() const { return triangle.size(); }
  std::array<Vec3, 3> corners(std::size_t t) const {
    return {vertex[triangle[t][0]], vertex[triangle[t][1]], vertex[triangle[t][2]]};
  }
  Vec3 centroid(std::size_t t) const;
};

// The solid angle that the triangle (v0, v1, v2) subtends at a, signed: positive when a lies on
// the side its normal (v1 - v0) x (v2 - v0) points to (Van Oosterom & Strackee 1983). It is 0 for
// a point in the triangle's plane outside it, and the limit along the normal from the positive
// side in the plane: 2 pi inside, pi on an edge.
double triangle_solid_angle(const Vec3& a, const Vec3& v0, const Vec3& v1, const Vec3& v2);

// Vertex volume: a lattice cell dr^3 cut by the wall, V_v = (Omega_v / 4 pi) Abar_v dr, with Abar_v
// twice the mean area of the adjacent triangles (the dual area of a vertex of a mesh of squares
// split in two, however many of the halves touch it). For a box with vertices on the lattice this
// is dr^3/2 on a face, dr^3/4 on an edge and dr^3/8 at a corner, so the vertices and a lattice of
// free particles dr from the walls hold the box's volume exactly.
double vertex_volume_3d(double solid_angle, double mean_adjacent_area, double dr);

// Refinement: every triangle of a surface is split into m^2 equal triangles, m = ceil(longest
// edge over the surface / dr), the same m for all so that split edges still match (conforming).
TriangleSurface3D refine_surface(const TriangleSurface3D& surface, double dr);

// Throws InputError naming source, the surface and the triangle(s) when a surface has a bad
// vertex index, a degenerate triangle, an edge used by one triangle (a gap) or by more than two, or
// two triangles that run an edge the same way (inconsistent orientation).
BoundaryMesh3D build_boundary_mesh_3d(std::span<const TriangleSurface3D> surfaces, double dr,
                                      std::string_view source);

// Eq. (17): the weights beta_{a,v_i} of the vertices of triangle (v0, v1, v2) for the point r_a,
// projected onto the triangle's plane (p_i = r_av_i - (r_av_i . n_s) n_s): the area of the
// sub-triangle opposite v_i over the triangle's area, i.e. barycentric coordinates. A projection
// outside the triangle is first moved to the nearest point of the triangle, so beta_i >= 0 and
// they sum to 1 (as GPUSPH does; the paper does not say).
std::array<double, 3> beta_weights_3d(const Vec3& r_a, const Vec3& v0, const Vec3& v1,
                                      const Vec3& v2);

// Distance from p to the triangle (v0, v1, v2) (to its nearest point).
double distance_to_triangle(const Vec3& p, const Vec3& v0, const Vec3& v1, const Vec3& v2);

}  // namespace sluice
