// The PPE's assembly (eqs 27-29, ppe_assembly_2d.hpp): its rows are -gamma_a times the USAW
// Laplacian (eq. 12), the pressure at rest solves every assembled row exactly when the Laplacian is
// made consistent, free-surface rows are p = 0, and a closed box pins one row.
#include "ppe_assembly_2d.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "lattice_fill_2d.hpp"
#include "usaw_operators.hpp"

namespace sluice {
namespace {

constexpr double kRho = 1000.0;
constexpr double kDt = 1e-3;
const Vec2 kGravity(0.0, -9.81);

// The unit box of walls, filled with water up to y = level.
UsawDiscretisation2D box(double dr, double level) {
  const std::vector<PolylineSpec> walls = {
      {"walls", {{0, 0}, {1, 0}, {1, 1}, {0, 1}}, true, BoundaryKind::wall, true, {}, {}, {}}};
  const std::vector<FluidRegionSpec> water = {{"water", {{0, 0}, {1, 0}, {1, level}, {0, level}}}};
  auto mesh = build_boundary_mesh_2d(walls, dr, "t");
  const auto fluid = fill_fluid_2d(water, mesh, dr, LatticeOptions{}, "t");
  return make_usaw_discretisation_2d(std::move(mesh), fluid, dr, 2.0 * dr, "t");
}

// The top row of the water is the free surface.
void mark_top_row(UsawDiscretisation2D& d, double dr) {
  auto& p = d.particles;
  double top = -1.0;
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (p.kind[a] == ParticleKind::free) top = std::max(top, p.position[a].y());
  }
  for (std::size_t a = 0; a < p.size(); ++a) {
    p.free_surface[a] =
        p.kind[a] == ParticleKind::free && p.position[a].y() > top - 0.5 * dr ? 1 : 0;
  }
}

// (A x)_a and sum_k |A_ak x_k|, the scale its round-off is measured against.
std::pair<double, double> row_times(const SparseSystem& A, const std::vector<double>& x,
                                    std::size_t a) {
  double sum = 0.0, scale = 0.0;
  for (auto k = A.row_start[a]; k < A.row_start[a + 1]; ++k) {
    const double term = A.value[k] * x[static_cast<std::size_t>(A.column[k])];
    sum += term;
    scale += std::abs(term);
  }
  return {sum, scale};
}

bool identity_row(const SparseSystem& A, std::size_t a) {
  return A.row_start[a + 1] - A.row_start[a] == 1 &&
         A.column[A.row_start[a]] == static_cast<int>(a) && A.value[A.row_start[a]] == 1.0;
}

struct AtRest {
  std::vector<Vec2> predicted;  // v~ = dt g on every particle, as after the prediction at rest
  std::vector<Vec2> previous_gradient;  // G{p^n} = rho g, the hydrostatic gradient
  std::vector<double> hydrostatic;      // p = rho |g| (level - y)
};

AtRest at_rest(const UsawDiscretisation2D& d, double level) {
  const auto& p = d.particles;
  AtRest s;
  s.predicted.assign(p.size(), kDt * kGravity);
  s.previous_gradient.assign(p.size(), kRho * kGravity);
  for (std::size_t a = 0; a < p.size(); ++a)
    s.hydrostatic.push_back(kRho * kGravity.norm() * (level - p.position[a].y()));
  return s;
}

// The PPE of the box at rest (water up to level), assembled with the given options.
PressurePoissonSystem assembled_at_rest(UsawDiscretisation2D& d, double level, double dr,
                                        const PressureOptions& options = {}) {
  const OpenBoundaries2D openings(d, kRho, kGravity, dr);
  const AtRest s = at_rest(d, level);
  PressurePoissonSystem system;
  assemble_pressure_poisson_2d(d, openings, options, kRho, kDt, dr, s.predicted,
                               s.previous_gradient, system);
  return system;
}

// The largest |A p - B| / scale over the rows that are assembled (not of known pressure).
double worst_hydrostatic_residual(UsawDiscretisation2D& d, double level, bool consistent) {
  PressureOptions options;
  options.consistent_laplacian = consistent;
  const AtRest s = at_rest(d, level);
  const PressurePoissonSystem system = assembled_at_rest(d, level, 0.05, options);
  double worst = 0.0;
  for (std::size_t a = 0; a < d.particles.size(); ++a) {
    if (system.known_pressure[a]) continue;
    const auto [Ap, scale] = row_times(system.matrix, s.hydrostatic, a);
    worst = std::max(worst, std::abs(Ap - system.rhs[a]) / (scale + std::abs(system.rhs[a])));
  }
  return worst;
}

TEST(PpeAssembly2D, HydrostaticPressureSolvesEveryAssembledRowWithTheConsistentLaplacian) {
  // At rest the wall condition is (dp/dn)_s = rho g . n_s (eq. 14 with v~_s = dt g) and D{v~} = 0;
  // the pair sum of a linear field c . r is -2 c . sum_b V_b grad w_ab, which the wall terms and
  // -2 G{p^n} . d_a match exactly, at walls and next to the free surface alike.
  const double level = 0.6;
  auto d = box(0.05, level);
  mark_top_row(d, 0.05);
  EXPECT_LT(worst_hydrostatic_residual(d, level, true), 1e-12);
  // Without the correction the rows next to the free surface miss by the concentration deficit.
  EXPECT_GT(worst_hydrostatic_residual(d, level, false), 1e-2);
}

TEST(PpeAssembly2D,
     RowsAreMinusTheUsawPairLaplacianAndMinusItsLatticeMomentTimesTheLaplacianInTheBulk) {
  const double level = 0.6, dr = 0.025;
  auto d = box(dr, level);
  mark_top_row(d, dr);
  const PressurePoissonSystem system = assembled_at_rest(d, level, dr);
  const auto& p = d.particles;
  // Whole lattice within the support 2h = 4 dr: no wall, and below it the free surface at level.
  const auto bulk = [&](std::size_t a) {
    return p.kind[a] == ParticleKind::free && d.segment_pairs.of(a).empty() &&
           p.position[a].y() < level - 4.5 * dr;
  };
  // phi = 0.7 x^2 - 0.3 x y + 1.1 y^2 + 0.2 x: Laplacian 2 (0.7 + 1.1) = 3.6.
  std::vector<double> phi;
  for (const Vec2& x : p.position)
    phi.push_back(0.7 * x.x() * x.x() - 0.3 * x.x() * x.y() + 1.1 * x.y() * x.y() + 0.2 * x.x());
  const auto view = d.view();
  int n_rows = 0, n_bulk = 0;
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (system.known_pressure[a]) continue;
    ++n_rows;
    const auto [Aphi, scale] = row_times(system.matrix, phi, a);
    EXPECT_NEAR(Aphi, (-laplacian_pairs<2, double>(view, {}, phi, a)), 1e-12 * scale)
        << "row " << a;
    if (!bulk(a)) continue;
    // In the bulk the odd lattice sums vanish and the even ones give m Laplacian, with the lattice
    // moment m = -(1/2) sum_b V_b w'(r_ab) r_ab (1 as h/dr grows).
    ++n_bulk;
    double m = 0.0;
    for (const int b : d.particle_pairs.of(a)) {
      const Vec2 r = view.r_ab(a, static_cast<std::size_t>(b));
      m -= 0.5 * p.volume[b] * d.kernel.dw_over_r(r.norm()) * r.squaredNorm();
    }
    EXPECT_NEAR(Aphi, -m * 3.6, 1e-9 * scale) << "row " << a;
  }
  EXPECT_GT(n_bulk, 200);
  EXPECT_GT(n_rows, n_bulk);
}

TEST(PpeAssembly2D, FreeSurfaceRowsArePZeroAndAClosedBoxPinsOneRow) {
  const double dr = 0.05;
  {
    const double level = 0.6;
    auto d = box(dr, level);
    mark_top_row(d, dr);
    const PressurePoissonSystem system = assembled_at_rest(d, level, dr);
    EXPECT_FALSE(system.pinned_row.has_value());
    int n_surface = 0;
    for (std::size_t a = 0; a < d.particles.size(); ++a) {
      EXPECT_EQ(system.known_pressure[a], d.particles.free_surface[a]);
      if (!d.particles.free_surface[a]) continue;
      ++n_surface;
      EXPECT_TRUE(identity_row(system.matrix, a)) << "row " << a;
      EXPECT_EQ(system.rhs[a], 0.0);
    }
    EXPECT_EQ(n_surface, 19);  // one row of the lattice, x = dr to 1 - dr
  }
  {
    auto d = box(dr, 1.0);  // full: walls all round, no free surface
    const PressurePoissonSystem system = assembled_at_rest(d, 1.0, dr);
    ASSERT_TRUE(system.pinned_row.has_value());
    const std::size_t pinned = *system.pinned_row;
    EXPECT_TRUE(identity_row(system.matrix, pinned));
    EXPECT_EQ(system.rhs[pinned], 0.0);
    for (std::size_t a = 0; a < d.particles.size(); ++a) {
      EXPECT_EQ(system.known_pressure[a], 0);
      if (a != pinned) {
        EXPECT_FALSE(identity_row(system.matrix, a)) << "row " << a;
      }
    }
  }
}

}  // namespace
}  // namespace sluice
