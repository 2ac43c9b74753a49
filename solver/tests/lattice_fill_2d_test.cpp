// Lattice filling: counts, clipping to the boundaries, distance to walls, reversed loops.
#include "lattice_fill_2d.hpp"

#include <gtest/gtest.h>

#include "input_error.hpp"
#include "neighbour_list.hpp"

namespace sluice {
namespace {

BoundaryMesh2D box_mesh(double dr, bool reversed = false) {
  std::vector<Vec2> pts = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  if (reversed) std::reverse(pts.begin(), pts.end());
  return build_boundary_mesh_2d(std::vector<PolylineSpec>{{"walls", pts, true, BoundaryKind::wall, true, {}, {}, {}}}, dr, "s.toml");
}

const std::vector<FluidRegionSpec> kUnitBox = {{"water", {{0, 0}, {1, 0}, {1, 1}, {0, 1}}}};

TEST(LatticeFill2D, FillsTheInteriorOfABox) {
  const auto pts = fill_fluid_2d(kUnitBox, box_mesh(0.1), 0.1, {}, "s.toml");
  EXPECT_EQ(pts.size(), 81u);
}

TEST(LatticeFill2D, ClipsARegionLargerThanTheWallsAndKeepsHalfDrFromInclinedWalls) {
  const double dr = 0.05;
  const std::vector<Vec2> tri = {{0, 0}, {1, 0}, {0, 0.7}};
  const auto mesh = build_boundary_mesh_2d(std::vector<PolylineSpec>{{"t", tri, true, BoundaryKind::wall, true, {}, {}, {}}}, dr, "s");
  const std::vector<FluidRegionSpec> big = {{"w", {{-1, -1}, {2, -1}, {2, 2}, {-1, 2}}}};
  const auto pts = fill_fluid_2d(big, mesh, dr, {}, "s");
  ASSERT_FALSE(pts.empty());
  for (const auto& p : pts) {
    EXPECT_GT(p.x(), 0.0);
    EXPECT_GT(p.y(), 0.0);
    EXPECT_LT(p.x() / 1.0 + p.y() / 0.7, 1.0);
    for (std::size_t s = 0; s < mesh.n_segments(); ++s) {
      EXPECT_GE(distance_to_segment(p, mesh.segment_start(s), mesh.segment_end(s)), 0.5 * dr * (1 - 1e-9));
    }
  }
  // Free particles plus the vertices' wall strip hold the triangle's area: the dr/2 threshold
  // makes the lattice's random offset from an inclined wall cancel on average (2% here).
  double vertex_volume = 0.0;
  for (double v : mesh.vertex_volume) vertex_volume += v;
  EXPECT_NEAR(pts.size() * dr * dr + vertex_volume, 0.35, 0.35 * 0.02);
}

TEST(LatticeFill2D, RejectsAReversedLoop) {
  try {
    fill_fluid_2d(kUnitBox, box_mesh(0.1, true), 0.1, {}, "s.toml");
    FAIL() << "a clockwise outer loop must be rejected";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("s.toml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("'walls'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("clockwise"), std::string::npos);
  }
}

TEST(LatticeFill2D, PerturbationStaysWithinItsBound) {
  LatticeOptions options;
  options.perturbation = 0.2;
  const auto regular = fill_fluid_2d(kUnitBox, box_mesh(0.1), 0.1, {}, "s");
  const auto moved = fill_fluid_2d(kUnitBox, box_mesh(0.1), 0.1, options, "s");
  ASSERT_EQ(regular.size(), moved.size());
  double max_shift = 0.0;
  for (std::size_t i = 0; i < moved.size(); ++i) max_shift = std::max(max_shift, (moved[i] - regular[i]).cwiseAbs().maxCoeff());
  EXPECT_LE(max_shift, 0.2 * 0.1);
  EXPECT_GT(max_shift, 0.1 * 0.1);
  options.perturbation = 0.3;
  EXPECT_THROW(fill_fluid_2d(kUnitBox, box_mesh(0.1), 0.1, options, "s"), InputError);
}


// A region partly outside the walls is trimmed with a warning that counts the points dropped; one
// wholly outside them (inside the boundaries' box) is refused, naming it.
TEST(LatticeFill2D, ARegionOutsideTheWallsIsCountedOrRefused) {
  const double dr = 0.1;
  const std::vector<Vec2> tri = {{0, 0}, {1, 0}, {0, 1}};
  const auto mesh = build_boundary_mesh_2d(std::vector<PolylineSpec>{{"t", tri, true, BoundaryKind::wall, true, {}, {}, {}}}, dr, "s.toml");
  std::vector<std::string> warnings;
  const auto pts = fill_fluid_2d(kUnitBox, mesh, dr, {}, "s.toml", {}, &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  // Lattice points of the unit box not within dr/2 of a wall: those inside the triangle are kept,
  // the others (x + y > 1 + dr/(2 cos 45)) are dropped and counted.
  std::size_t outside = 0;
  for (int i = 0; i <= 10; ++i) {
    for (int j = 0; j <= 10; ++j) {
      const Vec2 p(i * dr, j * dr);
      bool near = false;
      for (std::size_t s = 0; s < mesh.n_segments(); ++s) {
        near = near || distance_to_segment(p, mesh.segment_start(s), mesh.segment_end(s)) < 0.5 * dr * (1 - 1e-9);
      }
      if (!near && p.x() + p.y() > 1.0) ++outside;
    }
  }
  EXPECT_NE(warnings[0].find("s.toml: fluid region 'water': " + std::to_string(outside) + " of its " +
                             std::to_string(outside + pts.size()) + " lattice points ("),
            std::string::npos)
      << warnings[0] << " (" << outside << " outside, " << pts.size() << " kept)";
  EXPECT_TRUE(fill_fluid_2d(std::vector<FluidRegionSpec>{{"w", {{0.1, 0.1}, {0.3, 0.1}, {0.1, 0.3}}}}, mesh, dr, {},
                            "s.toml", {}, &warnings).size() > 0);
  EXPECT_EQ(warnings.size(), 1u);  // a region inside the walls: no warning
  try {
    fill_fluid_2d(std::vector<FluidRegionSpec>{{"w", {{0.1, 0.1}, {0.3, 0.1}, {0.1, 0.3}}},
                                               {"corner", {{0.7, 0.7}, {1.0, 0.7}, {1.0, 1.0}, {0.7, 1.0}}}},
                  mesh, dr, {}, "s.toml");
    FAIL() << "a region outside the walls was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("s.toml: fluid region 'corner' lies outside the boundaries: all 16 of its "
                                         "lattice points at dr = 0.1"),
              std::string::npos)
        << e.what();
  }
}

// The probes' inside test: a box with a square solid in it (listed clockwise). Inside the fluid,
// on a wall (within on_wall of a segment, also the solid's), outside the walls, inside the solid.
TEST(LatticeFill2D, InFluidDomainRefusesPointsOutsideTheWallsAndInsideASolid) {
  const double dr = 0.05;
  const std::vector<Vec2> outer = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const std::vector<Vec2> solid = {{0.4, 0.4}, {0.4, 0.6}, {0.6, 0.6}, {0.6, 0.4}};  // clockwise
  const auto mesh = build_boundary_mesh_2d(
      std::vector<PolylineSpec>{{"walls", outer, true, BoundaryKind::wall, true, {}, {}, {}},
                                {"block", solid, true, BoundaryKind::wall, true, {}, {}, {}}},
      dr, "s.toml");
  const double on_wall = 0.5 * dr;
  EXPECT_TRUE(in_fluid_domain_2d(mesh, {0.2, 0.2}, on_wall));
  EXPECT_TRUE(in_fluid_domain_2d(mesh, {0.5, 0.8}, on_wall));   // above the solid
  EXPECT_TRUE(in_fluid_domain_2d(mesh, {0.0, 0.5}, on_wall));   // on the left wall
  EXPECT_TRUE(in_fluid_domain_2d(mesh, {1.02, 0.5}, on_wall));  // 0.4 dr beyond the right wall
  EXPECT_TRUE(in_fluid_domain_2d(mesh, {0.5, 0.42}, on_wall));  // 0.4 dr inside the solid
  EXPECT_FALSE(in_fluid_domain_2d(mesh, {1.03, 0.5}, on_wall));  // 0.6 dr beyond the wall
  EXPECT_FALSE(in_fluid_domain_2d(mesh, {-0.5, 0.5}, on_wall));
  EXPECT_FALSE(in_fluid_domain_2d(mesh, {0.5, 1.5}, on_wall));
  EXPECT_FALSE(in_fluid_domain_2d(mesh, {0.5, 0.5}, on_wall));   // in the solid
  EXPECT_FALSE(in_fluid_domain_2d(mesh, {0.45, 0.55}, on_wall));
  // The sloping wall of a tank: outside it within the tank's box.
  const std::vector<Vec2> tank = {{0, 0}, {1, 0}, {1.2, 0.8}, {0, 0.8}};
  const auto sloped = build_boundary_mesh_2d(
      std::vector<PolylineSpec>{{"tank", tank, true, BoundaryKind::wall, true, {}, {}, {}}}, 0.1, "s.toml");
  EXPECT_TRUE(in_fluid_domain_2d(sloped, {1.0, 0.1}, 0.05));
  EXPECT_TRUE(in_fluid_domain_2d(sloped, {1.04, 0.1}, 0.05));  // 0.015 from the slope
  EXPECT_FALSE(in_fluid_domain_2d(sloped, {1.15, 0.1}, 0.05));
}

}  // namespace
}  // namespace sluice
