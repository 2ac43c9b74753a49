// 3-D boundary meshes: closed and oriented with normals into the fluid, vertex solid angles,
// areas and volumes, refinement of triangle lists, the rejection of open or inconsistently
// oriented surfaces, and the beta weights of eq. (17).
#include "boundary_mesh_3d.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "input_error.hpp"
#include "surface_shapes_3d.hpp"

namespace sluice {
namespace {

constexpr double kPi = std::numbers::pi;

BoundaryMesh3D mesh_of(const TriangleSurface3D& s, double dr) {
  return build_boundary_mesh_3d(std::vector{s}, dr, "s.toml");
}

// The volume enclosed, by the divergence theorem with the stored (into the fluid) normals: minus
// the volume for a surface enclosing its fluid.
double signed_volume(const BoundaryMesh3D& m) {
  double six = 0.0;
  for (std::size_t t = 0; t < m.n_triangles(); ++t) {
    const auto c = m.corners(t);
    six += c[0].dot(c[1].cross(c[2]));
  }
  return six / 6.0;
}

TEST(BoundaryMesh3D, ABoxHasNormalsIntoTheFluidOnEitherSide) {
  const Vec3 lo(0, 0, 0), hi(1, 0.5, 0.3), centre = 0.5 * (lo + hi);
  for (const FluidSide side : {FluidSide::inside, FluidSide::outside}) {
    const auto m = mesh_of(box_surface("b", lo, hi, 0.1, side), 0.1);
    EXPECT_EQ(m.n_triangles(), 2u * 2 * (10 * 5 + 5 * 3 + 10 * 3));
    const double into = side == FluidSide::inside ? 1.0 : -1.0;
    for (std::size_t t = 0; t < m.n_triangles(); ++t) {
      EXPECT_GT(into * m.triangle_normal[t].dot(centre - m.centroid(t)), 0.0);
      EXPECT_NEAR(m.triangle_area[t], 0.005, 1e-15);
    }
    EXPECT_NEAR(signed_volume(m), -into * 0.15, 1e-14);
  }
}

TEST(BoundaryMesh3D, SolidAnglesAreasAndVolumesOfBoxVertices) {
  const double dr = 0.1;
  const int n = 10;
  const auto m = mesh_of(box_surface("b", Vec3::Zero(), Vec3::Ones(), dr, FluidSide::inside), dr);
  double area = 0.0, volume = 0.0;
  for (std::size_t v = 0; v < m.n_vertices(); ++v) {
    const int n_on = (m.vertex[v].array() == 0.0 || m.vertex[v].array() == 1.0).count();
    const double omega = n_on == 3 ? kPi / 2 : (n_on == 2 ? kPi : 2 * kPi);
    EXPECT_NEAR(m.vertex_solid_angle[v], omega, 1e-13) << m.vertex[v].transpose();
    EXPECT_NEAR(m.vertex_volume[v], omega / (4 * kPi) * dr * dr * dr, 1e-17);
    area += m.vertex_area[v];
    volume += m.vertex_volume[v];
  }
  EXPECT_NEAR(area, 6.0, 1e-12);
  // With the (n - 1)^3 lattice points dr or more inside, the vertices complete the cube's volume.
  EXPECT_NEAR(volume + std::pow(n - 1, 3) * dr * dr * dr, 1.0, 1e-12);
}

TEST(BoundaryMesh3D, SolidAnglesOfAReentrantCornerAndAnImmersedBox) {
  // Fluid outside a box: a convex corner of the solid is a re-entrant one of the fluid.
  const auto m =
      mesh_of(box_surface("solid", Vec3::Zero(), Vec3::Ones(), 0.5, FluidSide::outside), 0.5);
  for (std::size_t v = 0; v < m.n_vertices(); ++v) {
    const int n_on = (m.vertex[v].array() == 0.0 || m.vertex[v].array() == 1.0).count();
    const double omega = 4 * kPi - (n_on == 3 ? kPi / 2 : (n_on == 2 ? kPi : 2 * kPi));
    EXPECT_NEAR(m.vertex_solid_angle[v], omega, 1e-13);
  }
}

TEST(BoundaryMesh3D, AFacetedCylinderIsClosedAndEnclosesItsPolygonalVolume) {
  const int n = 16;
  const double R = 0.5, L = 2.0;
  const auto m = mesh_of(
      cylinder_surface("pipe", Vec3(1, 2, 3), Vec3(0, L, 0), R, n, 0.1, FluidSide::inside), 0.1);
  EXPECT_NEAR(signed_volume(m), -0.5 * n * R * R * std::sin(2 * kPi / n) * L, 1e-12);
  // Convex everywhere: no vertex sees more than a flat wall's 2 pi, the cap vertices exactly that.
  double max_omega = 0.0;
  for (std::size_t v = 0; v < m.n_vertices(); ++v)
    max_omega = std::max(max_omega, m.vertex_solid_angle[v]);
  EXPECT_NEAR(max_omega, 2 * kPi, 1e-12);
  const Vec3 axis = Vec3::UnitY();
  for (std::size_t t = 0; t < m.n_triangles(); ++t) {
    const Vec3 c = m.centroid(t) - Vec3(1, 2, 3);
    const Vec3 radial = c - c.dot(axis) * axis;
    const bool cap = std::abs(m.triangle_normal[t].dot(axis)) > 0.5;
    const Vec3 into = cap ? Vec3((c.dot(axis) < 1.0 ? 1.0 : -1.0) * axis) : Vec3(-radial);
    EXPECT_GT(m.triangle_normal[t].dot(into), 0.0);
  }
}

TriangleSurface3D tetrahedron() {
  return {"tet",
          {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
          {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}},
          FluidSide::inside};
}

TEST(BoundaryMesh3D, RefinementKeepsTheSurfaceClosedAndItsArea) {
  const auto coarse = mesh_of(tetrahedron(), 1.5);
  const auto fine = mesh_of(refine_surface(tetrahedron(), 0.1), 0.1);
  EXPECT_EQ(coarse.n_triangles(), 4u);
  EXPECT_EQ(fine.n_triangles(), 4u * 15 * 15);          // ceil(sqrt(2) / 0.1) = 15
  EXPECT_EQ(fine.n_vertices(), 2u + 4u * 15 * 15 / 2);  // Euler: V - E + F = 2, E = 3F/2
  double a_coarse = 0.0, a_fine = 0.0;
  for (const double a : coarse.triangle_area) a_coarse += a;
  for (const double a : fine.triangle_area) a_fine += a;
  EXPECT_NEAR(a_fine, a_coarse, 1e-12);
  EXPECT_NEAR(signed_volume(fine), -1.0 / 6.0, 1e-13);
}

void expect_rejected(const TriangleSurface3D& s, const std::string& part) {
  try {
    mesh_of(s, 0.1);
    FAIL() << "accepted a bad surface; expected: " << part;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("s.toml: surface 'tet'"), std::string::npos) << e.what();
  }
}

TEST(BoundaryMesh3D, RejectsOpenInconsistentDegenerateAndBadlyIndexedSurfaces) {
  auto open = tetrahedron();
  open.triangle.pop_back();
  expect_rejected(open, "is not closed");
  auto flipped = tetrahedron();
  std::swap(flipped.triangle[3][1], flipped.triangle[3][2]);
  expect_rejected(flipped, "the same way");
  auto degenerate = tetrahedron();
  degenerate.vertex[3] = {0.5, 0.0, 0.0};  // on the edge 0-1: triangle {0, 1, 3} has no area
  expect_rejected(degenerate, "degenerate");
  auto bad_index = tetrahedron();
  bad_index.triangle[0][2] = 7;
  expect_rejected(bad_index, "vertex index 7");
}

TEST(BoundaryMesh3D, BetaWeightsAreBarycentricAndClippedToTheTriangle) {
  const Vec3 v0(0, 0, 0), v1(2, 0, 0), v2(0, 1, 1);
  const Vec3 n = (v1 - v0).cross(v2 - v0).normalized();
  auto b = beta_weights_3d((v0 + v1 + v2) / 3 + 0.3 * n, v0, v1, v2);
  for (const double x : b) EXPECT_NEAR(x, 1.0 / 3.0, 1e-15);
  b = beta_weights_3d(v1 - 0.2 * n, v0, v1, v2);
  EXPECT_NEAR(b[1], 1.0, 1e-15);
  // Inside: linear reproduction, sum beta_i v_i = the projection (eq. 17 is barycentric).
  const Vec3 p = 0.2 * v0 + 0.5 * v1 + 0.3 * v2;
  b = beta_weights_3d(p + 0.7 * n, v0, v1, v2);
  EXPECT_NEAR((b[0] * v0 + b[1] * v1 + b[2] * v2 - p).norm(), 0.0, 1e-15);
  // Outside beyond the edge v0-v1: moved onto it, v2 gets nothing.
  b = beta_weights_3d(Vec3(0.5, -1.0, 0.0), v0, v1, v2);
  EXPECT_NEAR(b[0], 0.75, 1e-15);
  EXPECT_NEAR(b[1], 0.25, 1e-15);
  EXPECT_EQ(b[2], 0.0);
}

}  // namespace
}  // namespace sluice
