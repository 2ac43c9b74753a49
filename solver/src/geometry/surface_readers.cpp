// ASCII STL and OBJ readers; see surface_readers.hpp.
#include "surface_readers.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "input_error.hpp"

namespace sluice {
namespace {

std::ifstream open(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot be opened");
  return in;
}

[[noreturn]] void fail(const std::filesystem::path& file, int line, const std::string& what) {
  throw InputError(file.string() + ":" + std::to_string(line) + ": " + what);
}

double number(const std::filesystem::path& file, int line, const std::string& token) {
  double value = 0.0;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec != std::errc{} || end != token.data() + token.size() || !std::isfinite(value)) {
    fail(file, line, "'" + token + "' is not a finite number");
  }
  return value;
}

std::vector<std::string> tokens(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string t; in >> t;) out.push_back(t);
  return out;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

}  // namespace

TriangleSurface3D read_stl_ascii(const std::filesystem::path& file, const std::string& name,
                                 FluidSide fluid) {
  std::ifstream in = open(file);
  TriangleSurface3D s{name, {}, {}, fluid};
  std::map<std::array<double, 3>, int> index;
  std::vector<int> loop;
  bool solid = false, ended = false, in_facet = false, in_loop = false;
  int n = 0;
  for (std::string text; std::getline(in, text);) {
    ++n;
    const auto t = tokens(text);
    if (t.empty()) continue;
    const std::string key = lower(t[0]);
    if (!solid) {
      if (key != "solid")
        fail(file, n, "an ASCII STL file starts with 'solid' (binary STL is not read)");
      solid = true;
    } else if (ended) {
      fail(file, n, "'" + t[0] + "' after endsolid");
    } else if (key == "facet") {
      if (in_facet) fail(file, n, "facet inside a facet");
      in_facet = true;
    } else if (key == "outer") {
      if (!in_facet || in_loop) fail(file, n, "'outer loop' outside a facet");
      in_loop = true;
      loop.clear();
    } else if (key == "vertex") {
      if (!in_loop) fail(file, n, "vertex outside an 'outer loop'");
      if (t.size() != 4) fail(file, n, "a vertex has three coordinates");
      const std::array<double, 3> p = {number(file, n, t[1]), number(file, n, t[2]),
                                       number(file, n, t[3])};
      const auto [it, fresh] = index.emplace(p, static_cast<int>(s.vertex.size()));
      if (fresh) s.vertex.emplace_back(p[0], p[1], p[2]);
      loop.push_back(it->second);
    } else if (key == "endloop") {
      if (!in_loop) fail(file, n, "endloop without 'outer loop'");
      if (loop.size() != 3)
        fail(file, n, "a facet has " + std::to_string(loop.size()) + " vertices, not 3");
      s.triangle.push_back({loop[0], loop[1], loop[2]});
      in_loop = false;
    } else if (key == "endfacet") {
      if (!in_facet || in_loop) fail(file, n, "endfacet without a complete facet");
      in_facet = false;
    } else if (key == "endsolid") {
      if (in_facet) fail(file, n, "endsolid inside a facet");
      ended = true;
    } else {
      fail(file, n, "unknown statement '" + t[0] + "'");
    }
  }
  if (!solid) fail(file, n, "empty file");
  if (!ended) fail(file, n, "the file ends before endsolid");
  return s;
}

TriangleSurface3D read_obj(const std::filesystem::path& file, const std::string& name,
                           FluidSide fluid) {
  std::ifstream in = open(file);
  TriangleSurface3D s{name, {}, {}, fluid};
  int n = 0;
  for (std::string text; std::getline(in, text);) {
    ++n;
    const auto t = tokens(text.substr(0, text.find('#')));
    if (t.empty()) continue;
    if (t[0] == "v") {
      if (t.size() != 4 && t.size() != 5)
        fail(file, n, "a vertex has three coordinates (and an optional weight)");
      s.vertex.emplace_back(number(file, n, t[1]), number(file, n, t[2]), number(file, n, t[3]));
    } else if (t[0] == "f") {
      if (t.size() < 4) fail(file, n, "a face has at least three vertices");
      std::vector<int> face;
      for (std::size_t k = 1; k < t.size(); ++k) {
        const std::string first = t[k].substr(0, t[k].find('/'));  // v, v/vt, v//vn, v/vt/vn
        int i = 0;
        const auto [end, ec] = std::from_chars(first.data(), first.data() + first.size(), i);
        if (ec != std::errc{} || end != first.data() + first.size() || i == 0) {
          fail(file, n, "'" + t[k] + "' is not a vertex reference");
        }
        const int v = i > 0 ? i - 1 : static_cast<int>(s.vertex.size()) + i;  // negative: relative
        if (v < 0 || v >= static_cast<int>(s.vertex.size())) {
          fail(file, n,
               "vertex " + std::to_string(i) + " is not defined (" +
                   std::to_string(s.vertex.size()) + " vertices so far)");
        }
        face.push_back(v);
      }
      for (std::size_t k = 1; k + 1 < face.size(); ++k)
        s.triangle.push_back({face[0], face[k], face[k + 1]});
    } else if (t[0] == "vn" || t[0] == "vt" || t[0] == "vp" || t[0] == "o" || t[0] == "g" ||
               t[0] == "s" || t[0] == "usemtl" || t[0] == "mtllib") {
      continue;
    } else {
      fail(file, n, "unsupported statement '" + t[0] + "' (read: v, f)");
    }
  }
  if (s.triangle.empty()) fail(file, n, "no faces");
  return s;
}

TriangleSurface3D read_surface_file(const std::filesystem::path& file, const std::string& name,
                                    FluidSide fluid) {
  const std::string ext = lower(file.extension().string());
  if (ext == ".stl") return read_stl_ascii(file, name, fluid);
  if (ext == ".obj") return read_obj(file, name, fluid);
  throw InputError(file.string() + ": unknown surface format '" + file.extension().string() +
                   "' (read: .stl, .obj)");
}

}  // namespace sluice
