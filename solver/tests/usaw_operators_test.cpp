// USAW operators (eqs 5, 9, 10, 12): exactness on constant and linear fields, antisymmetry of the
// pair terms, and one implementation for scalar and vector fields.
#include "usaw_operators.hpp"

#include <gtest/gtest.h>

#include <iostream>
#include <random>

#include "lattice_fill_2d.hpp"
#include "usaw_discretisation_2d.hpp"

namespace sluice {
namespace {

// The unit box of walls, filled with water up to y = level (a free surface below 1).
UsawDiscretisation2D square(double dr, double h_over_dr, double perturbation = 0.0, double level = 1.0) {
  const std::vector<PolylineSpec> walls = {{"walls", {{0, 0}, {1, 0}, {1, 1}, {0, 1}}, true, BoundaryKind::wall, true, {}, {}, {}}};
  const std::vector<FluidRegionSpec> water = {{"water", {{0, 0}, {1, 0}, {1, level}, {0, level}}}};
  auto mesh = build_boundary_mesh_2d(walls, dr, "t");
  LatticeOptions options;
  options.perturbation = perturbation;
  const auto fluid = fill_fluid_2d(water, mesh, dr, options, "t");
  return make_usaw_discretisation_2d(std::move(mesh), fluid, dr, dr * h_over_dr, "t");
}

bool bulk(const UsawDiscretisation2D& d, std::size_t a) {
  return d.particles.kind[a] == ParticleKind::free && d.segment_pairs.of(a).empty();
}

template <class F>
std::vector<double> sample(const UsawDiscretisation2D& d, F&& f) {
  std::vector<double> out(d.particles.size());
  for (std::size_t a = 0; a < out.size(); ++a) out[a] = f(d.particles.position[a]);
  return out;
}

TEST(UsawOperators, ConstantsGiveZeroGradientDivergenceAndLaplacian) {
  const auto d = square(0.05, 2.0);
  const auto u = d.view();
  const std::vector<double> one(d.particles.size(), 1.0), one_s(d.mesh.n_segments(), 1.0), zero_s(d.mesh.n_segments(), 0.0);
  const std::vector<Vec2> c(d.particles.size(), Vec2(0.3, -1.2)), c_s(d.mesh.n_segments(), Vec2(0.3, -1.2));
  for (std::size_t a = 0; a < d.particles.size(); ++a) {
    if (d.particles.kind[a] != ParticleKind::free) continue;
    // G-, D and L of a constant vanish identically: every pair and boundary term is zero.
    EXPECT_EQ((gradient_minus<2, double>(u, one, one_s, a).norm()), 0.0);
    EXPECT_EQ(divergence<2>(u, c, c_s, a), 0.0);
    EXPECT_EQ((laplacian<2, double>(u, one, zero_s, a)), 0.0);
    // G+ of a constant vanishes in the bulk by the lattice's symmetry.
    if (bulk(d, a)) {
      EXPECT_NEAR((gradient_plus<2, double>(u, one, one_s, a).norm()), 0.0, 1e-10);
    }
  }
}

TEST(UsawOperators, LinearFieldsInTheBulk) {
  const auto d = square(0.025, 2.0);
  const auto u = d.view();
  const Vec2 g(0.7, -0.4);
  const auto phi = sample(d, [&](const Vec2& x) { return g.dot(x); });
  const std::vector<double> phi_s(d.mesh.n_segments(), 0.0), dn_s(d.mesh.n_segments(), 0.0);
  Mat<2> M;
  M << 0.5, 1.5, -0.25, 2.0;
  std::vector<Vec2> A(d.particles.size());
  for (std::size_t a = 0; a < A.size(); ++a) A[a] = M * d.particles.position[a];
  const std::vector<Vec2> A_s(d.mesh.n_segments(), Vec2::Zero());
  int n_bulk = 0;
  for (std::size_t a = 0; a < d.particles.size(); ++a) {
    if (!bulk(d, a)) continue;
    ++n_bulk;
    // L of a linear field: the pair terms are odd on the lattice and cancel.
    EXPECT_NEAR((laplacian<2, double>(u, phi, dn_s, a)), 0.0, 1e-9);
    // D and G of a linear field equal tr(M) and g times the lattice moment
    // m = -(1/2) sum_b V_b w'(r_ab) r_ab, computed here directly; m -> 1 as h/dr grows.
    double m = 0.0;
    for (int b : d.particle_pairs.of(a)) {
      const Vec2 r = d.particles.position[a] - d.particles.position[b];
      m -= 0.5 * d.particles.volume[b] * d.kernel.dw_over_r(r.norm()) * r.squaredNorm();
    }
    EXPECT_NEAR(m, 1.0, 2e-3);
    EXPECT_NEAR(divergence<2>(u, A, A_s, a), M.trace() * m, 1e-10);
    EXPECT_NEAR((gradient_minus<2, double>(u, phi, phi_s, a) - m * g).norm(), 0.0, 1e-10);
    EXPECT_NEAR((gradient_plus<2, double>(u, phi, phi_s, a) - m * g).norm(), 0.0, 1e-10);
  }
  EXPECT_GT(n_bulk, 100);
}

TEST(UsawOperators, PairTermsAreAntisymmetric) {
  // sum_a V_a (pair part)_a = 0 for G+ and for L with the arithmetic-mean B, for any field.
  const auto d = square(0.05, 1.7, 0.2);
  const auto u = d.view();
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> r(-1.0, 1.0);
  std::vector<double> A(d.particles.size()), B(d.particles.size());
  for (std::size_t a = 0; a < A.size(); ++a) A[a] = r(rng), B[a] = 1.5 + r(rng);
  Vec2 grad_sum = Vec2::Zero();
  double lap_sum = 0.0, scale = 0.0;
  for (std::size_t a = 0; a < d.particles.size(); ++a) {
    const Vec2 g = d.particles.volume[a] * gradient_plus_pairs<2, double>(u, A, a);
    const double l = d.particles.volume[a] * laplacian_pairs<2, double>(u, B, A, a);
    grad_sum += g;
    lap_sum += l;
    scale += std::abs(l);
  }
  EXPECT_NEAR(grad_sum.norm(), 0.0, 1e-12 * scale);
  EXPECT_NEAR(lap_sum, 0.0, 1e-12 * scale);
  EXPECT_GT(scale, 1.0);
}

TEST(UsawOperators, VectorFieldsUseTheScalarFormulaPerComponent) {
  const auto d = square(0.05, 2.0);
  const auto u = d.view();
  const auto fx = sample(d, [](const Vec2& x) { return std::sin(3 * x.x()) * x.y(); });
  const auto fy = sample(d, [](const Vec2& x) { return x.x() * x.x() - x.y(); });
  std::vector<Vec2> f(fx.size());
  for (std::size_t a = 0; a < f.size(); ++a) f[a] = {fx[a], fy[a]};
  std::vector<double> nx(d.mesh.n_segments()), ny(d.mesh.n_segments());
  std::vector<Vec2> n(d.mesh.n_segments());
  for (std::size_t s = 0; s < n.size(); ++s) nx[s] = 0.1 * s, ny[s] = -0.2 * s, n[s] = {nx[s], ny[s]};
  for (std::size_t a = 0; a < d.particles.size(); a += 7) {
    const Vec2 lv = laplacian<2, Vec2>(u, f, n, a);
    EXPECT_NEAR(lv.x(), (laplacian<2, double>(u, fx, nx, a)), 1e-12 * (1 + std::abs(lv.x())));
    EXPECT_NEAR(lv.y(), (laplacian<2, double>(u, fy, ny, a)), 1e-12 * (1 + std::abs(lv.y())));
    const Mat<2> gv = gradient_minus<2, Vec2>(u, f, n, a);
    EXPECT_NEAR((gv.row(0).transpose() - gradient_minus<2, double>(u, fx, nx, a)).norm(), 0.0, 1e-12 * (1 + gv.norm()));
    EXPECT_NEAR((gv.row(1).transpose() - gradient_minus<2, double>(u, fy, ny, a)).norm(), 0.0, 1e-12 * (1 + gv.norm()));
  }
}

// Near walls the boundary terms carry the truncated part of the kernel: G+ of a constant is
// 2 (sum_b V_b grad w_ab - grad gamma_a) / gamma_a, the (small) mismatch of the particle sum with
// the exact boundary integral, and D, G- of linear fields keep only lattice errors.
TEST(UsawOperators, BoundaryTermsBalanceTheTruncatedSums) {
  const auto d = square(0.02, 2.0);
  const auto u = d.view();
  const std::vector<double> one(d.particles.size(), 1.0), one_s(d.mesh.n_segments(), 1.0);
  Mat<2> M;
  M << 0.5, 1.5, -0.25, 2.0;
  std::vector<Vec2> A(d.particles.size()), A_s(d.mesh.n_segments());
  std::vector<double> phi(d.particles.size()), phi_s(d.mesh.n_segments());
  const Vec2 g(0.7, -0.4);
  for (std::size_t a = 0; a < A.size(); ++a) A[a] = M * d.particles.position[a], phi[a] = g.dot(d.particles.position[a]);
  for (std::size_t s = 0; s < A_s.size(); ++s) A_s[s] = M * d.mesh.segment_midpoint(s), phi_s[s] = g.dot(d.mesh.segment_midpoint(s));
  double worst_gplus = 0.0, worst_div = 0.0, worst_gminus = 0.0;
  for (std::size_t a = 0; a < d.particles.size(); ++a) {
    if (d.particles.kind[a] != ParticleKind::free || bulk(d, a)) continue;
    Vec2 grad_gamma = Vec2::Zero();
    for (std::size_t k = d.segment_pairs.offset[a]; k < d.segment_pairs.offset[a + 1]; ++k) grad_gamma += d.grad_gamma[k];
    const double scale = 2.0 * grad_gamma.norm() / d.particles.gamma[a];
    if (scale * d.kernel.h() < 0.1) continue;
    worst_gplus = std::max(worst_gplus, gradient_plus<2, double>(u, one, one_s, a).norm() / scale);
    worst_div = std::max(worst_div, std::abs(divergence<2>(u, A, A_s, a) - M.trace()) / M.trace());
    worst_gminus = std::max(worst_gminus, (gradient_minus<2, double>(u, phi, phi_s, a) - g).norm() / g.norm());
  }
  // The particle sum misses the exact integral by a lattice error, a fraction of the boundary
  // term it cancels (18% at the worst corner particle here); a wrong sign would make it 2.
  EXPECT_LT(worst_gplus, 0.5);
  // No zero-order term: a few percent of lattice error (2-3% here); a wrong sign gives O(1).
  EXPECT_LT(worst_div, 0.1);
  EXPECT_LT(worst_gminus, 0.1);
  std::cout << "worst relative wall-layer errors: G+(1) " << worst_gplus << ", D(Mx) " << worst_div
            << ", G-(g.x) " << worst_gminus << "\n";
}

// A box of walls half filled: the kernel is truncated by the walls below and at the sides and by
// the free surface at y = 0.5, on a perturbed lattice.
UsawDiscretisation2D half_filled_box(double dr, double perturbation) { return square(dr, 2.0, perturbation, 0.5); }

TEST(UsawOperators, RenormalisedGradientIsExactOnLinearFieldsAtWallsAndTheFreeSurface) {
  const auto d = half_filled_box(0.025, 0.2);
  const auto u = d.view();
  const Vec2 g(0.7, -0.4);
  const auto phi = sample(d, [&](const Vec2& x) { return g.dot(x); });
  std::vector<double> phi_s(d.mesh.n_segments());
  for (std::size_t s = 0; s < phi_s.size(); ++s) phi_s[s] = g.dot(d.mesh.segment_midpoint(s));
  double worst = 0.0, worst_minus = 0.0;
  int checked = 0;
  for (std::size_t a = 0; a < d.particles.size(); ++a) {
    if (d.particles.kind[a] != ParticleKind::free) continue;
    const auto r_as = [&](int s) { return Vec2(d.particles.position[a] - d.mesh.segment_midpoint(static_cast<std::size_t>(s))); };
    worst = std::max(worst, (gradient_renormalised<2>(u, r_as, phi, phi_s, a) - g).norm() / g.norm());
    worst_minus = std::max(worst_minus, (gradient_minus<2, double>(u, phi, phi_s, a) - g).norm() / g.norm());
    ++checked;
  }
  EXPECT_GT(checked, 700);
  EXPECT_LT(worst, 1e-10);      // exact up to round-off, surface and corners included
  EXPECT_GT(worst_minus, 0.3);  // G- alone loses about half the gradient at the free surface
}

TEST(UsawOperators, ConcentrationDeficitMakesTheLaplacianExactOnLinearFields) {
  // With the exact Neumann data g . n_s, eq. (12) on g . x leaves 2 g . d_a / gamma_a: subtracting it
  // is exact at walls and at the free surface; without it the free-surface rows are off by O(|g| / h).
  const auto d = half_filled_box(0.025, 0.2);
  const auto u = d.view();
  const Vec2 g(0.7, -0.4);
  const auto phi = sample(d, [&](const Vec2& x) { return g.dot(x); });
  std::vector<double> dphidn(d.mesh.n_segments());
  for (std::size_t s = 0; s < dphidn.size(); ++s) dphidn[s] = g.dot(d.mesh.segment_normal[s]);
  double worst = 0.0, worst_plain = 0.0;
  for (std::size_t a = 0; a < d.particles.size(); ++a) {
    const double plain = laplacian<2, double>(u, phi, dphidn, a);
    worst_plain = std::max(worst_plain, std::abs(plain));
    worst = std::max(worst, std::abs(plain - 2.0 * g.dot(concentration_deficit<2>(u, a)) / d.particles.gamma[a]));
  }
  const double scale = g.norm() / d.kernel.h();
  EXPECT_LT(worst, 1e-9 * scale);
  EXPECT_GT(worst_plain, 0.3 * scale);
}

// Energy stability of the projection (Cummins & Rudman 1999): with the gamma-weighted volumes as
// inner product, sum_a V_a gamma_a u_a . G{p}_a = -sum_a V_a gamma_a p_a D{u}_a makes the pressure
// do no net work, so repeated projections cannot feed kinetic energy. For G+ (eq. 5) and D (eq. 10)
// the pair sums cancel exactly (w_ab symmetric, grad w_ab antisymmetric) and the segment sums leave
// -sum_a V_a sum_s (p_s u_a + p_a u_s) . grad gamma_as, zero with u and p zero on the walls.
// G- (eq. 9) and its renormalised form, which the velocity correction uses because they are exact
// on linear fields, are not the adjoint: their mismatch is what a projection can inject per step.
// With positions frozen and gravity off, repeated projections on a disordered still-water strip at
// nu = 1e-6 grow E_k from 4.8e-2 to 8.0e-2 J/m in 77 steps with the renormalised G- and decay
// with G+ (hydrostatic_tank/README.md).
TEST(UsawOperators, GradientPlusIsTheNegativeAdjointOfTheDivergence) {
  const auto d = half_filled_box(0.025, 0.2);
  const auto u = d.view();
  const auto& p = d.particles;
  std::mt19937 random(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<double> pressure(p.size(), 0.0);
  std::vector<Vec2> velocity(p.size(), Vec2::Zero());
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (p.kind[a] != ParticleKind::free) continue;  // u = p = 0 on the wall vertices
    pressure[a] = uniform(random);
    velocity[a] = Vec2(uniform(random), uniform(random));
  }
  const std::vector<double> pressure_s(d.mesh.n_segments(), 0.0);
  const std::vector<Vec2> velocity_s(d.mesh.n_segments(), Vec2::Zero());
  double work_plus = 0.0, work_minus = 0.0, work_renormalised = 0.0, divergence_work = 0.0, scale = 0.0;
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (p.kind[a] != ParticleKind::free) continue;
    const double weight = p.volume[a] * p.gamma[a];
    const auto r_as = [&](int s) { return Vec2(p.position[a] - d.mesh.segment_midpoint(static_cast<std::size_t>(s))); };
    const Vec2 g_plus = gradient_plus<2, double>(u, pressure, pressure_s, a);
    work_plus += weight * velocity[a].dot(g_plus);
    work_minus += weight * velocity[a].dot(gradient_minus<2, double>(u, pressure, pressure_s, a));
    work_renormalised += weight * velocity[a].dot(gradient_renormalised<2>(u, r_as, pressure, pressure_s, a));
    divergence_work += weight * pressure[a] * divergence<2>(u, velocity, velocity_s, a);
    scale += weight * velocity[a].norm() * g_plus.norm();
  }
  // derived: an algebraic identity, exact up to the round-off of about 1e3 sums of 1e2 terms
  EXPECT_LT(std::abs(work_plus + divergence_work), 1e-12 * scale);
  // the pairs that are not adjoint miss by a finite part of the work (measured 0.034 for G- and
  // 0.044 for its renormalised form on this box)
  const double miss_minus = std::abs(work_minus + divergence_work) / scale;
  const double miss_renormalised = std::abs(work_renormalised + divergence_work) / scale;
  EXPECT_GT(miss_minus, 1e-3);
  EXPECT_GT(miss_renormalised, 1e-3);
  std::cout << "adjoint mismatch / work scale: G+ " << std::abs(work_plus + divergence_work) / scale
            << ", G- " << miss_minus << ", G- renormalised " << miss_renormalised << "\n";
}

TEST(UsawOperators, NeumannDataEntersTheLaplacian) {
  // phi = y near the bottom wall: exact Neumann data (dphi/dn = 1 on the bottom, n = +y) cancels
  // the truncated pair sum; dropping it leaves an error of order |grad phi| / h.
  const auto d = square(0.02, 2.0);
  const auto u = d.view();
  const auto phi = sample(d, [](const Vec2& x) { return x.y(); });
  std::vector<double> exact(d.mesh.n_segments()), none(d.mesh.n_segments(), 0.0);
  for (std::size_t s = 0; s < exact.size(); ++s) exact[s] = Vec2(0, 1).dot(d.mesh.segment_normal[s]);
  double err_exact = 0.0, err_none = 0.0;
  for (std::size_t a = 0; a < d.particles.size(); ++a) {
    const auto x = d.particles.position[a];
    if (d.particles.kind[a] != ParticleKind::free || x.x() < 0.3 || x.x() > 0.7 || x.y() > 0.3) continue;
    err_exact = std::max(err_exact, std::abs(laplacian<2, double>(u, phi, exact, a)));
    err_none = std::max(err_none, std::abs(laplacian<2, double>(u, phi, none, a)));
  }
  const double h = d.kernel.h();
  EXPECT_GT(err_none, 1.0 / h);
  EXPECT_LT(err_exact, 0.1 * err_none);
}

}  // namespace
}  // namespace sluice
