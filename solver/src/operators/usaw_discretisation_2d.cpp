// Set-up and refresh of the 2-D USAW discretisation; see usaw_discretisation_2d.hpp.
#include "usaw_discretisation_2d.hpp"

#include <limits>

#include "cell_grid.hpp"
#include "format.hpp"
#include "gamma_2d.hpp"
#include "input_error.hpp"

namespace sluice {

void UsawDiscretisation2D::sort_by_cell() {
  const CellGrid<2> grid(particles.position, kernel.support(), periodicity);
  particles.reorder(grid.sorted());
  index_vertices();
  refresh();
}

void UsawDiscretisation2D::index_vertices() {
  particle_of_vertex.assign(mesh.n_vertices(), -1);
  for (std::size_t a = 0; a < particles.size(); ++a) {
    if (particles.vertex_id[a] >= 0) particle_of_vertex[static_cast<std::size_t>(particles.vertex_id[a])] = static_cast<int>(a);
  }
}

void UsawDiscretisation2D::refresh() {
  auto& p = particles;
  const double support = kernel.support(), h = kernel.h();
  particle_pairs = find_particle_neighbours<2>(p.position, support, periodicity);
  const auto starts = mesh.segment_starts();
  const auto ends = mesh.segment_ends();
  segment_pairs = find_segment_neighbours(p.position, starts, ends, support, periodicity);
  grad_gamma.resize(segment_pairs.index.size());
  wall_distance.assign(p.size(), std::numeric_limits<double>::infinity());
  const auto n = static_cast<std::ptrdiff_t>(p.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t ia = 0; ia < n; ++ia) {
    const auto a = static_cast<std::size_t>(ia);
    const auto segments = segment_pairs.of(a);
    for (std::size_t k = 0; k < segments.size(); ++k) {
      const int s = segments[k];
      const Vec2 x = image_near_segment(p.position[a], mesh, s, periodicity);
      grad_gamma[segment_pairs.offset[a] + k] = segment_gamma_2d(x, starts[s], ends[s], h).grad_gamma_as;
      wall_distance[a] = std::min(wall_distance[a], distance_to_segment(x, starts[s], ends[s]));
    }
    p.gamma[a] = p.kind[a] == ParticleKind::vertex
                     ? gamma_vertex_2d(p.vertex_id[a], mesh, segments, h, periodicity)
                     : gamma_free_2d(p.position[a], mesh, segments, h, periodicity);
  }
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (!(p.gamma[a] > 0.0 && p.gamma[a] <= 1.0 + 1e-9)) {
      throw InputError(source + ": gamma = " + format_number(p.gamma[a]) + " at the particle at " +
                       format_point<2>(p.position[a]) +
                       " lies outside (0, 1]: the boundary around it is open or reversed, or the "
                       "particle has left the domain");
    }
  }
}

UsawDiscretisation2D make_usaw_discretisation_2d(BoundaryMesh2D mesh, std::span<const Vec2> fluid,
                                                 double dr, double h, std::string_view source,
                                                 const Periodicity<2>& periodicity) {
  UsawDiscretisation2D disc{std::move(mesh), WendlandC2<2>(h), periodicity, std::string(source), {}, {}, {}, {}, {}, {}};
  for (const auto& x : fluid) disc.particles.push_back(x, dr * dr, ParticleKind::free, -1);
  for (std::size_t v = 0; v < disc.mesh.n_vertices(); ++v) {
    disc.particles.push_back(disc.mesh.vertex[v], disc.mesh.vertex_volume[v], ParticleKind::vertex,
                             static_cast<int>(v));
    // a wall vertex moves with its wall (BoundaryMesh2D::vertex_wall_velocity; zero at rest)
    disc.particles.velocity.back() = disc.mesh.vertex_wall_velocity[v];
  }
  disc.sort_by_cell();
  return disc;
}

}  // namespace sluice
