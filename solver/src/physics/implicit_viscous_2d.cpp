// The implicit viscous step; see implicit_viscous_2d.hpp for the matrix and its right-hand side.
#include "implicit_viscous_2d.hpp"

#include <algorithm>
#include <cmath>

namespace sluice {

void assemble_implicit_viscous_2d(const UsawDiscretisation2D& disc, std::span<const Vec2> velocity,
                                  std::span<const Vec2> explicit_part, double nu, double dt, double dr,
                                  ImplicitViscousSystem& system) {
  const auto& p = disc.particles;
  const auto view = disc.view();
  const auto n = p.size();
  SparseSystemBuilder builder(static_cast<int>(n), static_cast<std::int64_t>(disc.particle_pairs.index.size() + n));
  system.rhs_x.assign(n, 0.0);
  system.rhs_y.assign(n, 0.0);
  for (std::size_t a = 0; a < n; ++a) {
    builder.begin_row();
    if (p.kind[a] != ParticleKind::free) {
      builder.add(static_cast<int>(a), 1.0);
      builder.end_row();
      system.rhs_x[a] = velocity[a].x();
      system.rhs_y[a] = velocity[a].y();
      continue;
    }
    const double d = dt * nu / p.gamma[a];
    double diagonal = 0.0;  // sum of the -c_ab and the wall terms, times d below
    Vec2 known = Vec2::Zero();
    for (const int b : disc.particle_pairs.of(a)) {
      const auto ub = static_cast<std::size_t>(b);
      if (ub == a) continue;  // c_aa (u_a - u_a) = 0
      const double c = p.volume[ub] * 2.0 * disc.kernel.dw_over_r(view.r_ab(a, ub).norm());
      diagonal -= c;
      if (p.kind[ub] == ParticleKind::free) {
        builder.add(b, d * c);
      } else {
        known -= c * velocity[ub];
      }
    }
    const auto segments = disc.segment_pairs.of(a);
    const std::size_t first = disc.segment_pairs.offset[a];
    for (std::size_t k = 0; k < segments.size(); ++k) {
      const int s = segments[k];
      const BoundaryKind kind = disc.mesh.segment_kind[s];
      if (kind == BoundaryKind::pressure) continue;  // (du/dn)_s = 0, eq. (25)
      // as wall_shear_2d (viscous_term_2d.hpp): dr_as = max(r_as . n_s, dr), eq. (21)
      const double normal_distance = disc.r_a_to_segment_start(a, s).dot(disc.mesh.segment_normal[s]);
      const double weight = 2.0 * disc.grad_gamma[first + k].norm() / std::max(normal_distance, dr);
      Vec2 u_s = disc.mesh.segment_wall_velocity[s];
      if (kind == BoundaryKind::velocity) {
        const auto [v0, v1] = disc.mesh.segment_vertices[s];
        u_s = 0.5 * (velocity[disc.particle_of_vertex[v0]] + velocity[disc.particle_of_vertex[v1]]);
      }
      diagonal += weight;
      known += weight * u_s;
    }
    builder.add(static_cast<int>(a), 1.0 + d * diagonal);
    builder.end_row();
    const Vec2 rhs = explicit_part[a] + d * known;
    system.rhs_x[a] = rhs.x();
    system.rhs_y[a] = rhs.y();
  }
  system.matrix = builder.finish();
}

SolveReport solve_implicit_viscous_2d(LinearSolver& solver, const ImplicitViscousSystem& system,
                                      std::span<Vec2> v) {
  const auto n = v.size();
  std::vector<double> x(n), y(n);
  for (std::size_t a = 0; a < n; ++a) {
    x[a] = v[a].x();
    y[a] = v[a].y();
  }
  SolveReport report = solver.solve(system.matrix, system.rhs_x, x);
  if (!report.converged) {
    report.message = "x component: " + report.message;
    return report;
  }
  const SolveReport report_y = solver.solve(system.matrix, system.rhs_y, y);
  if (!report_y.converged) {
    SolveReport failed = report_y;
    failed.message = "y component: " + report_y.message;
    failed.iterations += report.iterations;
    return failed;
  }
  report.iterations += report_y.iterations;
  report.seconds += report_y.seconds;
  report.relative_residual = std::max(report.relative_residual, report_y.relative_residual);
  for (std::size_t a = 0; a < n; ++a) v[a] = Vec2(x[a], y[a]);
  return report;
}

LinearSolverOptions implicit_viscous_solver_options() {
  LinearSolverOptions options;
  options.kind = LinearSolverKind::bicgstab;
  options.preconditioner = PreconditionerKind::jacobi;
  options.tolerance = 1e-10;
  options.max_iterations = 1000;
  return options;
}

}  // namespace sluice
