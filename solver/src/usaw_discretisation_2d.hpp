// Sets up a 2-D USAW discretisation: free particles from the lattice fill and vertex particles
// from the boundary mesh, sorted by cell, with their neighbour lists, gamma (eq. 6) and the
// pair gradients grad gamma_as (eq. 7).
#pragma once

#include <span>
#include <string_view>
#include <vector>

#include "boundary_mesh_2d.hpp"
#include "neighbour_list.hpp"
#include "particles.hpp"
#include "usaw_view.hpp"
#include "wendland_kernel.hpp"

namespace sluice {

struct UsawDiscretisation2D {
  BoundaryMesh2D mesh;
  WendlandC2<2> kernel;
  Particles<2> particles;
  std::vector<int> particle_of_vertex;  // inverse of particles.vertex_id
  NeighbourList particle_pairs;
  NeighbourList segment_pairs;
  std::vector<Vec2> grad_gamma;  // per entry of segment_pairs.index
  std::vector<double> wall_distance;  // distance to the nearest segment within 2h, else +inf

  UsawView<2> view() const {
    return {particles.position, particles.volume, particles.gamma, particle_pairs, segment_pairs,
            grad_gamma, kernel};
  }
};

// Checks gamma in (0, 1] on every particle: a value outside means the geometry is wrong (a
// reversed or leaking boundary) and nothing is computed on it.
UsawDiscretisation2D make_usaw_discretisation_2d(BoundaryMesh2D mesh, std::span<const Vec2> fluid,
                                                 double dr, double h, std::string_view source);

}  // namespace sluice
