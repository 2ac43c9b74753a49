// The PPE's assembly; see ppe_assembly_2d.hpp for the equations.
#include "ppe_assembly_2d.hpp"

#include <algorithm>
#include <cstdint>
#include <utility>

#include "usaw_operators.hpp"

namespace sluice {
namespace {

bool is_free(const Particles<2>& p, std::size_t a) { return p.kind[a] == ParticleKind::free; }

// With Neumann conditions only, the matrix below (rows sum_b V_b K_ab (p_a - p_b), K symmetric)
// has the volumes V as its left null vector, so the system is solvable only if sum_a V_a rhs_a = 0.
// Discretely that holds only approximately; pinning one particle without this correction puts the
// whole residue at that particle (a pressure spike of about 2 rho g H next to it, measured).
// Removing the mean as a uniform source gamma_a lambda spreads it instead.
void remove_incompatible_mean(const Particles<2>& p, std::vector<double>& rhs) {
  double weighted = 0.0, weight = 0.0;
  for (std::size_t a = 0; a < p.size(); ++a) {
    weighted += p.volume[a] * rhs[a];
    weight += p.volume[a] * p.gamma[a];
  }
  const double lambda = weighted / weight;
  for (std::size_t a = 0; a < p.size(); ++a) rhs[a] -= p.gamma[a] * lambda;
}

}  // namespace

void assemble_pressure_poisson_2d(const UsawDiscretisation2D& disc,
                                  const OpenBoundaries2D& openings, const PressureOptions& options,
                                  double rho, double dt, double dr, std::span<const Vec2> predicted,
                                  std::span<const Vec2> previous_gradient,
                                  PressurePoissonSystem& system) {
  const auto& p = disc.particles;
  const auto view = disc.view();
  const auto n_rows = p.size();
  const auto& mesh = disc.mesh;
  std::vector<Vec2> v_s(mesh.n_segments());
  std::vector<double> dpdn_s(mesh.n_segments());
  for (std::size_t s = 0; s < mesh.n_segments(); ++s) {
    const auto [v0, v1] = mesh.segment_vertices[s];
    v_s[s] =
        0.5 * (predicted[disc.particle_of_vertex[v0]] + predicted[disc.particle_of_vertex[v1]]);
    // eq. (14) on walls, (dp/dn)_s = rho/dt (v~_s - v_wall) . n_s with v_wall the mean of the
    // vertices' wall velocities (zero at rest; tangential, so its part is round-off: the scene
    // refuses a normal component and a corner vertex between walls of different velocities is
    // at rest, boundary_mesh_2d.hpp); (dp/dn)_s = 0 on velocity openings (eq. 19); pressure
    // openings enter the matrix below (eq. 28)
    if (mesh.segment_kind[s] == BoundaryKind::wall) {
      const Vec2 v_wall = 0.5 * (mesh.vertex_wall_velocity[v0] + mesh.vertex_wall_velocity[v1]);
      dpdn_s[s] = rho / dt * (v_s[s] - v_wall).dot(mesh.segment_normal[s]);
    } else {
      dpdn_s[s] = 0.0;
    }
    if (mesh.segment_kind[s] == BoundaryKind::velocity && options.inflow_neumann) {
      const auto imposed = [&](int v) {
        const auto a =
            static_cast<std::size_t>(disc.particle_of_vertex[static_cast<std::size_t>(v)]);
        return openings.is_open_vertex(a) ? openings.vertex_velocity(a) : Vec2(Vec2::Zero());
      };
      const Vec2 u_s = 0.5 * (imposed(v0) + imposed(v1));
      dpdn_s[s] =
          rho / dt * (v_s[s] - u_s).dot(mesh.segment_normal[s]);  // eq. (14) with v_wall = u_s
    }
  }
  // Rows with a known pressure: free surface (p = 0) and open vertices (eq. 29: their rows removed,
  // their values moved to the right-hand side; kept here as identity rows, which is the same).
  std::vector<char>& known = system.known_pressure;
  known.assign(n_rows, 0);
  const auto velocity_vertex = [&](std::size_t a) {
    return openings.is_open_vertex(a) &&
           disc.mesh.vertex_kind[static_cast<std::size_t>(p.vertex_id[a])] ==
               BoundaryKind::velocity;
  };
  // With the inflow through the Neumann condition a velocity-opening vertex keeps its PPE row, as a
  // wall vertex does, so that its pressure carries that condition into the correction step;
  // otherwise its row is the Shepard mean of eq. (20).
  const auto shepard_row = [&](std::size_t a) {
    return velocity_vertex(a) && !options.inflow_neumann;
  };
  for (std::size_t a = 0; a < n_rows; ++a) {
    // a dry velocity-opening vertex (above a solitary wave) has no fluid to carry a Neumann
    // condition: p = 0, as at a free surface
    known[a] = p.free_surface[a] ||
               (openings.is_open_vertex(a) && (!velocity_vertex(a) || openings.is_dry(a)));
  }
  bool any_dirichlet = false;
  for (auto f : known) any_dirichlet = any_dirichlet || f;
  system.pinned_row = any_dirichlet ? std::nullopt : std::optional<std::size_t>(0);
  const auto pinned = [&](std::size_t a) { return system.pinned_row == a; };

  SparseSystem& A = system.matrix;  // reused from call to call
  A.row_start.assign(n_rows + 1, 0);
  for (std::size_t a = 0; a < n_rows; ++a) {
    const bool dirichlet = known[a] || pinned(a);
    std::int64_t entries =
        dirichlet ? 0 : static_cast<std::int64_t>(disc.particle_pairs.of(a).size());
    if (!dirichlet && shepard_row(a)) {
      entries = 0;
      for (const int b : disc.particle_pairs.of(a))
        entries += is_free(p, static_cast<std::size_t>(b));
    }
    A.row_start[a + 1] = A.row_start[a] + 1 + entries;
  }
  A.column.resize(static_cast<std::size_t>(A.row_start[n_rows]));
  A.value.resize(A.column.size());
  std::vector<double>& rhs = system.rhs;
  rhs.assign(n_rows, 0.0);
  const auto n = static_cast<std::ptrdiff_t>(n_rows);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t ia = 0; ia < n; ++ia) {
    const auto a = static_cast<std::size_t>(ia);
    auto k = static_cast<std::size_t>(A.row_start[a]);
    if (known[a]) {
      A.column[k] = static_cast<int>(a);
      A.value[k] = 1.0;
      rhs[a] = p.free_surface[a] || velocity_vertex(a) ? 0.0 : openings.vertex_pressure(a);
      continue;
    }
    if (shepard_row(a)) {
      // A velocity-opening vertex: p_v = its Shepard mean of the free particles, eq. (20), taken at
      // n+1 (implicit) rather than from p^n as printed: the lagged value cannot follow a start or a
      // change of the inflow, and the first row of particles is then pushed back out.
      const auto neighbours = disc.particle_pairs.of(a);
      thread_local std::vector<std::pair<int, double>> row;
      row.clear();
      double weight = 0.0;
      for (const int b : neighbours) {
        if (!is_free(p, static_cast<std::size_t>(b))) continue;
        const double w =
            p.volume[b] * disc.kernel.w(view.r_ab(a, static_cast<std::size_t>(b)).norm());
        row.emplace_back(b, -w);
        weight += w;
      }
      for (auto& [col, val] : row)
        val /= weight > 0.0 ? weight : 1.0;  // no fluid beside it: p_v = 0
      row.emplace_back(static_cast<int>(a), 1.0);
      std::sort(row.begin(), row.end());
      for (const auto& [col, val] : row) {
        A.column[k] = col;
        A.value[k++] = val;
      }
      rhs[a] = 0.0;
      continue;
    }
    // The pinned row's right-hand side is still assembled: the compatibility sum needs it.
    const bool assemble_row = !pinned(a);
    if (!assemble_row) {
      A.column[k] = static_cast<int>(a);
      A.value[k] = 1.0;
    }
    // Columns in increasing order: the diagonal slots in among the sorted neighbours.
    const auto neighbours = disc.particle_pairs.of(a);
    thread_local std::vector<std::pair<int, double>> row;  // reused: no allocation per particle
    row.clear();
    double diagonal = 0.0;
    Vec2 deficit = Vec2::Zero();  // d_a of concentration_deficit, from the same loop: V_b grad w_ab
                                  // = V_b (w'/r) r_ab
    for (const int b : neighbours) {
      const Vec2 r = view.r_ab(a, static_cast<std::size_t>(b));
      const double v_w = p.volume[b] * disc.kernel.dw_over_r(r.norm());
      deficit += v_w * r;
      if (!assemble_row) continue;
      diagonal -= 2.0 * v_w;
      row.emplace_back(b, 2.0 * v_w);
    }
    // Pressure openings, eq. (28): (dp/dn)_s = (p_a - p_s) / dr_as with dr_as = max(r_as . n_s,
    // dr).
    double opening_rhs = 0.0;
    const auto segments = disc.segment_pairs.of(a);
    for (std::size_t j = 0; j < segments.size(); ++j) {
      const int s = segments[j];
      if (mesh.segment_kind[s] != BoundaryKind::pressure) continue;
      const Vec2 r_as = disc.r_a_to_segment_start(a, s);
      const double normal_distance = r_as.dot(mesh.segment_normal[s]);
      const double dr_as = std::max(normal_distance, dr);
      const double c = 2.0 * disc.grad_gamma[disc.segment_pairs.offset[a] + j].norm() / dr_as;
      diagonal += c;
      const Vec2 foot = mesh.segment_start(s) + r_as - normal_distance * mesh.segment_normal[s];
      opening_rhs += c * openings.segment_pressure_at(s, foot);
    }
    if (assemble_row) {
      row.emplace_back(static_cast<int>(a), diagonal);
      std::sort(row.begin(), row.end());
      for (const auto& [col, val] : row) {
        A.column[k] = col;
        A.value[k++] = val;
      }
    }
    const double div = divergence<2>(view, predicted, v_s, a);
    const double wall =
        laplacian_boundary<2, double>(view, {}, dpdn_s, a);  // -2 sum (dp/dn)|grad gamma|
    rhs[a] = -p.gamma[a] * rho / dt * div + wall + opening_rhs;
    if (options.consistent_laplacian) {
      // The pair sum above is 2 c . d_a on a linear field c . r; subtracting 2 G{p^n} . d_a makes
      // the row exact for it (with the gradient of the step before: it is lagged, exact at rest).
      for (std::size_t j = 0; j < segments.size(); ++j)
        deficit -= disc.grad_gamma[disc.segment_pairs.offset[a] + j];
      rhs[a] -= 2.0 * previous_gradient[a].dot(deficit);
    }
  }
  if (system.pinned_row) {
    remove_incompatible_mean(p, rhs);
    rhs[*system.pinned_row] = 0.0;
  }
}

}  // namespace sluice
