// Fluid regions filled with free particles on a regular lattice of spacing dr (optionally
// perturbed), clipped to the domain enclosed by the boundary mesh.
//
// A lattice point is kept when it lies in a fluid region, inside the boundaries (winding number 1
// about the oriented loops, counted along vertical rays so that walls running along a channel
// periodic in x enclose it too) and at least dr/2 from every segment: the vertex particles own the
// half cell next to the wall, so dr/2 keeps the fluid volume right on average for walls that do
// not follow the lattice, and exactly for walls that do.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "boundary_mesh_2d.hpp"
#include "fluid_region_spec.hpp"
#include "vec.hpp"

namespace sluice {

// In a periodic direction the lattice covers exactly one period, which must hold a whole number of dr.
//
// A region whose every lattice point (of those not within dr/2 of a wall) lies outside the
// boundaries is bad input (InputError naming it and the count); one partly outside them is
// trimmed, which is how a box is fitted to an inclined wall, and each such region adds a line to
// warnings (when given) with the number and share of its lattice points dropped.
std::vector<Vec2> fill_fluid_2d(std::span<const FluidRegionSpec> regions, const BoundaryMesh2D& mesh,
                                double dr, const LatticeOptions& options, std::string_view source,
                                const Periodicity<2>& periodicity = {},
                                std::vector<std::string>* warnings = nullptr);

// Whether the point p lies in the fluid domain the boundaries enclose: the fill's inside test
// (winding number 1 about the oriented loops, counted along the vertical ray above p; 0 outside
// the walls and inside a solid, whose loop runs clockwise) or within `on_wall` of a segment (a
// point on a wall, such as a probe line's end on a side wall). p is wrapped into the period first.
bool in_fluid_domain_2d(const BoundaryMesh2D& mesh, const Vec2& p, double on_wall,
                        const Periodicity<2>& periodicity = {});

}  // namespace sluice
