// The surface-elevation gauge (probes_2d.hpp, surface_elevation) on lattices whose top row is
// known: flat at rest and tilted.
#include "probes_2d.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "input_error.hpp"

namespace sluice {
namespace {

constexpr double kDr = 0.1;

// Free particles on the lattice r = origin + i dr t + j dr n (t along the rows, n = the rows'
// upward normal), |i| <= 40, -30 <= j <= 0: the top row (j = 0) passes through origin.
Particles<2> half_lattice(const Vec2& origin, double angle) {
  const Vec2 t(std::cos(angle), std::sin(angle)), n(-std::sin(angle), std::cos(angle));
  Particles<2> p;
  for (int i = -40; i <= 40; ++i) {
    for (int j = -30; j <= 0; ++j)
      p.push_back(origin + kDr * (i * t + j * n), kDr * kDr, ParticleKind::free, -1);
  }
  return p;
}

// The error bound of the tests: on the half lattice the crossing of 1/2 lies dr/2 above the top
// row up to (S - 1) / 2 / |dC/dy|, S the full lattice's sum (1 to about 1e-3 at h = 2 dr) and
// |dC/dy| about 1 / (2h) at the surface: 1e-3 h = 2e-3 dr. The bound is 1 % of dr.
constexpr double kTolerance = 0.01 * kDr;

TEST(SurfaceElevation, FlatLatticeAtRestReadsItsTopRow) {
  const double d = 0.5;
  const Particles<2> p = half_lattice({0.0, d}, 0.0);
  for (const double h_over_dr : {1.5, 2.0, 3.0}) {
    const WendlandC2<2> kernel(h_over_dr * kDr);
    // on a column, between columns and at a quarter
    for (const double x : {0.0, 0.25 * kDr, 0.5 * kDr, 1.3}) {
      EXPECT_NEAR(surface_elevation(p, kernel, {}, x, kDr), d, kTolerance)
          << "h/dr " << h_over_dr << " x " << x;
    }
  }
}

TEST(SurfaceElevation, TiltedLatticeReadsItsTopRowAlongTheVertical) {
  // Rows of slope 0.1 through (0, 0.5). Along the vertical the half level lies dr / (2 cos a)
  // above the top row, so the gauge reads y_top(x) + dr/2 (1 / cos a - 1) = y_top + 0.0025 dr.
  const double slope = 0.1, angle = std::atan(slope);
  const Particles<2> p = half_lattice({0.0, 0.5}, angle);
  const WendlandC2<2> kernel(2.0 * kDr);
  const double bias = 0.5 * kDr * (1.0 / std::cos(angle) - 1.0);
  for (const double x : {-1.0, -0.37, 0.0, 0.05, 0.8, 1.55}) {
    const double top = 0.5 + slope * x;
    EXPECT_NEAR(surface_elevation(p, kernel, {}, x, kDr), top + bias, kTolerance) << x;
    EXPECT_NEAR(surface_elevation(p, kernel, {}, x, kDr), top, kTolerance) << x;
  }
}

TEST(SurfaceElevation, FollowsARiseOfAFractionOfDr) {
  // The whole lattice lifted by 0.3 dr: the reading moves by 0.3 dr (the highest particle in a
  // column would too, but a gauge reading top particles could not see a rise of one column alone).
  const WendlandC2<2> kernel(2.0 * kDr);
  const double base = surface_elevation(half_lattice({0.0, 0.5}, 0.0), kernel, {}, 0.05, kDr);
  const double lifted =
      surface_elevation(half_lattice({0.0, 0.5 + 0.3 * kDr}, 0.0), kernel, {}, 0.05, kDr);
  EXPECT_NEAR(lifted - base, 0.3 * kDr, 1e-3 * kDr);
}

TEST(SurfaceElevation, IgnoresALoneParticleAboveAndWallVertices) {
  Particles<2> p = half_lattice({0.0, 0.5}, 0.0);
  const WendlandC2<2> kernel(2.0 * kDr);
  p.push_back({0.0, 0.9}, kDr * kDr, ParticleKind::free, -1);    // a drop 4 dr above the surface
  p.push_back({0.05, 0.7}, kDr * kDr, ParticleKind::vertex, 0);  // a vertex does not count
  p.push_back({0.0, 0.72}, kDr * kDr, ParticleKind::vertex, 1);
  EXPECT_NEAR(surface_elevation(p, kernel, {}, 0.0, kDr), 0.5, kTolerance);
}

TEST(SurfaceElevation, IsNaNOverADryColumn) {
  const Particles<2> p = half_lattice({0.0, 0.5}, 0.0);
  const WendlandC2<2> kernel(2.0 * kDr);
  EXPECT_TRUE(std::isnan(surface_elevation(p, kernel, {}, 4.0 + 2.0 * kernel.support(), kDr)));
  Particles<2> drop;
  drop.push_back({0.0, 0.5}, kDr * kDr, ParticleKind::free, -1);  // C never reaches 1/2
  EXPECT_TRUE(std::isnan(surface_elevation(drop, kernel, {}, 0.0, kDr)));
}

// Probes outside the walls are refused naming the file, the key and the point; points on a wall
// (within dr/2, as the dam break's floor line ends on its side walls) are allowed. The tank of
// reports/tests/fuzz_seeds/tank.toml: its right wall slopes from (1, 0) to (1.2, 0.8).
TEST(ProbeCheck, APointOutsideTheWallsIsRefusedNamingFileKeyAndPoint) {
  const std::vector<Vec2> tank = {{0, 0}, {1, 0}, {1.2, 0.8}, {0, 0.8}};
  const auto mesh = build_boundary_mesh_2d(
      std::vector<PolylineSpec>{{"tank", tank, true, BoundaryKind::wall, true, {}, {}, {}}}, kDr, "t.toml");
  const auto message = [&](const std::vector<ProbeSpec>& probes) -> std::string {
    try {
      check_probes_in_fluid_domain_2d(probes, mesh, kDr, "t.toml");
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  ProbeSpec point{"p", ProbeSpec::Kind::point, {0.5, 0.1}, {}, 21, "pressure", {}};
  ProbeSpec floor{"floor", ProbeSpec::Kind::line, {0.0, 0.05}, {1.0125, 0.05}, 21, "pressure", {}};
  EXPECT_EQ(message({point, floor}), "");  // both ends of the floor line on a wall
  point.from = Vec2(1.15, 0.1);
  const std::string refused = message({floor, point});
  EXPECT_NE(refused.find("t.toml: key 'probe.1.at' ('p')"), std::string::npos) << refused;
  EXPECT_NE(refused.find("(1.15, 0.1)"), std::string::npos) << refused;
  // A line whose middle leaves the tank: its point k is named.
  ProbeSpec across{"across", ProbeSpec::Kind::section, {0.5, 0.1}, {0.5, 1.5}, 15, "pressure", {}};
  const std::string line = message({across});
  EXPECT_NE(line.find("key 'probe.0' ('across') (its point 8 of 15)"), std::string::npos) << line;
  across.to = Vec2(0.5, 0.8);
  EXPECT_EQ(message({across}), "");
}

}  // namespace
}  // namespace sluice
