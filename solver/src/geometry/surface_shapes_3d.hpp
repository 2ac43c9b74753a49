// Closed triangle surfaces of simple shapes, meshed with edges close to dr, for boundary meshes
// (boundary_mesh_3d.hpp). Vertices of a box lie on a grid of about dr; a cylinder is faceted: its
// n_segments side vertices per ring lie on the circle, so its cross-section is the inscribed
// polygon, of area (n/2) R^2 sin(2 pi / n). Orientation is left to build_boundary_mesh_3d.
#pragma once

#include <string>

#include "boundary_mesh_3d.hpp"
#include "vec.hpp"

namespace sluice {

// The box [lo, hi]: each side split into round(side / dr) (at least 1) equal cells, each
// quadrilateral into two triangles.
TriangleSurface3D box_surface(const std::string& name, const Vec3& lo, const Vec3& hi, double dr,
                              FluidSide fluid);

// The cylinder of the given radius from base_centre to base_centre + axis: n_segments facets
// around, round(|axis| / dr) rings along the axis; each end cap is a fan about its centre inside
// round(radius / dr) concentric rings of n_segments vertices (their spacing shrinks towards the
// centre).
TriangleSurface3D cylinder_surface(const std::string& name, const Vec3& base_centre,
                                   const Vec3& axis, double radius, int n_segments, double dr,
                                   FluidSide fluid);

}  // namespace sluice
