// Set-up of the 2-D USAW discretisation; see usaw_discretisation_2d.hpp.
#include "usaw_discretisation_2d.hpp"

#include <limits>
#include <string>

#include "cell_grid.hpp"
#include "format.hpp"
#include "gamma_2d.hpp"
#include "input_error.hpp"

namespace sluice {

UsawDiscretisation2D make_usaw_discretisation_2d(BoundaryMesh2D mesh, std::span<const Vec2> fluid,
                                                 double dr, double h, std::string_view source) {
  UsawDiscretisation2D disc{std::move(mesh), WendlandC2<2>(h), {}, {}, {}, {}, {}, {}};
  auto& p = disc.particles;
  for (const auto& x : fluid) p.push_back(x, dr * dr, ParticleKind::free, -1);
  for (std::size_t v = 0; v < disc.mesh.n_vertices(); ++v) {
    p.push_back(disc.mesh.vertex[v], disc.mesh.vertex_volume[v], ParticleKind::vertex,
                static_cast<int>(v));
  }
  const CellGrid<2> grid(p.position, disc.kernel.support());
  p.reorder(grid.sorted());
  disc.particle_of_vertex.assign(disc.mesh.n_vertices(), -1);
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (p.vertex_id[a] >= 0) disc.particle_of_vertex[static_cast<std::size_t>(p.vertex_id[a])] = static_cast<int>(a);
  }

  const double support = disc.kernel.support();
  disc.particle_pairs = find_particle_neighbours<2>(p.position, support);
  const auto starts = disc.mesh.segment_starts();
  const auto ends = disc.mesh.segment_ends();
  disc.segment_pairs = find_segment_neighbours(p.position, starts, ends, support);

  disc.grad_gamma.resize(disc.segment_pairs.index.size());
  disc.wall_distance.assign(p.size(), std::numeric_limits<double>::infinity());
  const auto n = static_cast<std::ptrdiff_t>(p.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t ia = 0; ia < n; ++ia) {
    const auto a = static_cast<std::size_t>(ia);
    const auto segments = disc.segment_pairs.of(a);
    for (std::size_t k = 0; k < segments.size(); ++k) {
      const int s = segments[k];
      disc.grad_gamma[disc.segment_pairs.offset[a] + k] =
          segment_gamma_2d(p.position[a], starts[s], ends[s], h).grad_gamma_as;
      disc.wall_distance[a] =
          std::min(disc.wall_distance[a], distance_to_segment(p.position[a], starts[s], ends[s]));
    }
    p.gamma[a] = p.kind[a] == ParticleKind::vertex
                     ? gamma_vertex_2d(p.vertex_id[a], disc.mesh, segments, h)
                     : gamma_free_2d(p.position[a], disc.mesh, segments, h);
  }
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (!(p.gamma[a] > 0.0 && p.gamma[a] <= 1.0 + 1e-9)) {
      throw InputError(std::string(source) + ": gamma = " + format_number(p.gamma[a]) +
                       " at the particle at " + format_point<2>(p.position[a]) +
                       " lies outside (0, 1]: the boundary around it is open or reversed");
    }
  }
  return disc;
}

}  // namespace sluice
