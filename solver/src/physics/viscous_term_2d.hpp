// The viscous term of the prediction (eq. 13, third line, with B = nu constant): the USAW
// Laplacian of eq. (12) on the velocity, its boundary term carrying the wall shear
//   (du/dn)_as = (u_a - u_s) / dr_as,   dr_as = max(r_as . n_s, dr)          (eqs 20, 21)
// with u_s the wall's velocity (BoundaryMesh2D::segment_wall_velocity, zero at rest) on a wall, the
// mean of its vertices' velocities on a velocity opening, and (du/dn)_s = 0 on a pressure opening
// (eq. 25). The pair sum takes the vertex particles' velocities as they are: a wall vertex carries
// its wall's velocity (the Dirichlet value), an open vertex its opening's.
#pragma once

#include <algorithm>
#include <cstddef>
#include <span>

#include "usaw_discretisation_2d.hpp"
#include "usaw_operators.hpp"

namespace sluice {

// (du/dn)_as of eqs (20), (21) for particle a and its segment s (zero on a pressure opening).
inline Vec2 wall_shear_2d(const UsawDiscretisation2D& disc, std::span<const Vec2> velocity,
                          std::size_t a, int s, double dr) {
  const BoundaryKind kind = disc.mesh.segment_kind[s];
  if (kind == BoundaryKind::pressure) return Vec2::Zero();  // (du/dn)_s = 0, eq. (25)
  const double normal_distance = disc.r_a_to_segment_start(a, s).dot(disc.mesh.segment_normal[s]);
  Vec2 u_s = disc.mesh.segment_wall_velocity[s];
  if (kind == BoundaryKind::velocity) {
    const auto [v0, v1] = disc.mesh.segment_vertices[s];
    u_s = 0.5 * (velocity[disc.particle_of_vertex[v0]] + velocity[disc.particle_of_vertex[v1]]);
  }
  return Vec2((velocity[a] - u_s) / std::max(normal_distance, dr));
}

// L{u}_a of eq. (12) with B = 1 and the wall shear above: nu times it is the viscous acceleration.
inline Vec2 velocity_laplacian_2d(const UsawDiscretisation2D& disc, std::span<const Vec2> velocity,
                                  std::size_t a, double dr) {
  const auto view = disc.view();
  const auto shear = [&](std::size_t, int s) { return wall_shear_2d(disc, velocity, a, s, dr); };
  return (laplacian_pairs<2, Vec2>(view, {}, velocity, a) +
          laplacian_boundary_with<2, Vec2>(view, shear, a)) /
         disc.particles.gamma[a];
}

}  // namespace sluice
