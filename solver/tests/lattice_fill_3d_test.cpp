// Lattice filling of regions bounded by closed triangle surfaces: exact counts for a cube and a
// cube with an immersed solid (lattice points level with every vertex and edge), and a faceted
// cylinder's count within the bound of its inner parallel body.
#include "lattice_fill_3d.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "surface_shapes_3d.hpp"

namespace sluice {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(LatticeFill3D, WindingNumberIsOneInsideZeroOutsideAndMinusOneInASolid) {
  const std::vector<TriangleSurface3D> s = {
      box_surface("tank", Vec3::Zero(), Vec3::Ones(), 0.25, FluidSide::inside),
      box_surface("rock", Vec3::Constant(0.25), Vec3::Constant(0.5), 0.25, FluidSide::outside)};
  const auto m = build_boundary_mesh_3d(s, 0.25, "s");
  EXPECT_NEAR(winding_number_3d(m, Vec3(0.75, 0.75, 0.75)), 1.0, 1e-12);
  EXPECT_NEAR(winding_number_3d(m, Vec3(0.3, 0.4, 0.45)), 0.0, 1e-12);
  EXPECT_NEAR(winding_number_3d(m, Vec3(1.5, 0.5, 0.5)), 0.0, 1e-12);
  // Level with an edge and a vertex of the rock, on the lines that a ray-parity test would graze.
  EXPECT_NEAR(winding_number_3d(m, Vec3(0.25, 0.25, 0.75)), 1.0, 1e-12);
  EXPECT_NEAR(winding_number_3d(m, Vec3(0.1, 0.25, 0.25)), 1.0, 1e-12);
}

TEST(LatticeFill3D, FillsACubeAndLeavesOutAnImmersedSolid) {
  const double dr = 0.1;
  const auto tank = box_surface("tank", Vec3::Zero(), Vec3::Ones(), dr, FluidSide::inside);
  EXPECT_EQ(
      fill_fluid_3d(build_boundary_mesh_3d(std::vector{tank}, dr, "s"), dr, Vec3::Zero()).size(),
      729u);
  // The solid [0.3, 0.7]^3 holds 5^3 lattice points on or in it; the next ones are dr away.
  const std::vector<TriangleSurface3D> both = {
      tank, box_surface("rock", Vec3::Constant(0.3), Vec3::Constant(0.7), dr, FluidSide::outside)};
  const auto pts = fill_fluid_3d(build_boundary_mesh_3d(both, dr, "s"), dr, Vec3::Zero());
  EXPECT_EQ(pts.size(), 729u - 125u);
  // Clipped to a water column z <= 0.45: 4 layers.
  const auto column = fill_fluid_3d(build_boundary_mesh_3d(std::vector{tank}, dr, "s"), dr,
                                    Vec3::Zero(), LatticeBox3D{Vec3::Zero(), Vec3(1, 1, 0.45)});
  EXPECT_EQ(column.size(), 4u * 81u);
}

TEST(LatticeFill3D, FacetedCylinderCountIsWithinTheBoundOfItsInnerParallelBody) {
  // Kept: lattice points dr/2 or more inside, i.e. in the inner parallel body K of the faceted
  // cylinder, a prism with apothem a = R cos(pi/n) - dr/2 and height L - dr. The cubes of side dr
  // about the kept points lie within r = sqrt(3) dr / 2 of K and cover K less its r-shell, so by
  // Steiner's formula |N dr^3 - V(K)| <= S r + M r^2 + (4 pi / 3) r^3, with S the area of K and M
  // its integrated mean curvature (pi (L - dr) from the axial edges plus pi/2 times the perimeter
  // from the two rims).
  const double R = 0.5, L = 1.0, dr = 0.05;
  const int n = 48;
  const auto m =
      build_boundary_mesh_3d(std::vector{cylinder_surface("pipe", Vec3(0, 0, 0), Vec3(0, 0, L), R,
                                                          n, dr, FluidSide::inside)},
                             dr, "s");
  const auto pts = fill_fluid_3d(m, dr, Vec3(0.013, -0.007, 0.0));
  const double a = R * std::cos(kPi / n) - 0.5 * dr, height = L - dr;
  const double perimeter = 2 * n * a * std::tan(kPi / n), area = n * a * a * std::tan(kPi / n);
  const double V = area * height, S = 2 * area + perimeter * height,
               M = kPi * height + 0.5 * kPi * perimeter;
  const double r = std::sqrt(3.0) * dr / 2;
  const double bound = S * r + M * r * r + 4 * kPi / 3 * r * r * r;
  const double measured = static_cast<double>(pts.size()) * dr * dr * dr;
  EXPECT_LT(std::abs(measured - V), bound) << "N = " << pts.size() << ", V(K) = " << V;
  // Every kept point is inside and dr/2 from the walls.
  for (const Vec3& p : pts) {
    for (int k = 0; k < n; ++k) {
      const double mid = 2 * kPi * (k + 0.5) / n;
      EXPECT_LE(p.x() * std::cos(mid) + p.y() * std::sin(mid),
                R * std::cos(kPi / n) - 0.5 * dr + 1e-12);
    }
    EXPECT_GE(p.z(), 0.5 * dr);
    EXPECT_LE(p.z(), L - 0.5 * dr);
  }
  RecordProperty("relative_volume_error", std::to_string((measured - V) / V));
}

}  // namespace
}  // namespace sluice
