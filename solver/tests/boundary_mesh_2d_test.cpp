// The boundary mesh: splitting, normals, vertex angles and volumes, and rejection of bad geometry.
#include "boundary_mesh_2d.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "input_error.hpp"

namespace sluice {
namespace {

constexpr double kPi = std::numbers::pi;

PolylineSpec line(std::string name, std::vector<Vec2> pts, bool closed, bool refine = true) {
  return {std::move(name), std::move(pts), closed, BoundaryKind::wall, refine, {}, {}, {}};
}

std::string error_of(const std::vector<PolylineSpec>& lines, double dr) {
  try {
    build_boundary_mesh_2d(lines, dr, "scene.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(BoundaryMesh2D, BoxIsSplitWithInwardNormalsAndExactVolumes) {
  const double dr = 0.1;
  const auto m = build_boundary_mesh_2d(std::vector{line("box", {{0, 0}, {1, 0}, {1, 1}, {0, 1}}, true)}, dr, "t");
  EXPECT_EQ(m.n_segments(), 40u);
  EXPECT_EQ(m.n_vertices(), 40u);
  double volume = 0.0;
  for (std::size_t s = 0; s < m.n_segments(); ++s) {
    EXPECT_NEAR(m.segment_length[s], dr, 1e-12);
    const Vec2 inward = (Vec2(0.5, 0.5) - m.segment_midpoint(s));
    EXPECT_GT(m.segment_normal[s].dot(inward), 0.0);
  }
  for (std::size_t v = 0; v < m.n_vertices(); ++v) {
    const bool corner = (m.vertex[v] - Vec2(0.5, 0.5)).cwiseAbs().minCoeff() > 0.49;
    EXPECT_NEAR(m.vertex_angle[v], corner ? kPi / 2 : kPi, 1e-12);
    volume += m.vertex_volume[v];
  }
  // 9 x 9 free particles of dr^2 plus the vertices fill the box exactly.
  EXPECT_NEAR(volume + 81 * dr * dr, 1.0, 1e-12);
}

TEST(BoundaryMesh2D, OpenPolylinesJoinIntoALoop) {
  const auto m = build_boundary_mesh_2d(
      std::vector{line("bottom", {{0, 0}, {2, 0}, {2, 1}}, false), line("top", {{2, 1}, {0, 1}, {0, 0}}, false)}, 0.25,
      "t");
  EXPECT_EQ(m.n_vertices(), m.n_segments());
  for (const auto& [in, out] : m.vertex_segments) {
    EXPECT_GE(in, 0);
    EXPECT_GE(out, 0);
  }
  const auto reentrant = build_boundary_mesh_2d(
      std::vector{line("L", {{0, 0}, {1, 0}, {1, 0.5}, {0.5, 0.5}, {0.5, 1}, {0, 1}}, true)}, 0.1, "t");
  int n_reentrant = 0;
  for (double theta : reentrant.vertex_angle) n_reentrant += std::abs(theta - 1.5 * kPi) < 1e-12;
  EXPECT_EQ(n_reentrant, 1);
}

TEST(BoundaryMesh2D, OpeningVerticesBelongToTheirOpeningAndJunctionsToTheWalls) {
  auto inlet = line("inlet", {{0, 1}, {0, 0}}, false);
  inlet.kind = BoundaryKind::velocity;
  const auto m = build_boundary_mesh_2d(std::vector{line("walls", {{0, 0}, {2, 0}, {2, 1}, {0, 1}}, false), inlet}, 0.25, "t");
  int open = 0;
  for (std::size_t v = 0; v < m.n_vertices(); ++v) {
    const bool on_inlet = std::abs(m.vertex[v].x()) < 1e-12;
    const bool junction = on_inlet && (std::abs(m.vertex[v].y()) < 1e-12 || std::abs(m.vertex[v].y() - 1) < 1e-12);
    EXPECT_EQ(m.vertex_kind[v] == BoundaryKind::velocity, on_inlet && !junction) << m.vertex[v].transpose();
    open += m.vertex_kind[v] == BoundaryKind::velocity;
  }
  EXPECT_EQ(open, 3);  // 1 m at dr = 0.25: 4 segments, 3 vertices of its own
}

TEST(BoundaryMesh2D, RejectsOpeningsThatTouchWithoutAWallVertex) {
  auto inlet = line("inlet", {{0, 1}, {0, 0.5}}, false);
  auto outlet = line("outlet", {{0, 0.5}, {0, 0}}, false);
  inlet.kind = BoundaryKind::velocity;
  outlet.kind = BoundaryKind::pressure;
  const auto msg = error_of({line("walls", {{0, 0}, {2, 0}, {2, 1}, {0, 1}}, false), inlet, outlet}, 0.25);
  EXPECT_NE(msg.find("without a wall vertex between them"), std::string::npos) << msg;
  auto loop = line("hole", {{0, 0}, {1, 0}, {1, 1}, {0, 1}}, true);
  loop.kind = BoundaryKind::pressure;
  EXPECT_NE(error_of({loop}, 0.25).find("must be an open polyline"), std::string::npos);
}

TEST(BoundaryMesh2D, RejectsSelfIntersection) {
  const auto msg = error_of({line("bowtie", {{0, 0}, {1, 1}, {1, 0}, {0, 1}}, true)}, 0.1);
  EXPECT_NE(msg.find("scene.toml: boundary 'bowtie'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("crosses"), std::string::npos) << msg;
  EXPECT_NE(msg.find("(0.5, 0.5)"), std::string::npos) << msg;
}

TEST(BoundaryMesh2D, RejectsCrossingPolylines) {
  const auto msg = error_of({line("a", {{0, 0}, {1, 0}, {1, 1}, {0, 1}}, true),
                             line("b", {{0.5, 0.5}, {1.5, 0.5}, {1.5, 0.7}}, true)},
                            0.1);
  EXPECT_NE(msg.find("crosses"), std::string::npos) << msg;
}

TEST(BoundaryMesh2D, RejectsGapNamingBothEnds) {
  const auto msg = error_of(
      {line("bottom", {{0, 0}, {2, 0}, {2, 1}}, false), line("top", {{2, 1.01}, {0, 1}, {0, 0}}, false)}, 0.25);
  EXPECT_NE(msg.find("a gap"), std::string::npos) << msg;
  EXPECT_NE(msg.find("(2, 1)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'top'"), std::string::npos) << msg;
}

TEST(BoundaryMesh2D, RejectsReversedPolyline) {
  const auto msg = error_of(
      {line("bottom", {{0, 0}, {2, 0}, {2, 1}}, false), line("top", {{0, 0}, {0, 1}, {2, 1}}, false)}, 0.25);
  EXPECT_NE(msg.find("reversed"), std::string::npos) << msg;
}

TEST(BoundaryMesh2D, RejectsLongUnrefinedSegmentAndRepeatedPoint) {
  const auto long_msg = error_of({line("coarse", {{0, 0}, {1, 0}, {1, 0.1}, {0, 0.1}}, true, false)}, 0.1);
  EXPECT_NE(long_msg.find("segment 0"), std::string::npos) << long_msg;
  EXPECT_NE(long_msg.find("1.5 dr"), std::string::npos) << long_msg;
  const auto repeat_msg = error_of({line("dup", {{0, 0}, {1, 0}, {1, 0}, {1, 1}}, true)}, 0.1);
  EXPECT_NE(repeat_msg.find("repeats"), std::string::npos) << repeat_msg;
}


// The crossing check bins the edges on a grid: a wall of 20,000 short edges costs a few
// comparisons per edge (it compared all 2e8 pairs before, for minutes).
TEST(BoundaryMesh2D, ALongPolylineIsCheckedInLinearWork) {
  const int n = 20000;
  const double dr = 2.0 * kPi / n;  // a unit circle, one dr per edge
  std::vector<Vec2> pts;
  for (int k = 0; k < n; ++k) pts.emplace_back(std::cos(2.0 * kPi * k / n), std::sin(2.0 * kPi * k / n));
  const std::vector lines{line("circle", pts, true, false)};
  const auto work = check_boundary_crossings(lines, dr, "scene.toml");
  EXPECT_LT(work.pairs, 20.0 * n) << work.pairs;
  EXPECT_LT(work.cell_entries, 10.0 * n) << work.cell_entries;
  EXPECT_DOUBLE_EQ(crossing_check_work(lines, dr).pairs, work.pairs);
  EXPECT_EQ(build_boundary_mesh_2d(lines, dr, "scene.toml").n_segments(), static_cast<std::size_t>(n));
}

// A 20,000-edge wall along y = 0 that comes back and cuts through itself near its start: the
// crossing is found and named.
TEST(BoundaryMesh2D, ACrossingInALongPolylineIsFound) {
  const int n = 20000;
  const double dr = 1e-4;
  std::vector<Vec2> pts;
  for (int k = 0; k <= n; ++k) pts.emplace_back(k * dr, 0.0);
  pts.emplace_back(2.0, 1e-4);           // far end, up a little (refined: long segments)
  pts.emplace_back(0.00015, 1e-4);       // back along the wall
  pts.emplace_back(0.00015, -1e-4);      // down through it between points 1 and 2
  auto long_line = line("long", pts, false);
  const auto msg = error_of({long_line}, dr);
  EXPECT_NE(msg.find("scene.toml: boundary 'long': segment 1 crosses segment 20002"), std::string::npos) << msg;
  EXPECT_NE(msg.find("(0.00015, 0)"), std::string::npos) << msg;
}

// Random polylines, most of which cross themselves: the grid check reports exactly the first
// crossing pair in input order that a comparison of every pair finds.
TEST(BoundaryMesh2D, TheGridCheckFindsTheFirstCrossingOfEveryPairComparison) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int n_crossing = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 4 + trial % 40;
    std::vector<Vec2> pts;  // a random walk of short steps, or points anywhere in the unit square
    Vec2 at(0.0, 0.0);
    for (int k = 0; k < n; ++k) {
      if (trial % 3 == 0) {
        at += 0.05 * Vec2(unit(rng) - 0.5, unit(rng) - 0.5);
        pts.push_back(at);
      } else {
        pts.emplace_back(unit(rng), unit(rng));
      }
    }
    const bool closed = trial % 2 == 0;
    const std::size_t n_edges = closed ? pts.size() : pts.size() - 1;
    auto edge = [&](std::size_t k) { return std::pair(pts[k], pts[(k + 1) % pts.size()]); };
    std::string expected;
    for (std::size_t i = 0; i < n_edges && expected.empty(); ++i) {
      for (std::size_t j = i + 1; j < n_edges && expected.empty(); ++j) {
        const bool adjacent = j == i + 1 || (closed && i == 0 && j == n_edges - 1);
        if (adjacent) continue;
        const auto [a0, a1] = edge(i);
        const auto [b0, b1] = edge(j);
        const double d1 = cross(a1 - a0, b0 - a0), d2 = cross(a1 - a0, b1 - a0);
        const double d3 = cross(b1 - b0, a0 - b0), d4 = cross(b1 - b0, a1 - b0);
        if (d1 * d2 < 0.0 && d3 * d4 < 0.0) {
          expected = "segment " + std::to_string(i) + " crosses segment " + std::to_string(j) + " ";
        }
      }
    }
    std::string got;
    try {
      check_boundary_crossings(std::vector{line("r", pts, closed)}, 1e-3, "scene.toml");
    } catch (const InputError& e) {
      got = e.what();
    }
    if (expected.empty()) {
      EXPECT_EQ(got, "") << "trial " << trial;
    } else {
      ++n_crossing;
      EXPECT_NE(got.find(expected), std::string::npos) << "trial " << trial << ": " << got << " / " << expected;
    }
  }
  EXPECT_GT(n_crossing, 150);
}

}  // namespace
}  // namespace sluice
