// gamma_a (eq. 6) and grad gamma_as (eq. 7) in closed form against independent quadratures,
// the vertex values theta/(2 pi), and eq. (8): sum_s grad gamma_as = grad gamma_a.
#include "gamma_2d.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "neighbour_list.hpp"
#include "quadrature.hpp"

namespace sluice {
namespace {

constexpr double kPi = std::numbers::pi;

BoundaryMesh2D mesh_of(const std::vector<Vec2>& loop, double dr) {
  std::vector<PolylineSpec> lines = {{"loop", loop, true, BoundaryKind::wall, true, {}, {}, {}}};
  return build_boundary_mesh_2d(lines, dr, "test");
}

std::vector<int> all_segments(const BoundaryMesh2D& m) {
  std::vector<int> s(m.n_segments());
  for (std::size_t i = 0; i < s.size(); ++i) s[i] = static_cast<int>(i);
  return s;
}

Vec2 grad_gamma_sum(const Vec2& x, const BoundaryMesh2D& m, double h) {
  Vec2 g = Vec2::Zero();
  for (std::size_t s = 0; s < m.n_segments(); ++s) {
    g += segment_gamma_2d(x, m.segment_start(s), m.segment_end(s), h).grad_gamma_as;
  }
  return g;
}

// Random points inside the loop within 2h of the given corner.
std::vector<Vec2> points_near(const Vec2& corner, const std::vector<Vec2>& loop, double h, int n,
                              unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-2.0 * h, 2.0 * h);
  std::vector<Vec2> out;
  while (static_cast<int>(out.size()) < n) {
    const Vec2 p = corner + Vec2(u(rng), u(rng));
    if (test::inside_loops(p, {loop})) out.push_back(p);
  }
  return out;
}

const double h = 0.1;
const double dr = 0.05;
// L-shaped domain: convex corners and a re-entrant corner at (0.5, 0.5).
const std::vector<Vec2> kLShape = {{0, 0}, {1, 0}, {1, 0.5}, {0.5, 0.5}, {0.5, 1}, {0, 1}};
// A channel 1.15 h wide: a particle sees both walls.
const std::vector<Vec2> kChannel = {{0, 0}, {1, 0}, {1, 0.115}, {0, 0.115}};
// A wedge with an acute 30 degree corner at the origin.
const std::vector<Vec2> kWedge = {{0, 0}, {1, 0}, {std::cos(kPi / 6), std::sin(kPi / 6)}};

TEST(Gamma2D, MatchesAreaQuadratureNearConvexAndReentrantCorners) {
  const auto m = mesh_of(kLShape, dr);
  for (const Vec2& corner : {Vec2(0.5, 0.5), Vec2(1.0, 0.0), Vec2(0.0, 1.0)}) {
    for (const Vec2& x : points_near(corner, kLShape, h, 40, 7)) {
      EXPECT_NEAR(gamma_free_2d(x, m, all_segments(m), h), test::reference_gamma(x, {kLShape}, h), 1e-9)
          << "at " << x.transpose();
    }
  }
}

TEST(Gamma2D, MatchesAreaQuadratureInNarrowChannelAndAcuteWedge) {
  for (const auto* loop : {&kChannel, &kWedge}) {
    const auto m = mesh_of(*loop, dr);
    for (const Vec2& x : points_near((*loop)[0] + Vec2(0.05, 0.03), *loop, h, 40, 11)) {
      EXPECT_NEAR(gamma_free_2d(x, m, all_segments(m), h), test::reference_gamma(x, {*loop}, h), 1e-9)
          << "at " << x.transpose();
    }
  }
}

TEST(Gamma2D, OneFarFromWallsAndFlatWallProfile) {
  const std::vector<Vec2> box = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  const auto m = mesh_of(box, dr);
  EXPECT_NEAR(gamma_free_2d({1.0, 1.0}, m, all_segments(m), h), 1.0, 1e-15);
  // Values checked in shared/notes/usaw_math.md (12-digit quadrature): gamma(0.5h), gamma(h), ...
  EXPECT_NEAR(gamma_free_2d({1.0, 0.5 * h}, m, all_segments(m), h), 0.8235, 5e-5);
  EXPECT_NEAR(gamma_free_2d({1.0, 1.0 * h}, m, all_segments(m), h), 0.97149, 5e-6);
  EXPECT_NEAR(gamma_free_2d({1.0, 1.5 * h}, m, all_segments(m), h), 0.99913, 5e-6);
  // Approaching the wall, gamma tends to 1/2 (the vertex value on a flat wall).
  EXPECT_NEAR(gamma_free_2d({1.0, 1e-9 * h}, m, all_segments(m), h), 0.5, 1e-8);
}

// A free particle released at an opening's vertex (seed section 5.1) sits on the boundary line:
// gamma there is the limit from the fluid side, 1/2 at a flat boundary, 1/4 at a right-angled
// corner, and 1 - (contributions of the other segments) on a line's extension. The closed form
// at d = 0 otherwise drops the subtended angle and returns 1 (the particle then looked like a
// free surface, D{r} = 1, and had p = 0 at the inlet).
TEST(Gamma2D, OnTheBoundaryLineIsTheLimitFromTheFluidSide) {
  const std::vector<Vec2> box = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  const auto m = mesh_of(box, dr);
  for (const Vec2& x : {Vec2(1.0, 0.0), Vec2(1.0 + 0.5 * dr, 0.0), Vec2(0.0, 1.0 + 0.3 * dr),
                        Vec2(0.5 * h, 0.0), Vec2(0.0, 0.0), Vec2(2.0, 2.0)}) {
    const Vec2 inward = (Vec2(1.0, 1.0) - x).normalized();
    const double inside = gamma_free_2d(x + 1e-10 * h * inward, m, all_segments(m), h);
    EXPECT_NEAR(gamma_free_2d(x, m, all_segments(m), h), inside, 1e-7) << "at " << x.transpose();  // O(1e-10) away: round-off of the angles
  }
  EXPECT_NEAR(gamma_free_2d({1.0, 0.0}, m, all_segments(m), h), 0.5, 1e-12);
  EXPECT_NEAR(gamma_free_2d({0.0, 0.0}, m, all_segments(m), h), 0.25, 1e-12);
}

TEST(Gamma2D, VertexValueIsThetaOverTwoPi) {
  for (const auto* loop : {&kLShape, &kWedge}) {
    const auto m = mesh_of(*loop, 0.025);
    for (std::size_t v = 0; v < m.n_vertices(); ++v) {
      const double far = test::reference_gamma(m.vertex[v], {*loop}, h);
      EXPECT_NEAR(gamma_vertex_2d(static_cast<int>(v), m, all_segments(m), h), far, 1e-9)
          << "vertex " << v << " at " << m.vertex[v].transpose();
    }
  }
  const auto m = mesh_of(kLShape, dr);
  for (std::size_t v = 0; v < m.n_vertices(); ++v) {
    if ((m.vertex[v] - Vec2(0.5, 0.5)).norm() < 1e-12) {
      EXPECT_NEAR(gamma_vertex_2d(static_cast<int>(v), m, all_segments(m), h), 0.75, 1e-12);
    }
    if ((m.vertex[v] - Vec2(1.0, 0.0)).norm() < 1e-12) {
      EXPECT_NEAR(gamma_vertex_2d(static_cast<int>(v), m, all_segments(m), h), 0.25, 1e-12);
    }
    if ((m.vertex[v] - Vec2(0.25, 0.0)).norm() < 1e-12) {  // flat wall
      EXPECT_NEAR(gamma_vertex_2d(static_cast<int>(v), m, all_segments(m), h), 0.5, 1e-12);
    }
  }
}

TEST(Gamma2D, AcuteWedgeApexIsThetaOverTwoPi) {
  const auto m = mesh_of(kWedge, dr);
  EXPECT_NEAR(gamma_vertex_2d(0, m, all_segments(m), h), 1.0 / 12.0, 1e-12);  // 30 degrees
}

TEST(Gamma2D, GradientMagnitudeMatchesLineQuadrature) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 300; ++i) {
    const Vec2 v0(u(rng) * h, u(rng) * h);
    const Vec2 v1 = v0 + Vec2(u(rng), u(rng)) * 1.5 * h;
    const Vec2 x = v0 + Vec2(u(rng), u(rng)) * 2.5 * h;
    const auto g = segment_gamma_2d(x, v0, v1, h);
    const Vec2 e = (v1 - v0).normalized();
    const double reference = test::reference_line_integral(x, v0, v1, h);
    EXPECT_NEAR(g.grad_gamma_as.dot(Vec2(-e.y(), e.x())), reference, 1e-9 * (1.0 / h));
    EXPECT_NEAR(e.dot(g.grad_gamma_as), 0.0, 1e-12 / h);  // along the normal
  }
}

// eq. (8), with a normal pointing into the fluid: flipping n_s flips the left side and fails.
TEST(Gamma2D, SegmentGradientsSumToFiniteDifferenceGradient) {
  for (const auto* loop : {&kLShape, &kChannel, &kWedge}) {
    const auto m = mesh_of(*loop, dr);
    for (const Vec2& x : points_near((*loop)[2], *loop, h, 30, 5)) {
      const double eps = 1e-5 * h;
      Vec2 fd;
      for (int d = 0; d < 2; ++d) {
        Vec2 xp = x, xm = x;
        xp[d] += eps;
        xm[d] -= eps;
        fd[d] = (gamma_free_2d(xp, m, all_segments(m), h) - gamma_free_2d(xm, m, all_segments(m), h)) / (2 * eps);
      }
      EXPECT_NEAR((grad_gamma_sum(x, m, h) - fd).norm(), 0.0, 1e-6 / h) << "at " << x.transpose();
    }
  }
}

TEST(Gamma2D, BehindASegmentLineButInFrontOfTheWall) {
  // Near the re-entrant corner a particle can sit behind the extension of a segment line: the
  // signed distance keeps gamma right there (compared with quadrature above); here we check the
  // two neighbours of the corner.
  const auto m = mesh_of(kLShape, dr);
  const Vec2 x(0.55, 0.45);
  EXPECT_NEAR(gamma_free_2d(x, m, all_segments(m), h), test::reference_gamma(x, {kLShape}, h), 1e-10);
}

// Within 1e-10 h of a corner gamma is theta / (2 pi) up to |grad gamma| times the distance
// (|grad gamma| < 2 / h): 0.25 at a right-angled corner, 0.75 at a re-entrant one, 1/12 in the
// 30 degree wedge, from every direction into the fluid. Points within 1e-12 h of a wall line
// used to be taken as on it even beyond its end, which made gamma O(1) wrong there.
TEST(Gamma2D, NextToACornerIsThetaOverTwoPi) {
  struct Corner {
    const std::vector<Vec2>* loop;
    Vec2 at;
    double theta;  // the fluid's angle at the corner
  };
  const Corner corners[] = {{&kLShape, {1.0, 0.0}, kPi / 2},
                            {&kLShape, {0.0, 1.0}, kPi / 2},
                            {&kLShape, {0.5, 0.5}, 1.5 * kPi},
                            {&kWedge, {0.0, 0.0}, kPi / 6}};
  for (const Corner& c : corners) {
    const auto m = mesh_of(*c.loop, dr);
    for (const double distance : {1e-15, 1e-14, 1e-13, 3e-13, 1e-12, 3e-12, 1e-11, 1e-10}) {
      for (int k = 1; k < 16; ++k) {
        const double angle = 2.0 * kPi * k / 16.0;
        const Vec2 x = c.at + distance * h * Vec2(std::cos(angle), std::sin(angle));
        if (!test::inside_loops(x, {*c.loop})) continue;
        EXPECT_NEAR(gamma_free_2d(x, m, all_segments(m), h), c.theta / (2.0 * kPi),
                    2.0 * distance + 1e-13)
            << "at " << distance << " h from " << c.at.transpose() << ", direction " << k << "/16";
      }
    }
  }
}

}  // namespace
}  // namespace sluice
