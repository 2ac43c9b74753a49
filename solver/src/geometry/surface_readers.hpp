// Triangle surfaces read from files: ASCII STL and Wavefront OBJ (vertices and faces; normals,
// texture coordinates, groups and materials are skipped). Vertices of an STL file, which repeats
// them per facet, are merged where their coordinates are equal to the bit. A face of an OBJ file
// with more than three vertices is split into a fan about its first vertex. Facet normals of an
// STL file are not used: orientation comes from the vertex order and is checked, with the
// closedness, by build_boundary_mesh_3d.
//
// Bad input throws InputError "file:line: what" (exit 2 in the application).
#pragma once

#include <filesystem>
#include <string>

#include "boundary_mesh_3d.hpp"

namespace sluice {

TriangleSurface3D read_stl_ascii(const std::filesystem::path& file, const std::string& name,
                                 FluidSide fluid);
TriangleSurface3D read_obj(const std::filesystem::path& file, const std::string& name,
                           FluidSide fluid);

// By the extension: .stl or .obj (any case).
TriangleSurface3D read_surface_file(const std::filesystem::path& file, const std::string& name,
                                    FluidSide fluid);

}  // namespace sluice
