// Pressure conditions of openings (seed paper section 5.4, eqs 23-26; section 7.1): hydrostatic
// and Bernoulli values at the vertices and segments, and one Orlanski step against its closed form.
// The references are computed here by brute force over all free particles, not through the
// neighbour lists the solver uses.
#include "open_boundaries_2d.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "characteristic_outlet.hpp"
#include "input_error.hpp"
#include "lattice_fill_2d.hpp"
#include "log_law_inlet.hpp"
#include "scene.hpp"

namespace sluice {
namespace {

// The unit square: walls on three sides, the right side x = 1 a pressure opening whose condition
// the overrides set. 10 x 10 free particles, 10 opening segments.
const std::string kBox = R"(
[numerics]
dr = 0.1
[[boundary]]
name = "walls"
points = [[1.0, 1.0], [0.0, 1.0], [0.0, 0.0], [1.0, 0.0]]
[[boundary]]
name = "outlet"
kind = "pressure"
points = [[1.0, 0.0], [1.0, 1.0]]
[[fluid]]
name = "water"
box = { min = [0.0, 0.0], max = [1.0, 1.0] }
)";

constexpr double kRho = 1000.0;

UsawDiscretisation2D discretise(const std::vector<std::string>& overrides) {
  const Scene scene = parse_scene(kBox, "box.toml", overrides);
  const double dr = scene.numerics.dr;
  auto mesh = build_boundary_mesh_2d(scene.boundaries, dr, scene.source);
  const auto fluid = fill_fluid_2d(scene.fluids, mesh, dr, scene.lattice, scene.source);
  return make_usaw_discretisation_2d(std::move(mesh), fluid, dr, scene.numerics.h(), scene.source);
}

bool is_free(const UsawDiscretisation2D& d, std::size_t b) {
  return d.particles.kind[b] == ParticleKind::free;
}

std::vector<int> outlet_segments(const UsawDiscretisation2D& d) {
  std::vector<int> out;
  for (std::size_t s = 0; s < d.mesh.n_segments(); ++s) {
    if (d.mesh.segment_kind[s] == BoundaryKind::pressure) out.push_back(static_cast<int>(s));
  }
  return out;
}

TEST(OpenBoundaries2D, HydrostaticOpeningPrescribesRhoGTimesTheDepth) {
  // Vertical gravity: p = rho g (level - y), 0 above the level; then an inclined g, where the depth
  // is measured along -g.
  for (const Vec2& g : {Vec2(0.0, -9.81), Vec2(3.0, -9.0)}) {
    auto d = discretise({"boundary.1.condition=\"hydrostatic\"", "boundary.1.level=0.45"});
    const OpenBoundaries2D open(d, kRho, g, 0.1);
    const Vec2 up = -g / g.norm();
    const auto expected = [&](const Vec2& x) {
      return std::max(0.0, kRho * g.norm() * (0.45 - x.dot(up)));
    };
    // Both forms are a few operations on numbers of size rho |g| = 1e4: round-off, 1e-12 of it.
    const double tolerance = 1e-12 * kRho * g.norm();
    int n_open = 0, n_dry = 0;  // both gravities leave vertices below and above the level
    for (std::size_t a = 0; a < d.particles.size(); ++a) {
      if (!open.is_open_vertex(a)) continue;
      ++n_open;
      EXPECT_NEAR(open.vertex_pressure(a), expected(d.particles.position[a]), tolerance)
          << "at y = " << d.particles.position[a].y();
      if (expected(d.particles.position[a]) == 0.0) {
        EXPECT_EQ(open.vertex_pressure(a), 0.0);  // clipped above the level, not negative
        ++n_dry;
      }
    }
    EXPECT_EQ(n_open, 9);  // the opening's end vertices are wall vertices
    EXPECT_GT(n_dry, 0);
    EXPECT_LT(n_dry, n_open);
    for (const int s : outlet_segments(d)) {
      EXPECT_NEAR(open.segment_pressure(s),
                  expected(d.mesh.segment_midpoint(static_cast<std::size_t>(s))), tolerance);
    }
  }
}

// The Shepard mean of eq. (26) over the free particles, by brute force.
Vec2 shepard_velocity(const UsawDiscretisation2D& d, const Vec2& x) {
  Vec2 sum = Vec2::Zero();
  double weight = 0.0;
  for (std::size_t b = 0; b < d.particles.size(); ++b) {
    if (!is_free(d, b)) continue;
    const double w = d.particles.volume[b] * d.kernel.w((x - d.particles.position[b]).norm());
    sum += w * d.particles.velocity[b];
    weight += w;
  }
  return sum / weight;
}

TEST(OpenBoundaries2D, BernoulliOpeningPrescribesMinusHalfRhoVSquaredOfTheShepardVelocity) {
  auto d = discretise({"boundary.1.condition=\"bernoulli\""});
  OpenBoundaries2D open(d, kRho, Vec2::Zero(), 0.1);
  // A uniform flow: the Shepard mean is the flow itself, p_v = -rho |U|^2 / 2 = -365 Pa; then a
  // sheared one, u = (0.5 + y, 0.2 y), against the brute-force Shepard mean.
  const Vec2 U(0.8, -0.3);
  const auto set_velocity = [&](auto&& u) {
    for (std::size_t b = 0; b < d.particles.size(); ++b) {
      if (is_free(d, b)) d.particles.velocity[b] = u(d.particles.position[b]);
    }
    open.update_pressure_conditions(1e-3);
  };
  set_velocity([&](const Vec2&) { return U; });
  // A weighted mean of equal values: round-off of a few ulps of |U|^2, 1e-13 relative.
  const double uniform = -0.5 * kRho * U.squaredNorm();
  for (std::size_t a = 0; a < d.particles.size(); ++a) {
    if (!open.is_open_vertex(a)) continue;
    EXPECT_NEAR(open.vertex_pressure(a), uniform, 1e-13 * std::abs(uniform));
  }
  set_velocity([](const Vec2& x) { return Vec2(0.5 + x.y(), 0.2 * x.y()); });
  std::vector<double> p_v(d.mesh.n_vertices(), 0.0);
  for (std::size_t a = 0; a < d.particles.size(); ++a) {
    if (!open.is_open_vertex(a)) continue;
    const int v = d.particles.vertex_id[a];
    p_v[static_cast<std::size_t>(v)] =
        -0.5 * kRho * shepard_velocity(d, d.particles.position[a]).squaredNorm();
    // The same sums in another order: round-off, 1e-12 relative.
    EXPECT_NEAR(open.vertex_pressure(a), p_v[static_cast<std::size_t>(v)],
                1e-12 * std::abs(p_v[static_cast<std::size_t>(v)]));
  }
  // p_s: the mean of the segment's open vertices (the end segments have one wall vertex).
  for (const int s : outlet_segments(d)) {
    double sum = 0.0;
    int n = 0;
    for (const int v : d.mesh.segment_vertices[static_cast<std::size_t>(s)]) {
      if (d.mesh.vertex_kind[static_cast<std::size_t>(v)] == BoundaryKind::wall) continue;
      sum += p_v[static_cast<std::size_t>(v)];
      ++n;
    }
    ASSERT_GT(n, 0);
    EXPECT_NEAR(open.segment_pressure(s), sum / n, 1e-12 * std::abs(sum / n));
  }
}

// lambda_s = C dt sum_b V_b w_sb / dr_sb / alpha_s: one Orlanski step against a uniform p_b = P
// moves p_s by lambda_s (P - p_s).
std::vector<double> orlanski_factor(const UsawDiscretisation2D& d, double C, double dt, double dr) {
  std::vector<double> lambda(d.mesh.n_segments(), 0.0);
  for (const int s : outlet_segments(d)) {
    const Vec2 r_s = d.mesh.segment_midpoint(static_cast<std::size_t>(s));
    double alpha = 0.0, weighted = 0.0;
    for (std::size_t b = 0; b < d.particles.size(); ++b) {
      if (!is_free(d, b)) continue;
      const Vec2 r = d.particles.position[b] - r_s;
      const double vw = d.particles.volume[b] * d.kernel.w(r.norm());
      alpha += vw;
      weighted += vw / std::max(r.dot(d.mesh.segment_normal[static_cast<std::size_t>(s)]), dr);
    }
    lambda[static_cast<std::size_t>(s)] = C * dt * weighted / alpha;
  }
  return lambda;
}

TEST(OpenBoundaries2D, OrlanskiPressureRelaxesTowardsAUniformFluidPressure) {
  const double C = 2.0, dt = 0.01, dr = 0.1, p0 = 100.0, P = 1000.0;
  auto d = discretise(
      {"boundary.1.condition=\"radiative\"", "boundary.1.celerity=2.0", "boundary.1.pressure=100"});
  OpenBoundaries2D open(d, kRho, Vec2::Zero(), dr);
  const auto segments = outlet_segments(d);
  for (const int s : segments) {
    ASSERT_TRUE(open.is_radiative(s));
    EXPECT_EQ(open.segment_pressure(s), p0);  // p_s^0 from the scene's pressure
  }
  // p_b = p_s: nothing moves, exactly (every term of the sum is 0).
  for (std::size_t b = 0; b < d.particles.size(); ++b)
    d.particles.pressure[b] = is_free(d, b) ? p0 : 0.0;
  open.update_pressure_conditions(dt);
  for (const int s : segments) EXPECT_EQ(open.segment_pressure(s), p0);

  // p_b = P: P - p_s^n = (1 - lambda_s)^n (P - p0), lambda_s in (0, C dt / dr] = (0, 0.2].
  for (std::size_t b = 0; b < d.particles.size(); ++b)
    d.particles.pressure[b] = is_free(d, b) ? P : 0.0;
  const auto lambda = orlanski_factor(d, C, dt, dr);
  const int n_steps = 5;
  for (int n = 1; n <= n_steps; ++n) {
    open.update_pressure_conditions(dt);
    for (const int s : segments) {
      const double l = lambda[static_cast<std::size_t>(s)];
      ASSERT_GT(l, 0.0);
      ASSERT_LE(l, C * dt / dr * (1 + 1e-12));  // dr_sb >= dr
      const double expected = P - std::pow(1.0 - l, n) * (P - p0);
      // A few roundings per step on numbers of size P: 1e-12 of P after five steps.
      EXPECT_NEAR(open.segment_pressure(s), expected, 1e-12 * P)
          << "segment " << s << ", step " << n;
      EXPECT_GT(open.segment_pressure(s), p0);  // towards P, never past it while lambda <= 1
      EXPECT_LT(open.segment_pressure(s), P);
    }
  }
  // p_v: the mean of its two segments (eq. 24, second line).
  for (std::size_t a = 0; a < d.particles.size(); ++a) {
    if (!open.is_open_vertex(a)) continue;
    const auto [s_in, s_out] =
        d.mesh.vertex_segments[static_cast<std::size_t>(d.particles.vertex_id[a])];
    EXPECT_EQ(open.vertex_pressure(a),
              0.5 * (open.segment_pressure(s_in) + open.segment_pressure(s_out)));
  }
  // The state a checkpoint restores: the vertex pressures follow it.
  std::vector<double> p_s = open.radiative_pressures();
  for (const int s : segments) p_s[static_cast<std::size_t>(s)] = 7.0;
  open.restore_radiative_pressures(p_s);
  for (std::size_t a = 0; a < d.particles.size(); ++a) {
    if (!open.is_open_vertex(a)) continue;
    EXPECT_EQ(open.vertex_pressure(a), 7.0);
  }
}

// The unit box full of still water (level 1, vertical g), its free particles at the hydrostatic
// pressure. With the level (issue 11) eq. (24) acts on p - rho g (level - y): p_s starts at the
// still water's value at the midpoint and stays there, the vertices and the foot points take the
// hydrostatic field. The paper's form, started from the same still-water p_s, moves the segments
// next to the bed and the top, whose supports hold fluid on one side of the midpoint only: the
// bottom one falls (the fluid it sees lies higher, at lower pressure), the top one rises.
TEST(OpenBoundaries2D, OrlanskiWithItsLevelKeepsStillWaterHydrostatic) {
  const double dt = 0.01, dr = 0.1, level = 1.0;
  const Vec2 g(0.0, -9.81);
  const auto hydrostatic = [&](const Vec2& x) { return std::max(0.0, kRho * 9.81 * (level - x.y())); };
  for (const bool about_level : {true, false}) {
    std::vector<std::string> keys = {"boundary.1.condition=\"radiative\"", "boundary.1.celerity=2.0"};
    if (about_level) keys.push_back("boundary.1.level=1.0");
    auto d = discretise(keys);
    OpenBoundaries2D open(d, kRho, g, dr);
    for (std::size_t b = 0; b < d.particles.size(); ++b) {
      d.particles.pressure[b] = is_free(d, b) ? hydrostatic(d.particles.position[b]) : 0.0;
    }
    const auto segments = outlet_segments(d);
    const double tolerance = 1e-12 * kRho * 9.81;  // round-off on numbers of size rho g
    if (!about_level) {
      // the paper's form, from the still water's p_s (its own start, p_s^0 = 0, is further off)
      std::vector<double> p_s = open.radiative_pressures();
      for (const int s : segments) p_s[static_cast<std::size_t>(s)] = hydrostatic(d.mesh.segment_midpoint(static_cast<std::size_t>(s)));
      open.restore_radiative_pressures(p_s);
    }
    for (int n = 0; n < 5; ++n) open.update_pressure_conditions(dt);
    if (about_level) {
      for (const int s : segments) {
        const Vec2 mid = d.mesh.segment_midpoint(static_cast<std::size_t>(s));
        EXPECT_NEAR(open.segment_pressure(s), hydrostatic(mid), tolerance) << "segment at y = " << mid.y();
        const Vec2 foot = d.mesh.segment_start(static_cast<std::size_t>(s)) + 0.2 * (mid - d.mesh.segment_start(static_cast<std::size_t>(s)));
        EXPECT_NEAR(open.segment_pressure_at(s, foot), hydrostatic(foot), tolerance);
      }
      for (std::size_t a = 0; a < d.particles.size(); ++a) {
        if (open.is_open_vertex(a)) {
          EXPECT_NEAR(open.vertex_pressure(a), hydrostatic(d.particles.position[a]), tolerance);
        }
      }
    } else {
      const int bottom = segments.front(), top = segments.back();
      const double p_bottom = hydrostatic(d.mesh.segment_midpoint(static_cast<std::size_t>(bottom)));
      const double p_top = hydrostatic(d.mesh.segment_midpoint(static_cast<std::size_t>(top)));
      ASSERT_GT(p_bottom, p_top);
      // The fluid in a support cut at the midpoint lies about dr / 2 off it: a target rho g dr / 2
      // off, approached by 1 - (1 - lambda)^5 of it (measured: 539 Pa of rho g dr = 981 after 5
      // steps); at least a tenth of rho g dr, which the form with the level does not move at all.
      EXPECT_LT(open.segment_pressure(bottom), p_bottom - 0.1 * kRho * 9.81 * dr);
      EXPECT_GT(open.segment_pressure(top), p_top + 0.1 * kRho * 9.81 * dr);
    }
  }
}

TEST(OpenBoundaries2D, ConstantOpeningKeepsItsPressure) {
  auto d = discretise({"boundary.1.pressure=250.0"});
  OpenBoundaries2D open(d, kRho, Vec2(0.0, -9.81), 0.1);
  for (std::size_t b = 0; b < d.particles.size(); ++b) d.particles.pressure[b] = 1000.0;
  open.update_pressure_conditions(0.01);
  for (const int s : outlet_segments(d)) {
    EXPECT_FALSE(open.is_radiative(s));
    EXPECT_EQ(open.segment_pressure(s), 250.0);
  }
  for (std::size_t a = 0; a < d.particles.size(); ++a) {
    if (!open.is_open_vertex(a)) continue;
    EXPECT_EQ(open.vertex_pressure(a), 250.0);
  }
}

// The shallow-water outlet depth against its closed forms (characteristic_outlet.hpp): R+ = u + 2 c
// from the fluid, u_b = c_b at a subcritical outlet, the fluid's own depth at a supercritical one.
TEST(CharacteristicOutlet, DepthFollowsTheOutgoingInvariantToTheCriticalState) {
  const double g = 9.81, d = 1.0, c0 = std::sqrt(g * d);
  // Still water of depth d: R+ = 2 c0, c_b = 2 c0 / 3, h_b = 4 d / 9 (Ritter's dam-site depth).
  EXPECT_NEAR(characteristic_outlet_depth(d, 0.0, g), 4.0 * d / 9.0, 1e-15);
  // Any point of Ritter's rarefaction, x / t = xi in (-c0, 2 c0) (x outwards from the dam):
  // u = 2 (c0 + xi) / 3, c = (2 c0 - xi) / 3, the same R+ = 2 c0 and so the same h_b = 4 d / 9.
  for (const double xi : {-0.9 * c0, -0.5 * c0, -0.1 * c0}) {
    const double u = 2.0 * (c0 + xi) / 3.0, c = (2.0 * c0 - xi) / 3.0;
    EXPECT_NEAR(characteristic_outlet_depth(c * c / g, u, g), 4.0 * d / 9.0, 1e-14) << "xi = " << xi;
  }
  // A critical flow keeps its depth (the two branches meet); a supercritical one too.
  EXPECT_NEAR(characteristic_outlet_depth(0.3, std::sqrt(g * 0.3), g), 0.3, 1e-15);
  EXPECT_EQ(characteristic_outlet_depth(0.3, 2.0 * std::sqrt(g * 0.3), g), 0.3);
  // Subcritical outflow at u = c / 2: c_b = (u + 2 c) / 3 = 5 c / 6, h_b = 25 h / 36.
  EXPECT_NEAR(characteristic_outlet_depth(0.3, 0.5 * std::sqrt(g * 0.3), g), 25.0 * 0.3 / 36.0, 1e-15);
  // An inflow: u = -c gives c_b = c / 3, h / 9; faster than -2 c, a depth of zero (never negative).
  EXPECT_NEAR(characteristic_outlet_depth(0.3, -std::sqrt(g * 0.3), g), 0.3 / 9.0, 1e-15);
  EXPECT_EQ(characteristic_outlet_depth(0.3, -3.0 * std::sqrt(g * 0.3), g), 0.0);
  EXPECT_EQ(characteristic_outlet_depth(0.0, 0.0, g), 0.0);
}

// Into still water of depth d_r beyond the opening: R- = -2 c_r comes in (characteristic_outlet.hpp).
TEST(CharacteristicOutlet, IntoStillWaterTheOutletPassesALongWaveWithItsOwnHeight) {
  const double g = 9.81, d = 0.5, c0 = std::sqrt(g * d);
  // still water at the reservoir's depth stays: h_b = d exactly
  EXPECT_NEAR(characteristic_outlet_depth(d, 0.0, g, d), d, 1e-15);
  // a shallower or deeper still state relaxes towards the reservoir: c_b = (2 c + 2 c_r) / 4
  for (const double h : {0.4, 0.6}) {
    const double c_b = 0.5 * (std::sqrt(g * h) + c0);
    EXPECT_NEAR(characteristic_outlet_depth(h, 0.0, g, d), c_b * c_b / g, 1e-15) << "h = " << h;
  }
  // A simple wave running out (the outgoing family of shallow water: R- = -2 c0 in the fluid too,
  // so u = 2 (c - c0)): the opening imposes the wave's own depth, at every height, exactly
  for (const double eta : {0.01, 0.05, 0.15, 0.3}) {
    const double h = d + eta, u = 2.0 * (std::sqrt(g * h) - c0);
    EXPECT_NEAR(characteristic_outlet_depth(h, u, g, d), h, 1e-14) << "eta = " << eta;
  }
  // R+ above 6 c_r: the reservoir cannot hold the flow back, the critical state as into a dry bed
  const double h = 9.0 * d, u = 0.5 * std::sqrt(g * h);
  ASSERT_GT(u + 2.0 * std::sqrt(g * h), 6.0 * c0);
  EXPECT_EQ(characteristic_outlet_depth(h, u, g, d), characteristic_outlet_depth(h, u, g));
  // d_r = 0 is the dry bed, bit for bit
  EXPECT_EQ(characteristic_outlet_depth(d, 0.1, g, 0.0), characteristic_outlet_depth(d, 0.1, g));
}

TEST(OpenBoundaries2D, CharacteristicOpeningPrescribesTheHydrostaticFieldBelowTheOutletDepth) {
  // The unit box full of still water, the opening x = 1 along g. The lattice sits at multiples of
  // dr, without the rows on the walls y = 0 and y = 1: 9 rows, the depth H = 9 dr = 0.9 by volume.
  // The band from dr to one kernel support (4 dr) takes the columns x = 0.9, 0.8, 0.7, 0.6 with the
  // shares 1/2, 1, 1, 1/2: 0.27 = H x 3 dr, so h = H, u = 0, and the opening takes
  // p = rho g (4 H / 9 - y), 0 above 4 H / 9. Then a uniform outward flow u = c / 2: h_b = 25 H / 36;
  // inwards, u = -c / 2: c_b = c / 2, h_b = H / 4; supercritical, u = 2 c: h_b = H.
  const Vec2 g(0.0, -9.81);
  const double H = 0.9;
  auto d = discretise({"boundary.1.condition=\"characteristic\""});
  OpenBoundaries2D open(d, kRho, g, 0.1);
  int outlet = -1;
  for (std::size_t i = 0; i < d.mesh.polyline_name.size(); ++i) {
    if (d.mesh.polyline_name[i] == "outlet") outlet = static_cast<int>(i);
  }
  ASSERT_GE(outlet, 0);
  const double c = std::sqrt(9.81 * H);
  const auto check = [&](double h_b, const std::string& what) {
    // A sum of 36 weighted volumes 0.01 over 0.3 and one square root: 1e-14 of the depth.
    EXPECT_NEAR(open.characteristic_level(outlet), h_b, 1e-13) << what;
    const auto expected = [&](const Vec2& x) { return std::max(0.0, kRho * 9.81 * (h_b - x.y())); };
    const double tolerance = 1e-9;  // Pa, on values of size rho g = 1e4 after the level's round-off
    int n_wet = 0, n_dry = 0;
    for (std::size_t a = 0; a < d.particles.size(); ++a) {
      if (!open.is_open_vertex(a)) continue;
      EXPECT_NEAR(open.vertex_pressure(a), expected(d.particles.position[a]), tolerance) << what;
      (expected(d.particles.position[a]) > 0.0 ? n_wet : n_dry) += 1;
    }
    EXPECT_GT(n_wet, 0) << what;
    EXPECT_GT(n_dry, 0) << what;
    for (const int s : outlet_segments(d)) {
      const Vec2 m = d.mesh.segment_midpoint(static_cast<std::size_t>(s));
      EXPECT_NEAR(open.segment_pressure(s), expected(m), tolerance) << what;
      EXPECT_NEAR(open.segment_pressure_at(s, m + Vec2(-0.05, 0.02)), expected(m + Vec2(0.0, 0.02)), tolerance) << what;
    }
  };
  EXPECT_NEAR(open.characteristic_depth(outlet), H, 1e-13);
  EXPECT_EQ(open.characteristic_speed(outlet), 0.0);
  check(4.0 * H / 9.0, "still water");
  // The same column on a lattice off the opening's (shifted by dr / 2 away from it: distances
  // 0.15, 0.25, 0.35, 0.45 have the shares 1, 1, 1, 0): the same depth.
  for (std::size_t b = 0; b < d.particles.size(); ++b) {
    if (is_free(d, b)) d.particles.position[b].x() -= 0.05;
  }
  open.update_pressure_conditions(1e-3);
  EXPECT_NEAR(open.characteristic_depth(outlet), H, 1e-13);
  check(4.0 * H / 9.0, "still water, lattice off the opening's");
  for (std::size_t b = 0; b < d.particles.size(); ++b) {
    if (is_free(d, b)) d.particles.position[b].x() += 0.05;
  }
  const auto set_velocity = [&](double u_x) {
    for (std::size_t b = 0; b < d.particles.size(); ++b) {
      if (is_free(d, b)) d.particles.velocity[b] = Vec2(u_x, 0.0);
    }
    open.update_pressure_conditions(1e-3);
  };
  set_velocity(0.5 * c);  // outwards: the opening's inward normal is -x
  EXPECT_NEAR(open.characteristic_speed(outlet), 0.5 * c, 1e-13);
  check(25.0 * H / 36.0, "outflow at c / 2");
  set_velocity(-0.5 * c);
  check(0.25 * H, "inflow at c / 2");
  set_velocity(2.0 * c);
  check(H, "supercritical outflow");
}

TEST(OpenBoundaries2D, CharacteristicOpeningNeedsGravityAlongTheOpening) {
  auto d = discretise({"boundary.1.condition=\"characteristic\""});
  const auto message = [&](const Vec2& g) {
    try {
      const OpenBoundaries2D open(d, kRho, g, 0.1);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(Vec2::Zero()).find("'outlet', condition = \"characteristic\" needs gravity"), std::string::npos)
      << message(Vec2::Zero());
  EXPECT_NE(message(Vec2(3.0, -9.0)).find("needs an opening along gravity"), std::string::npos) << message(Vec2(3.0, -9.0));
}

// Eq. (15) with N_sv = 2, each vertex's half segments at its own velocity: on a profile linear in
// y, u = -a y e_x through the opening x = 1 (inward), the open vertex at y_j takes a y_j dr, the
// flux of the particle row it feeds (rows at y = j dr, dr apart), and the opening as a whole the
// trapezoidal flux sum_j a y_j dr. With the segment mean (u_v0 + u_v1) / 2 the vertex beside each
// wall took 1.25 a y_1 dr (the wall's corner segment all to it, plus a quarter of the next), and
// the near-wall rows of the open channel over-filled (issue 13).
TEST(OpenBoundaries2D, EachOpenVertexTakesTheFluxOfItsOwnRow) {
  auto d = discretise({"boundary.1.pressure=0.0"});
  d.refresh();
  OpenBoundaries2D open(d, kRho, Vec2(0.0, -9.81), 0.1);
  const double a_slope = 2.0, dt = 1e-3, dr = 0.1;
  auto& p = d.particles;
  for (std::size_t b = 0; b < p.size(); ++b) {
    if (!open.is_open_vertex(b)) continue;
    p.velocity[b] = Vec2(-a_slope * p.position[b].y(), 0.0);
    p.volume[b] = 0.0;  // well below the release threshold m_ref / 2
  }
  const std::size_t n_before = p.size();
  open.exchange_mass(dt);
  ASSERT_EQ(p.size(), n_before);  // nothing released, nothing removed
  int n_open = 0;
  double total = 0.0;
  for (std::size_t b = 0; b < p.size(); ++b) {
    if (!open.is_open_vertex(b)) continue;
    ++n_open;
    const double y = p.position[b].y();
    EXPECT_NEAR(p.volume[b], dt * a_slope * y * dr, 1e-15) << "vertex at y = " << y;
    total += p.volume[b];
  }
  EXPECT_EQ(n_open, 9);
  // the trapezoidal flux of the 10 segments, u = 0 at the corners (wall vertices): a dr sum_j y_j
  EXPECT_NEAR(total, dt * a_slope * dr * 4.5, 1e-15);
  EXPECT_NEAR(open.ledger().at(0).mass_in, kRho * total, 1e-9);
}

// A wet outflow vertex runs down to -m_ref / 2 (the mirror of the inlet's release cycle: the next
// particle's cell reaches past the opening before it crosses) and no further; with the floor at 0
// the open channel's outlet vertices held m_ref / 4 on average and the shifting held the outflow
// back (issue 13). The ledger counts what the vertices gave out.
TEST(OpenBoundaries2D, AWetOutflowVertexRunsDownToMinusHalfAParticle) {
  auto d = discretise({"boundary.1.pressure=0.0"});
  d.refresh();
  OpenBoundaries2D open(d, kRho, Vec2(0.0, -9.81), 0.1);
  const double v_ref = 0.1 * 0.1;
  auto& p = d.particles;
  for (std::size_t b = 0; b < p.size(); ++b) {
    if (!open.is_open_vertex(b)) continue;
    p.velocity[b] = Vec2(1.0, 0.0);  // outward: a flux of -dr per unit time per vertex
    p.volume[b] = 0.0;
  }
  open.exchange_mass(0.3 * 0.1);  // -0.3 v_ref: within the band
  for (std::size_t b = 0; b < p.size(); ++b) {
    if (!open.is_open_vertex(b)) continue;
    EXPECT_NEAR(p.volume[b], -0.3 * v_ref, 1e-15);
  }
  open.exchange_mass(0.3 * 0.1);  // -0.6 v_ref: held at the band's floor
  for (std::size_t b = 0; b < p.size(); ++b) {
    if (!open.is_open_vertex(b)) continue;
    EXPECT_NEAR(p.volume[b], -0.5 * v_ref, 1e-15);
  }
  EXPECT_NEAR(open.ledger().at(0).mass_out, 9 * 0.5 * kRho * v_ref, 1e-9);
}

// A log-law inlet (eqs 38-39, log_law_inlet.hpp): a channel 1 m high with the inlet on its left
// side, wet up to d = 0.63 (dr = 0.1: vertices at z = 0.1 ... 0.9, those above d dry), U = 0.2 m/s,
// nu = 1e-6. The vertices take eq. (38) at their height, times one scale, and the opening passes
// exactly q = U d (eq. 39) per unit time; the vertices above d take no flux and no velocity.
const std::string kLogLawInlet = R"(
[numerics]
dr = 0.1
[[boundary]]
name = "walls"
points = [[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]]
[[boundary]]
name = "inlet"
kind = "velocity"
profile = "log_law"
speed = 0.2
depth = 0.63
points = [[0.0, 1.0], [0.0, 0.0]]
[[fluid]]
name = "water"
box = { min = [0.0, 0.0], max = [2.0, 0.6] }
[fluid_properties]
nu = 1e-6
[time]
end = 1.0
)";

UsawDiscretisation2D discretise_scene(const Scene& scene) {
  const double dr = scene.numerics.dr;
  auto mesh = build_boundary_mesh_2d(scene.boundaries, dr, scene.source);
  const auto fluid = fill_fluid_2d(scene.fluids, mesh, dr, scene.lattice, scene.source);
  return make_usaw_discretisation_2d(std::move(mesh), fluid, dr, scene.numerics.h(), scene.source);
}

TEST(LogLawInlet, TheOpeningPassesExactlyTheDischargeOfEq39) {
  const Scene scene = parse_scene(kLogLawInlet, "inlet.toml");
  const auto& spec = scene.boundaries.at(1).opening;
  ASSERT_EQ(spec.profile, OpeningSpec::Profile::log_law);
  EXPECT_EQ(spec.log_law_nu, 1e-6);  // the scene's viscosity and Table 1's constants
  EXPECT_EQ(spec.log_law_kappa, 0.41);
  EXPECT_EQ(spec.log_law_c_r, 5.2);
  const LogLawInlet inlet(spec);
  auto d = discretise_scene(scene);
  d.refresh();
  OpenBoundaries2D open(d, kRho, Vec2(0.0, -9.81), 0.1);
  open.impose_vertex_velocities();
  auto& p = d.particles;
  double scale = 0.0;
  int wet = 0, dry = 0;
  for (std::size_t b = 0; b < p.size(); ++b) {
    if (!open.is_open_vertex(b)) continue;
    const double z = p.position[b].y();
    EXPECT_NEAR(p.velocity[b].y(), 0.0, 1e-15);
    if (z > 0.63) {  // above d: no velocity and (below) no flux; wet or dry by the fluid beside it
      ++dry;
      EXPECT_EQ(p.velocity[b].x(), 0.0) << z;
      p.volume[b] = 0.0;
      continue;
    }
    ++wet;
    EXPECT_FALSE(open.is_dry(b)) << z;
    // eq. (38) at z, times the one scale of the opening
    const double u = inlet.constants.c_r + std::log(z * inlet.u_star / 1e-6) / 0.41;
    const double s = p.velocity[b].x() / (inlet.u_star * u);
    if (scale == 0.0) scale = s;
    EXPECT_NEAR(s, scale, 1e-13 * scale) << z;
    p.volume[b] = 0.0;
  }
  EXPECT_EQ(wet, 6);
  EXPECT_EQ(dry, 3);
  // the trapezoid over the vertices misses the bed's and the surface's half cells: the scale is a
  // little above 1 (measured 1.0845 here)
  EXPECT_GT(scale, 1.0);
  EXPECT_LT(scale, 1.15);
  const double dt = 1e-3;
  open.exchange_mass(dt);
  EXPECT_NEAR(open.ledger().at(0).mass_in, kRho * dt * 0.2 * 0.63, 1e-12 * kRho * dt * 0.2 * 0.63);
  EXPECT_EQ(open.ledger().at(0).mass_out, 0.0);
  for (std::size_t b = 0; b < p.size(); ++b) {
    if (open.is_open_vertex(b) && p.position[b].y() > 0.63) {
      EXPECT_EQ(p.volume[b], 0.0) << p.position[b].y();
    }
  }
  // measured dry (no fluid beside it) only above d: below d the inlet always passes its flux
  std::vector<char> all_dry(d.mesh.n_vertices(), 1);
  open.set_dry(all_dry);
  for (std::size_t b = 0; b < p.size(); ++b) {
    if (open.is_open_vertex(b)) {
      EXPECT_EQ(open.is_dry(b), p.position[b].y() > 0.63) << p.position[b].y();
    }
  }
}

TEST(LogLawInlet, ATimeTableScalesTheProfileAndTheSceneIsChecked) {
  std::string ramp = kLogLawInlet;
  ramp.replace(ramp.find("speed = 0.2"), 11, "speed = [[0.0, 0.0], [1.0, 0.2]]");
  const Scene scene = parse_scene(ramp, "inlet.toml");
  EXPECT_EQ(scene.boundaries.at(1).opening.mean_speed(), 0.2);
  auto d = discretise_scene(scene);
  d.refresh();
  OpenBoundaries2D open(d, kRho, Vec2(0.0, -9.81), 0.1);
  open.set_time(0.25);
  open.impose_vertex_velocities();
  auto& p = d.particles;
  for (std::size_t b = 0; b < p.size(); ++b) {
    if (open.is_open_vertex(b)) p.volume[b] = 0.0;
  }
  open.exchange_mass(1e-3);
  EXPECT_NEAR(open.ledger().at(0).mass_in, kRho * 1e-3 * 0.05 * 0.63, 1e-12);
  // bad input: a log-law inlet without depth, with a speed <= 0, with amplitude, in an operator scene
  std::string no_depth = kLogLawInlet;
  no_depth.erase(no_depth.find("depth = 0.63"), 12);
  EXPECT_THROW(parse_scene(no_depth, "inlet.toml"), InputError);
  EXPECT_THROW(parse_scene(kLogLawInlet, "inlet.toml", {"boundary.1.speed=0.0"}), InputError);
  EXPECT_THROW(parse_scene(kLogLawInlet, "inlet.toml", {"boundary.1.amplitude=0.1"}), InputError);
  std::string no_flow = kLogLawInlet.substr(0, kLogLawInlet.find("[fluid_properties]"));
  EXPECT_THROW(parse_scene(no_flow, "inlet.toml"), InputError);
}

}  // namespace
}  // namespace sluice
