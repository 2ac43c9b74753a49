// ASCII STL and OBJ surfaces: read, merged and checked into a mesh; bad files named with their
// line.
#include "surface_readers.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "input_error.hpp"
#include "test_dirs.hpp"

namespace sluice {
namespace {

std::filesystem::path write(const std::string& name, const std::string& text) {
  const auto dir = test_dir("sluice_surface_", "readers");
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path;
}

// A unit tetrahedron, outward normals, as an exporter writes it (vertices repeated per facet).
const char* kTetraStl = R"(solid tet
  facet normal 0 0 -1
    outer loop
      vertex 0 0 0
      vertex 0 1 0
      vertex 1 0 0
    endloop
  endfacet
  facet normal 0 -1 0
    outer loop
      vertex 0 0 0
      vertex 1 0 0
      vertex 0 0 1
    endloop
  endfacet
  facet normal -1 0 0
    outer loop
      vertex 0 0 0
      vertex 0 0 1
      vertex 0 1 0
    endloop
  endfacet
  facet normal 0.577 0.577 0.577
    outer loop
      vertex 1 0 0
      vertex 0 1 0
      vertex 0 0 1
    endloop
  endfacet
endsolid tet
)";

TEST(SurfaceReaders, AnAsciiStlTetrahedronBecomesAClosedMeshWithNormalsIntoTheFluid) {
  const auto s = read_surface_file(write("tet.STL", kTetraStl), "tet", FluidSide::inside);
  EXPECT_EQ(s.vertex.size(), 4u);
  EXPECT_EQ(s.triangle.size(), 4u);
  const auto m = build_boundary_mesh_3d(std::vector{s}, 2.0, "scene.toml");
  const Vec3 centre(0.25, 0.25, 0.25);
  for (std::size_t t = 0; t < m.n_triangles(); ++t)
    EXPECT_GT(m.triangle_normal[t].dot(centre - m.centroid(t)), 0.0);
}

TEST(SurfaceReaders, AnObjCubeWithQuadFacesAndRelativeIndices) {
  const char* obj = R"(# unit cube, quads
o cube
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
vn 0 0 1
f 1 4 3 2
f 5/1 6/1 7/1 8/1
f 1//1 2//1 6//1 5//1
f -1 -2 -6 -5
f 1 5 8 4
f 2 3 7 6
)";
  const auto s = read_surface_file(write("cube.obj", obj), "cube", FluidSide::outside);
  EXPECT_EQ(s.vertex.size(), 8u);
  EXPECT_EQ(s.triangle.size(), 12u);
  const auto m = build_boundary_mesh_3d(std::vector{s}, 2.0, "scene.toml");
  for (std::size_t t = 0; t < m.n_triangles(); ++t) {
    EXPECT_LT(m.triangle_normal[t].dot(Vec3::Constant(0.5) - m.centroid(t)),
              0.0);  // out of the solid
  }
}

void expect_error(const std::string& file, const std::string& text, const std::string& part) {
  const auto path = write(file, text);
  try {
    read_surface_file(path, "s", FluidSide::inside);
    FAIL() << "accepted " << file;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string() + part), std::string::npos) << e.what();
  }
}

TEST(SurfaceReaders, BadFilesAreNamedWithTheirLine) {
  expect_error("a.stl", "solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 zero\n",
               ":4: 'zero' is not a finite number");
  expect_error(
      "b.stl",
      "solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n  endloop\n",
      ":6: a facet has 2 vertices, not 3");
  expect_error("c.stl",
               std::string(kTetraStl).substr(0, std::string(kTetraStl).find("endfacet") + 9),
               ":8: the file ends before endsolid");
  expect_error("d.stl", "\x80\x01binary", ":1: an ASCII STL file starts with 'solid'");
  expect_error("e.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n",
               ":4: vertex 4 is not defined (3 vertices so far)");
  expect_error("f.obj", "v 0 0 0\nv 1 0\n", ":2: a vertex has three coordinates");
  expect_error("g.obj", "v 0 0 0\nl 1 2\n", ":2: unsupported statement 'l'");
  expect_error("h.ply", "ply\n", ": unknown surface format '.ply'");
  try {
    read_surface_file("/nonexistent/x.stl", "s", FluidSide::inside);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.stl: cannot be opened"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace sluice
