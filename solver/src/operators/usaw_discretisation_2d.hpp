// A 2-D USAW discretisation: free particles from the lattice fill and vertex particles from the
// boundary mesh, sorted by cell, with their neighbour lists, gamma (eq. 6) and the pair gradients
// grad gamma_as (eq. 7). refresh() recomputes everything that depends on positions, once per
// time step.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "boundary_mesh_2d.hpp"
#include "neighbour_list.hpp"
#include "particles.hpp"
#include "periodicity.hpp"
#include "usaw_view.hpp"
#include "wendland_kernel.hpp"

namespace sluice {

struct UsawDiscretisation2D {
  BoundaryMesh2D mesh;
  WendlandC2<2> kernel;
  Periodicity<2> periodicity;
  std::string source;  // the scene, for messages
  Particles<2> particles;
  std::vector<int> particle_of_vertex;  // inverse of particles.vertex_id
  NeighbourList particle_pairs;
  NeighbourList segment_pairs;
  std::vector<Vec2> grad_gamma;       // per entry of segment_pairs.index
  std::vector<double> wall_distance;  // distance to the nearest segment within 2h, else +inf

  UsawView<2> view() const {
    return {particles.position, particles.volume, particles.gamma, particle_pairs, segment_pairs,
            grad_gamma, kernel, periodicity};
  }

  // r_a - r_s(start of segment s), minimum image.
  Vec2 r_a_to_segment_start(std::size_t a, int s) const {
    return periodicity.min_image(particles.position[a] - mesh.segment_start(s));
  }

  // Sorts the particles by cell (all fields move together) and refreshes.
  void sort_by_cell();

  // Rebuilds particle_of_vertex after the particle arrays were replaced or reordered.
  void index_vertices();

  // Neighbour lists, grad gamma_as and gamma for the current positions. Throws InputError naming
  // the particle when gamma leaves (0, 1]: the geometry around it is open or reversed.
  void refresh();
};

UsawDiscretisation2D make_usaw_discretisation_2d(BoundaryMesh2D mesh, std::span<const Vec2> fluid,
                                                 double dr, double h, std::string_view source,
                                                 const Periodicity<2>& periodicity = {});

}  // namespace sluice
