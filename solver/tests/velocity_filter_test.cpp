// The velocity filter (velocity_filter.hpp): it conserves momentum, leaves a uniform motion alone,
// never adds kinetic energy for eps <= 1 / max_a sum_b V_b w_ab, acts only on the surface layer when
// asked, and on a smooth field it is eps m_2 / 2 times its Laplacian.
#include "velocity_filter.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "lattice_fill_2d.hpp"
#include "usaw_discretisation_2d.hpp"

namespace sluice {
namespace {

constexpr double kDr = 0.05;

// The unit box of walls filled with water up to y = 0.6; its top row is the free surface.
UsawDiscretisation2D water_in_a_box() {
  const std::vector<PolylineSpec> walls = {
      {"walls", {{0, 0}, {1, 0}, {1, 1}, {0, 1}}, true, BoundaryKind::wall, true, {}, {}, {}}};
  const std::vector<FluidRegionSpec> water = {{"water", {{0, 0}, {1, 0}, {1, 0.6}, {0, 0.6}}}};
  auto mesh = build_boundary_mesh_2d(walls, kDr, "t");
  const auto fluid = fill_fluid_2d(water, mesh, kDr, LatticeOptions{}, "t");
  auto d = make_usaw_discretisation_2d(std::move(mesh), fluid, kDr, 2.0 * kDr, "t");
  auto& p = d.particles;
  double top = -1.0;
  for (std::size_t a = 0; a < p.size(); ++a)
    if (p.kind[a] == ParticleKind::free) top = std::max(top, p.position[a].y());
  for (std::size_t a = 0; a < p.size(); ++a)
    p.free_surface[a] = p.kind[a] == ParticleKind::free && p.position[a].y() > top - 0.5 * kDr ? 1 : 0;
  return d;
}

std::vector<Vec2> random_velocities(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vec2> v(n);
  for (auto& x : v) x = Vec2(u(rng), u(rng));
  return v;
}

Vec2 momentum(const Particles<2>& p, const std::vector<Vec2>& u) {
  Vec2 m = Vec2::Zero();
  for (std::size_t a = 0; a < p.size(); ++a)
    if (p.kind[a] == ParticleKind::free) m += p.volume[a] * u[a];
  return m;
}

double kinetic(const Particles<2>& p, const std::vector<Vec2>& u) {
  double e = 0.0;
  for (std::size_t a = 0; a < p.size(); ++a)
    if (p.kind[a] == ParticleKind::free) e += 0.5 * p.volume[a] * u[a].squaredNorm();
  return e;
}

// max_a sum_{b != a} V_b w_ab over free pairs: the C of the energy bound.
double largest_neighbour_sum(const UsawDiscretisation2D& d) {
  const auto view = d.view();
  double c = 0.0;
  for (std::size_t a = 0; a < d.particles.size(); ++a) {
    if (d.particles.kind[a] != ParticleKind::free) continue;
    double s = 0.0;
    for (const int b : view.particle_pairs.of(a))
      if (d.particles.kind[static_cast<std::size_t>(b)] == ParticleKind::free)
        s += view.volume[static_cast<std::size_t>(b)] * view.kernel.w(view.r_ab(a, static_cast<std::size_t>(b)).norm());
    c = std::max(c, s);
  }
  return c;
}

const VelocityFilterRegion kRegions[] = {VelocityFilterRegion::everywhere, VelocityFilterRegion::surface_layer};

TEST(VelocityFilter, ConservesMomentumAndLeavesAUniformMotionAlone) {
  const auto d = water_in_a_box();
  std::vector<double> weight;
  std::vector<Vec2> change;
  for (const auto region : kRegions) {
    auto u = random_velocities(d.particles.size(), 3);
    const Vec2 before = momentum(d.particles, u);
    const int filtered = filter_velocities<2>(d.view(), d.particles, u, {0.3, region}, weight, change);
    EXPECT_GT(filtered, 0);
    // round-off of sums of about 400 terms of size V |u| = 2.5e-3
    EXPECT_LT((momentum(d.particles, u) - before).norm(), 1e-15 * 400);
    std::vector<Vec2> uniform(d.particles.size(), Vec2(0.7, -1.3));
    filter_velocities<2>(d.view(), d.particles, uniform, {0.3, region}, weight, change);
    for (const auto& x : uniform) EXPECT_EQ(x, Vec2(0.7, -1.3));
  }
}

TEST(VelocityFilter, NeverAddsKineticEnergyUpToTheDerivedCoefficient) {
  const auto d = water_in_a_box();
  const double c = largest_neighbour_sum(d);
  ASSERT_GT(c, 0.7);
  ASSERT_LT(c, 1.0);
  std::vector<double> weight;
  std::vector<Vec2> change;
  for (const auto region : kRegions) {
    for (const double eps : {0.05, 0.5, 1.0 / c}) {
      auto u = random_velocities(d.particles.size(), 7);
      const double before = kinetic(d.particles, u);
      filter_velocities<2>(d.view(), d.particles, u, {eps, region}, weight, change);
      EXPECT_LT(kinetic(d.particles, u), before) << "eps = " << eps;
    }
  }
  // The bound is not empty: well above 2 / C the filter overshoots and adds energy.
  auto u = random_velocities(d.particles.size(), 7);
  const double before = kinetic(d.particles, u);
  filter_velocities<2>(d.view(), d.particles, u, {3.0 / c, VelocityFilterRegion::everywhere}, weight, change);
  EXPECT_GT(kinetic(d.particles, u), before);
}

TEST(VelocityFilter, TheSurfaceLayerRegionLeavesTheBulkAlone) {
  const auto d = water_in_a_box();
  auto u = random_velocities(d.particles.size(), 11);
  const auto original = u;
  std::vector<double> weight;
  std::vector<Vec2> change;
  filter_velocities<2>(d.view(), d.particles, u, {0.3, VelocityFilterRegion::surface_layer}, weight, change);
  const double support = d.kernel.support();
  int changed_at_surface = 0;
  for (std::size_t a = 0; a < d.particles.size(); ++a) {
    if (d.particles.kind[a] != ParticleKind::free) continue;
    const double depth = 0.6 - d.particles.position[a].y();
    // phi_b = 1 reaches one support below the surface row (its neighbours), phi_ab one more
    if (depth > 0.5 * kDr + 2.0 * support + 1e-9) {
      EXPECT_EQ(u[a], original[a]) << "a particle at depth " << depth;
    }
    if (d.particles.free_surface[a] && u[a] != original[a]) ++changed_at_surface;
  }
  EXPECT_GT(changed_at_surface, 15);  // the surface row: 20 particles
}

// On u = (y^2, 0), away from walls and the surface, du_a = eps sum_b V_b w_ab (r_b - r_a)_y^2
// = eps m_2 to the lattice's quadrature error; m_2 = int w y^2 dA = 0.278 h^2 (0.27778 for the 2-D
// Wendland C2 kernel). The lattice sum of a smooth kernel with h = 2 dr is within 0.5 % of the
// integral (measured: the kernel's own sum of V_b w_ab is 1 to 2e-3).
TEST(VelocityFilter, OnASmoothFieldItIsALaplacian) {
  auto d = water_in_a_box();
  std::vector<Vec2> u(d.particles.size());
  for (std::size_t a = 0; a < u.size(); ++a) u[a] = Vec2(std::pow(d.particles.position[a].y(), 2), 0.0);
  std::vector<double> weight;
  std::vector<Vec2> change;
  const double eps = 0.1;
  filter_velocities<2>(d.view(), d.particles, u, {eps, VelocityFilterRegion::everywhere}, weight, change);
  const double h = d.kernel.h(), expected = eps * (5.0 / 18.0) * h * h;
  int checked = 0;
  for (std::size_t a = 0; a < d.particles.size(); ++a) {
    const Vec2 r = d.particles.position[a];
    if (d.particles.kind[a] != ParticleKind::free || r.x() < 0.3 || r.x() > 0.7 || r.y() < 0.2 || r.y() > 0.4) continue;
    EXPECT_NEAR(change[a].x(), expected, 5e-3 * expected);
    EXPECT_NEAR(change[a].y(), 0.0, 1e-12);
    ++checked;
  }
  EXPECT_GT(checked, 10);
}

}  // namespace
}  // namespace sluice
