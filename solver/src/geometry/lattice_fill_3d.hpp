// The fluid region bounded by closed triangle surfaces, filled with free particles on a regular
// lattice of spacing dr: the 3-D counterpart of lattice_fill_2d.hpp.
//
// A lattice point is kept when it lies in the fluid, the winding number of all the mesh's
// surfaces about it being 1 (1 inside a surface that encloses fluid, 0 outside it, -1 inside a
// solid whose normals point out of it), and at least dr/2 from every triangle (the vertex
// particles own the half cell next to the wall). The winding number is the sum of the triangles'
// signed solid angles over 4 pi: it is an integer up to round-off anywhere off the surface, so
// lattice points on the extension of an edge or level with a vertex need no special case (unlike
// ray parity), and points on the surface are dropped by the dr/2 rule anyway.
#pragma once

#include <optional>
#include <vector>

#include "boundary_mesh_3d.hpp"
#include "vec.hpp"

namespace sluice {

struct LatticeBox3D {
  Vec3 lo, hi;
};

// Sum over the triangles of their solid angles at p, over 4 pi (an integer off the surface).
double winding_number_3d(const BoundaryMesh3D& mesh, const Vec3& p);

// Lattice points origin + (i, j, k) dr in the fluid, within clip (when given) and within the mesh's
// bounding box. Cost: one winding number (all triangles) per lattice column and per point whose
// step from the previous point of its column passes within dr/2 of a triangle's bounding box; the
// dr/2 test looks only at triangles binned near the point.
std::vector<Vec3> fill_fluid_3d(const BoundaryMesh3D& mesh, double dr, const Vec3& origin,
                                const std::optional<LatticeBox3D>& clip = std::nullopt);

}  // namespace sluice
