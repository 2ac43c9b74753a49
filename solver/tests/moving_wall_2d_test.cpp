// Moving walls (issue 16, item 1): a wall's velocity enters the no-slip terms, its vertices'
// velocities and the wall shear (u_a - u_wall) / dr_as of eqs (20), (21), and leaves the PPE's
// wall terms (eq. 14, the segment part of eq. 10) as they are at rest when it is tangential.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "boundary_mesh_2d.hpp"
#include "input_error.hpp"
#include "lattice_fill_2d.hpp"
#include "open_boundaries_2d.hpp"
#include "ppe_assembly_2d.hpp"
#include "scene.hpp"
#include "usaw_discretisation_2d.hpp"
#include "viscous_term_2d.hpp"

namespace sluice {
namespace {

constexpr double kH = 1.0;      // channel height
constexpr double kWidth = 0.5;  // period in x
constexpr double kDr = 0.05;

// Plates at y = 0 (velocity u_bottom) and y = H (u_top), periodic in x, filled on the lattice
// (rows at dr/2, 3 dr/2, ...).
UsawDiscretisation2D channel(double u_bottom, double u_top) {
  Periodicity<2> periodicity;
  periodicity.periodic[0] = true;
  periodicity.lo = Vec2(0.0, 0.0);
  periodicity.length = Vec2(kWidth, 0.0);
  std::vector<PolylineSpec> walls(2);
  walls[0].name = "bottom";
  walls[0].points = {{0.0, 0.0}, {kWidth, 0.0}};
  walls[0].wall_velocity = Vec2(u_bottom, 0.0);
  walls[1].name = "top";
  walls[1].points = {{kWidth, kH}, {0.0, kH}};
  walls[1].wall_velocity = Vec2(u_top, 0.0);
  const std::vector<FluidRegionSpec> water = {
      {"water", {{0, 0}, {kWidth, 0}, {kWidth, kH}, {0, kH}}}};
  auto mesh = build_boundary_mesh_2d(walls, kDr, "t", periodicity);
  const auto fluid = fill_fluid_2d(water, mesh, kDr, LatticeOptions{}, "t", periodicity);
  return make_usaw_discretisation_2d(std::move(mesh), fluid, kDr, 2.0 * kDr, "t", periodicity);
}

// The free particles carry u(y); the vertex particles keep what the discretisation gave them.
void set_free_velocity(UsawDiscretisation2D& d, auto u_of_y) {
  auto& p = d.particles;
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (p.kind[a] == ParticleKind::free) p.velocity[a] = Vec2(u_of_y(p.position[a].y()), 0.0);
  }
}

TEST(MovingWall2D, VerticesAndSegmentsMoveWithTheirWallAndCornersBetweenTwoVelocitiesRest) {
  // A lid-driven cavity: the lid (1,1) -> (0,1) slides at U = 2 along x, the other three sides
  // rest.
  std::vector<PolylineSpec> walls(2);
  walls[0].name = "sides";
  walls[0].points = {{0.0, 1.0}, {0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}};
  walls[1].name = "lid";
  walls[1].points = {{1.0, 1.0}, {0.0, 1.0}};
  walls[1].wall_velocity = Vec2(2.0, 0.0);
  const auto mesh = build_boundary_mesh_2d(walls, 0.1, "t");
  int moving = 0, corners = 0;
  for (std::size_t v = 0; v < mesh.n_vertices(); ++v) {
    const Vec2 x = mesh.vertex[v];
    const bool on_lid = std::abs(x.y() - 1.0) < 1e-12;
    const bool corner = on_lid && (std::abs(x.x()) < 1e-12 || std::abs(x.x() - 1.0) < 1e-12);
    const Vec2 expected = on_lid && !corner ? Vec2(2.0, 0.0) : Vec2(0.0, 0.0);
    EXPECT_EQ(mesh.vertex_wall_velocity[v], expected) << "vertex at " << x.transpose();
    moving += on_lid && !corner;
    corners += corner;
  }
  EXPECT_EQ(moving, 9);
  EXPECT_EQ(corners, 2);
  for (std::size_t s = 0; s < mesh.n_segments(); ++s) {
    const Vec2 expected = mesh.segment_polyline[s] == 1 ? Vec2(2.0, 0.0) : Vec2(0.0, 0.0);
    EXPECT_EQ(mesh.segment_wall_velocity[s], expected);
  }
  // Two collinear walls of different speeds share the mean at their joint (a plate beside a belt).
  Periodicity<2> periodicity;
  periodicity.periodic[0] = true;
  periodicity.length = Vec2(2.0, 0.0);
  std::vector<PolylineSpec> plates(3);
  plates[0] = {"slow",        {{0.0, 0.0}, {1.0, 0.0}}, false, BoundaryKind::wall, true, {},
               Vec2(1.0, 0.0), {}};
  plates[1] = {"fast",        {{1.0, 0.0}, {2.0, 0.0}}, false, BoundaryKind::wall, true, {},
               Vec2(3.0, 0.0), {}};
  plates[2] = {"top", {{2.0, 1.0}, {0.0, 1.0}}, false, BoundaryKind::wall, true, {}, Vec2::Zero(), {}};
  const auto joint = build_boundary_mesh_2d(plates, 0.1, "t", periodicity);
  for (std::size_t v = 0; v < joint.n_vertices(); ++v) {
    const bool joint_vertex =
        (joint.vertex[v] - Vec2(1.0, 0.0)).norm() < 1e-12 || joint.vertex[v].norm() < 1e-12;
    if (joint_vertex) {
      EXPECT_EQ(joint.vertex_wall_velocity[v], Vec2(2.0, 0.0));
    }
  }
}

TEST(MovingWall2D, TheDiscretisationGivesWallVerticesTheirWallsVelocity) {
  const auto d = channel(0.0, 1.5);
  const auto& p = d.particles;
  int top = 0;
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (p.kind[a] != ParticleKind::vertex) continue;
    const bool on_top = p.position[a].y() > 0.5 * kH;
    EXPECT_EQ(p.velocity[a], on_top ? Vec2(1.5, 0.0) : Vec2(0.0, 0.0));
    top += on_top;
  }
  EXPECT_EQ(top, 10);
}

// Steady Couette flow u = U y / H between a plate at rest and one sliding at U: the wall term of
// eq. (20) sees the moving plate, (du/dn)_as = (u_a - U) / (H - y_a) = -U / H towards the top plate
// (n_s = -e_y) and u_a / y_a = U / H towards the bottom plate, exact wherever the normal distance
// is at least dr (eq. 21 floors it at dr: the first row, at dr/2, sees half of it), and the pair
// sum of a linear field vanishes in the bulk (beyond 2h from the plates) by the lattice's symmetry.
TEST(MovingWall2D, CouetteShearIsExactBeyondOneSpacingAndTheBulkFeelsNoViscousForce) {
  constexpr double kU = 1.0;
  auto d = channel(0.0, kU);
  set_free_velocity(d, [](double y) { return kU * y / kH; });
  const auto& p = d.particles;
  const double h = d.kernel.h();
  int checked_pairs = 0, bulk = 0;
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (p.kind[a] != ParticleKind::free) continue;
    const double y = p.position[a].y();
    for (const int s : d.segment_pairs.of(a)) {
      const double distance = d.r_a_to_segment_start(a, s).dot(d.mesh.segment_normal[s]);
      const Vec2 shear = wall_shear_2d(d, p.velocity, a, s, kDr);
      const bool top = d.mesh.segment_polyline[s] == 1;
      const double exact = top ? -kU / kH : kU / kH;  // du/dn with n into the fluid
      if (distance >= kDr - 1e-12) {
        EXPECT_NEAR(shear.x(), exact, 1e-12) << "y = " << y;
        ++checked_pairs;
      } else {
        EXPECT_NEAR(shear.x(), exact * distance / kDr, 1e-12) << "y = " << y;  // eq. (21)'s floor
      }
      EXPECT_EQ(shear.y(), 0.0);
    }
    if (y > 2.0 * h && y < kH - 2.0 * h) {
      const Vec2 lap = velocity_laplacian_2d(d, p.velocity, a, kDr);
      EXPECT_NEAR(lap.norm(), 0.0, 1e-9 * kU / (kDr * kDr)) << "y = " << y;
      ++bulk;
    }
  }
  EXPECT_GT(checked_pairs, 100);
  EXPECT_GT(bulk, 50);
  // The same field beside a top plate at rest: the wall term there is u_a / (H - y_a) instead.
  auto at_rest = channel(0.0, 0.0);
  set_free_velocity(at_rest, [](double y) { return kU * y / kH; });
  for (std::size_t a = 0; a < at_rest.particles.size(); ++a) {
    if (at_rest.particles.kind[a] != ParticleKind::free) continue;
    for (const int s : at_rest.segment_pairs.of(a)) {
      if (at_rest.mesh.segment_polyline[s] != 1) continue;
      const double distance =
          at_rest.r_a_to_segment_start(a, s).dot(at_rest.mesh.segment_normal[s]);
      const Vec2 shear = wall_shear_2d(at_rest, at_rest.particles.velocity, a, s, kDr);
      EXPECT_NEAR(shear.x(), at_rest.particles.velocity[a].x() / std::max(distance, kDr), 1e-12);
    }
  }
}

// Galilean invariance: the fluid and both plates moving together at U along the plates is the
// channel at rest seen from a moving frame. The viscous term vanishes on every particle, at the
// walls too (pairs with the vertices and the wall shear alike), and the PPE's right-hand side is
// the one at rest: the tangential wall velocity drops out of eq. (14) and of the segment part of
// the divergence (eq. 10), whose grad gamma_as is normal to the wall.
TEST(MovingWall2D, AChannelMovingWithItsWallsIsTheChannelAtRest) {
  constexpr double kU = 3.0, kRho = 1000.0, kDt = 1e-3;
  const Vec2 g(0.8, -9.81);
  auto moving = channel(kU, kU);
  set_free_velocity(moving, [](double) { return kU; });
  auto rest = channel(0.0, 0.0);
  const auto& p = moving.particles;
  ASSERT_EQ(p.size(), rest.particles.size());
  for (std::size_t a = 0; a < p.size(); ++a) {
    ASSERT_EQ(p.position[a], rest.particles.position[a]);
    if (p.kind[a] != ParticleKind::free) continue;
    EXPECT_EQ(velocity_laplacian_2d(moving, p.velocity, a, kDr), Vec2(0.0, 0.0));
  }
  // v~ = u + dt g on every particle, vertices included (their wall velocity plus dt g).
  std::vector<Vec2> predicted_moving(p.size()), predicted_rest(p.size(), kDt * g);
  for (std::size_t a = 0; a < p.size(); ++a) predicted_moving[a] = p.velocity[a] + kDt * g;
  const std::vector<Vec2> no_gradient(p.size(), Vec2::Zero());
  const OpenBoundaries2D open_moving(moving, kRho, g, kDr), open_rest(rest, kRho, g, kDr);
  PressurePoissonSystem a_moving, a_rest;
  assemble_pressure_poisson_2d(moving, open_moving, {}, kRho, kDt, kDr, predicted_moving,
                               no_gradient, a_moving);
  assemble_pressure_poisson_2d(rest, open_rest, {}, kRho, kDt, kDr, predicted_rest, no_gradient,
                               a_rest);
  ASSERT_EQ(a_moving.rhs.size(), a_rest.rhs.size());
  double scale = 0.0;
  for (const double b : a_rest.rhs) scale = std::max(scale, std::abs(b));
  ASSERT_GT(scale, 0.0);
  for (std::size_t a = 0; a < a_rest.rhs.size(); ++a) {
    EXPECT_NEAR(a_moving.rhs[a], a_rest.rhs[a], 1e-9 * scale) << "row " << a;
  }
  EXPECT_EQ(a_moving.matrix.value, a_rest.matrix.value);
}

std::string error_of(const std::string& text) {
  try {
    parse_scene(text, "case.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const std::string kCavity = R"(
[numerics]
dr = 0.1
[[boundary]]
name = "sides"
points = [[0.0, 1.0], [0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]
%SIDES%
[[boundary]]
name = "lid"
points = [[1.0, 1.0], [0.0, 1.0]]
%LID%
[[fluid]]
name = "water"
box = { min = [0, 0], max = [1, 1] }
[operator_check]
field = "linear"
gradient = [1.0, 0.0]
)";

std::string cavity(const std::string& sides, const std::string& lid) {
  std::string text = kCavity;
  text.replace(text.find("%SIDES%"), 7, sides);
  text.replace(text.find("%LID%"), 5, lid);
  return text;
}

TEST(MovingWall2D, TheSceneGivesAWallItsTangentialVelocityAndRefusesANormalOne) {
  const auto s = parse_scene(cavity("", "velocity = [1.0, 0.0]"), "case.toml");
  EXPECT_EQ(s.boundaries[0].wall_velocity, Vec2(0.0, 0.0));
  EXPECT_EQ(s.boundaries[1].wall_velocity, Vec2(1.0, 0.0));
  EXPECT_NE(s.resolved_toml.find("velocity = ["), std::string::npos)
      << s.resolved_toml;  // the default recorded
  // a normal component: exit 2 naming the file, the key, the value and the edge
  const std::string normal = error_of(cavity("", "velocity = [1.0, 0.5]"));
  EXPECT_NE(normal.find("case.toml"), std::string::npos) << normal;
  EXPECT_NE(normal.find("'boundary.1.velocity'"), std::string::npos) << normal;
  EXPECT_NE(normal.find("(1, 0.5)"), std::string::npos) << normal;
  EXPECT_NE(normal.find("normal to edge 0"), std::string::npos) << normal;
  // a polyline with a corner cannot slide along itself
  const std::string corner = error_of(cavity("velocity = [0.0, 1.0]", ""));
  EXPECT_NE(corner.find("'boundary.0.velocity'"), std::string::npos) << corner;
  EXPECT_NE(corner.find("normal to edge 1"), std::string::npos) << corner;
  EXPECT_NE(error_of(cavity("", "velocity = [inf, 0.0]")).find("must be finite"),
            std::string::npos);
  // openings prescribe their speed, not a wall velocity
  const std::string opening =
      error_of(cavity("", "kind = \"velocity\"\nspeed = 1.0\nvelocity = [1.0, 0.0]"));
  EXPECT_NE(opening.find("'boundary.1.velocity' is a key of kind = \"wall\" only"),
            std::string::npos)
      << opening;
}

}  // namespace
}  // namespace sluice
