// 3-D gamma_a (eq. 6) and grad gamma_as (eq. 7) against independent quadratures near the face, edge
// and corner of a cube, in a faceted cylinder and along the sharp edge of a 30 degree wedge; the
// vertex values Omega_v / 4 pi; the error of gamma's edge quadrature; and eq. (8), grad gamma_a =
// sum_s grad gamma_as, against finite differences of gamma_a.
#include "gamma_3d.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "quadrature_3d.hpp"
#include "surface_shapes_3d.hpp"

namespace sluice {
namespace {

constexpr double kPi = std::numbers::pi;
const double h = 0.1;
const double dr = 0.1;

std::vector<int> all_triangles(const BoundaryMesh3D& m) {
  std::vector<int> t(m.n_triangles());
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = static_cast<int>(i);
  return t;
}

BoundaryMesh3D mesh_of(const TriangleSurface3D& s) {
  return build_boundary_mesh_3d(std::vector{s}, dr, "test");
}

BoundaryMesh3D unit_cube() {
  return mesh_of(box_surface("cube", Vec3::Zero(), Vec3::Ones(), dr, FluidSide::inside));
}

std::vector<test::Plane> cube_planes() {
  std::vector<test::Plane> p;
  for (int d = 0; d < 3; ++d) {
    p.push_back({Vec3::Zero(), Vec3::Unit(d)});
    p.push_back({Vec3::Ones(), -Vec3::Unit(d)});
  }
  return p;
}

// The 30 degree wedge: the triangle (0,0), (1,0), (cos 30, sin 30) extruded over z in [0, 1],
// given as a list of 8 triangles (in no particular orientation) and refined to dr.
const Vec3 kWedgeTip(std::cos(kPi / 6), std::sin(kPi / 6), 0.0);
BoundaryMesh3D wedge() {
  TriangleSurface3D s{"wedge", {}, {}, FluidSide::inside};
  for (const double z : {0.0, 1.0}) {
    s.vertex.push_back({0, 0, z});
    s.vertex.push_back({1, 0, z});
    s.vertex.push_back({kWedgeTip.x(), kWedgeTip.y(), z});
  }
  s.triangle = {{0, 2, 1}, {3, 4, 5}, {0, 1, 4}, {0, 4, 3},
                {1, 2, 5}, {1, 5, 4}, {2, 0, 3}, {2, 3, 5}};
  return mesh_of(refine_surface(s, dr));
}
std::vector<test::Plane> wedge_planes() {
  const Vec3 far_edge = kWedgeTip - Vec3(1, 0, 0);
  return {{Vec3::Zero(), Vec3::UnitY()},
          {Vec3::Zero(), Vec3(std::sin(kPi / 6), -std::cos(kPi / 6), 0)},
          {Vec3(1, 0, 0), Vec3(-far_edge.y(), far_edge.x(), 0).normalized()},
          {Vec3::Zero(), Vec3::UnitZ()},
          {Vec3::UnitZ(), -Vec3::UnitZ()}};
}

// Faceted cylinder of radius 0.5 about the z axis, z in [0, 1], 24 facets.
const int kFacets = 24;
BoundaryMesh3D cylinder() {
  return mesh_of(
      cylinder_surface("pipe", Vec3::Zero(), Vec3::UnitZ(), 0.5, kFacets, dr, FluidSide::inside));
}
std::vector<test::Plane> cylinder_planes() {
  std::vector<test::Plane> p = {{Vec3::Zero(), Vec3::UnitZ()}, {Vec3::UnitZ(), -Vec3::UnitZ()}};
  for (int k = 0; k < kFacets; ++k) {
    const double phi = 2 * kPi * k / kFacets, mid = 2 * kPi * (k + 0.5) / kFacets;
    p.push_back(
        {0.5 * Vec3(std::cos(phi), std::sin(phi), 0), -Vec3(std::cos(mid), std::sin(mid), 0)});
  }
  return p;
}

bool inside(const Vec3& x, const std::vector<test::Plane>& planes, double margin) {
  for (const auto& p : planes) {
    if (p.normal.dot(x - p.point) < margin) return false;
  }
  return true;
}

// Random points of the solid within 2h of `at` and at least 0.01 h from its walls.
std::vector<Vec3> points_near(const Vec3& at, const std::vector<test::Plane>& planes, int n,
                              unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-2.0 * h, 2.0 * h);
  std::vector<Vec3> out;
  while (static_cast<int>(out.size()) < n) {
    const Vec3 x = at + Vec3(u(rng), u(rng), u(rng));
    if (inside(x, planes, 0.01 * h)) out.push_back(x);
  }
  return out;
}

// |grad gamma_as| of every triangle against the quadrature of w over it: 1e-6 relative to the
// largest contribution. The reference's own error is far below that: it changes by less than
// 1e-9 (relative) from 24^2 to 48^2 sub-triangles (ReferenceTriangleQuadratureIsConverged).
void expect_gradients_match(const BoundaryMesh3D& m, const std::vector<Vec3>& points) {
  for (const Vec3& x : points) {
    std::vector<double> closed, reference;
    for (std::size_t t = 0; t < m.n_triangles(); ++t) {
      const auto c = m.corners(t);
      if (distance_to_triangle(x, c[0], c[1], c[2]) >= 2 * h) continue;
      const Vec3 g = triangle_grad_gamma_3d(x, c[0], c[1], c[2], h);
      EXPECT_LT((g - g.dot(m.triangle_normal[t]) * m.triangle_normal[t]).norm(), 1e-12 / h);
      closed.push_back(g.dot(m.triangle_normal[t]));
      reference.push_back(test::reference_triangle_integral(x, c[0], c[1], c[2], h));
    }
    ASSERT_FALSE(closed.empty());
    const double scale = *std::max_element(reference.begin(), reference.end());
    for (std::size_t k = 0; k < closed.size(); ++k) {
      EXPECT_NEAR(closed[k], reference[k], 1e-6 * scale)
          << "at " << x.transpose() << ", triangle " << k;
    }
  }
}

TEST(Gamma3D, ReferenceTriangleQuadratureIsConverged) {
  const Vec3 A(0, 0, 0), B(0.1, 0, 0), C(0, 0.1, 0);
  for (const Vec3& x : {Vec3(0.03, 0.02, 0.004), Vec3(-0.05, 0.12, 0.03), Vec3(0.1, 0.1, 0.15)}) {
    const double coarse = test::reference_triangle_integral(x, A, B, C, h, 24);
    const double fine = test::reference_triangle_integral(x, A, B, C, h, 48);
    EXPECT_NEAR(coarse, fine, 1e-9 * std::abs(fine)) << x.transpose();
  }
}

TEST(Gamma3D, GradGammaMatchesTriangleQuadratureNearAFaceAnEdgeAndACornerOfACube) {
  const auto m = unit_cube();
  for (const Vec3& at :
       {Vec3(0.5, 0.5, 0.0), Vec3(0.5, 0.0, 0.0), Vec3(0.0, 0.0, 0.0), Vec3(1.0, 1.0, 1.0)}) {
    expect_gradients_match(m, points_near(at, cube_planes(), 8, 3));
  }
}

TEST(Gamma3D, GradGammaMatchesTriangleQuadratureInACylinderAndAThirtyDegreeWedge) {
  expect_gradients_match(cylinder(), points_near(Vec3(0.5, 0.0, 0.05), cylinder_planes(), 8, 5));
  expect_gradients_match(wedge(), points_near(Vec3(0.0, 0.0, 0.5), wedge_planes(), 8, 7));
}

TEST(Gamma3D, OneInTheBulkHalfAtAFlatWallAQuarterOnAnEdgeAnEighthAtACubeCorner) {
  const auto m = unit_cube();
  const auto all = all_triangles(m);
  EXPECT_DOUBLE_EQ(gamma_free_3d(Vec3(0.5, 0.5, 0.5), m, all, h), 1.0);
  EXPECT_NEAR(gamma_free_3d(Vec3(0.53, 0.47, 1e-12), m, all, h), 0.5, 1e-10);
  // On the wall itself: inside a triangle, and on the diagonal shared by two.
  EXPECT_NEAR(gamma_free_3d(Vec3(0.53, 0.52, 0.0), m, all, h), 0.5, 1e-12);
  EXPECT_NEAR(gamma_free_3d(Vec3(0.55, 0.55, 0.0), m, all, h), 0.5, 1e-12);
  // Vertices with no other wall within 2h: the centre of a face, the middle of an edge, a corner.
  for (const auto& [x, expected] :
       {std::pair(Vec3(0.5, 0.5, 0.0), 0.5), std::pair(Vec3(0.5, 0.0, 0.0), 0.25),
        std::pair(Vec3(0.0, 0.0, 0.0), 0.125), std::pair(Vec3(1.0, 1.0, 1.0), 0.125)}) {
    int v = -1;
    for (std::size_t k = 0; k < m.n_vertices(); ++k) {
      if ((m.vertex[k] - x).norm() < 1e-12) v = static_cast<int>(k);
    }
    ASSERT_GE(v, 0);
    EXPECT_NEAR(m.vertex_solid_angle[v] / (4 * kPi), expected, 1e-14) << x.transpose();
    EXPECT_NEAR(gamma_vertex_3d(v, m, all, h), expected, 1e-12) << x.transpose();
    EXPECT_NEAR(gamma_free_3d(m.vertex[v], m, all, h), expected, 1e-12) << x.transpose();
  }
  // A free particle approaching the corner along the diagonal tends to 1/8.
  EXPECT_NEAR(gamma_free_3d(Vec3::Constant(1e-9), m, all, h), 0.125, 1e-8);
  // The wedge's sharp edge: Omega = 2 x 30 degrees, gamma = 1/12.
  const auto w = wedge();
  for (std::size_t v = 0; v < w.n_vertices(); ++v) {
    const Vec3& x = w.vertex[v];
    if (std::hypot(x.x(), x.y()) > 1e-12 || x.z() < 2 * h || x.z() > 1 - 2 * h)
      continue;  // no cap within 2h
    EXPECT_NEAR(gamma_vertex_3d(static_cast<int>(v), w, all_triangles(w), h), 1.0 / 12.0, 1e-12);
  }
}

// gamma against the flux quadrature of the whole surface: 1e-9 (the reference changes by less
// than 1e-11 from 24^2 to 48^2 sub-triangles, ReferenceSurfaceQuadratureIsConverged).
void expect_gamma_matches(const BoundaryMesh3D& m, const std::vector<Vec3>& points) {
  const auto all = all_triangles(m);
  for (const Vec3& x : points) {
    EXPECT_NEAR(gamma_free_3d(x, m, all, h), test::reference_surface_gamma(x, m, h), 1e-9)
        << x.transpose();
  }
}

TEST(Gamma3D, ReferenceSurfaceQuadratureIsConvergedAndAgreesWithTheVolumeIntegral) {
  const auto m = unit_cube();
  const Vec3 x(0.03, 0.05, 0.002);
  const double coarse = test::reference_surface_gamma(x, m, h, 24),
               fine = test::reference_surface_gamma(x, m, h, 48);
  EXPECT_NEAR(coarse, fine, 1e-11);
  // The volume integral of eq. (6) itself, in spherical coordinates: its adaptive rule converges
  // slowly across the kinks of the exit distance (1.4e-8 off at a tolerance of 1e-11, in 12 s),
  // so it is asked for 1e-9 and held to 1e-7.
  EXPECT_NEAR(fine, test::reference_convex_gamma(x, cube_planes(), h, 1e-9), 1e-7);
}

TEST(Gamma3D, MatchesQuadratureNearAFaceAnEdgeAndACornerOfACube) {
  const auto m = unit_cube();
  for (const Vec3& at : {Vec3(0.5, 0.5, 0.0), Vec3(0.5, 0.0, 0.0), Vec3(0.0, 0.0, 0.0)}) {
    expect_gamma_matches(m, points_near(at, cube_planes(), 6, 11));
  }
}

TEST(Gamma3D, MatchesQuadratureInACylinderAndAThirtyDegreeWedge) {
  expect_gamma_matches(cylinder(), points_near(Vec3(0.5, 0.0, 1.0), cylinder_planes(), 6, 13));
  expect_gamma_matches(wedge(), points_near(Vec3(0.0, 0.0, 0.5), wedge_planes(), 6, 17));
}

TEST(Gamma3D, EdgeQuadratureOfGammaIsConvergedToRoundOff) {
  // Doubling the Gauss points changes gamma_as by less than 1e-13, down to 1e-9 h from the plane.
  const Vec3 A(0, 0, 0), B(0.1, 0, 0), C(0, 0.1, 0);
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> u(-0.1, 0.2);
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    const double z = std::pow(10.0, -9.0 + 8.0 * (k % 9) / 8.0) * (k % 2 ? 1.0 : 0.2);
    const Vec3 x(u(rng), u(rng), z);
    const double standard = triangle_gamma_3d(x, A, B, C, h);
    const double doubled = triangle_gamma_3d(x, A, B, C, h, 2 * kGamma3DGaussPoints);
    worst = std::max(worst, std::abs(standard - doubled));
  }
  EXPECT_LT(worst, 1e-13);
}

TEST(Gamma3D, GradientOfGammaIsTheSumOfTriangleGradients) {
  // Eq. (8) on the continuous level: central differences of gamma_a (step 1e-4 h: truncation
  // ~1e-8 h^-2 times gamma''' and round-off 1e-12) against sum_s grad gamma_as.
  for (const auto& [m, planes, at] :
       {std::tuple(unit_cube(), cube_planes(), Vec3(0.0, 0.0, 0.0)),
        std::tuple(wedge(), wedge_planes(), Vec3(0.0, 0.0, 0.5)),
        std::tuple(cylinder(), cylinder_planes(), Vec3(0.5, 0.0, 0.0))}) {
    const auto all = all_triangles(m);
    for (const Vec3& x : points_near(at, planes, 10, 23)) {
      const Vec3 g = grad_gamma_3d(x, m, all, h);
      Vec3 fd;
      const double step = 1e-4 * h;
      for (int d = 0; d < 3; ++d) {
        fd[d] = (gamma_free_3d(x + step * Vec3::Unit(d), m, all, h) -
                 gamma_free_3d(x - step * Vec3::Unit(d), m, all, h)) /
                (2 * step);
      }
      EXPECT_LT((fd - g).norm(), 1e-6 / h)
          << x.transpose() << ": " << g.transpose() << " vs " << fd.transpose();
    }
  }
}

TEST(Gamma3D, TrianglesBeyondTheSupportContributeNothing) {
  const Vec3 A(0, 0, 0), B(1, 0, 0), C(0, 1, 0);
  const Vec3 far(0.3, 0.3, 2.0 * h);
  EXPECT_EQ(triangle_gamma_3d(far, A, B, C, h), 0.0);
  EXPECT_EQ(triangle_grad_gamma_3d(far, A, B, C, h), Vec3::Zero());
  // Under an infinite-looking flat triangle: gamma_as = 1/2 - (1/2 - the half-space integral).
  const Vec3 a(0.3, 0.3, 0.05);
  const double half_space = test::reference_convex_gamma(a, {{Vec3::Zero(), Vec3::UnitZ()}}, h);
  EXPECT_NEAR(1.0 - triangle_gamma_3d(a, A, B, C, h), half_space, 1e-10);
  // There grad gamma_as is the integral of w over the whole plane at height z (in h):
  // (3 / 8h)(1 - z/2)^5 (2 + 5z + 4z^2), the kernel disc no edge cuts.
  const double z = a.z() / h;
  EXPECT_NEAR(triangle_grad_gamma_3d(a, A, B, C, h).z(),
              3.0 / (8.0 * h) * std::pow(1 - z / 2, 5) * (2 + 5 * z + 4 * z * z), 1e-10 / h);
}

}  // namespace
}  // namespace sluice
