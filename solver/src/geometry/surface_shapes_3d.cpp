// Box and cylinder surfaces; see surface_shapes_3d.hpp.
#include "surface_shapes_3d.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>

#include "input_error.hpp"

namespace sluice {
namespace {

int cells(double length, double dr) {
  return std::max(1, static_cast<int>(std::lround(length / dr)));
}

}  // namespace

TriangleSurface3D box_surface(const std::string& name, const Vec3& lo, const Vec3& hi, double dr,
                              FluidSide fluid) {
  TriangleSurface3D s{name, {}, {}, fluid};
  const Vec3 size = hi - lo;
  if (!(size.minCoeff() > 0.0))
    throw InputError("box '" + name + "': hi must exceed lo in every direction");
  const std::array<int, 3> n = {cells(size.x(), dr), cells(size.y(), dr), cells(size.z(), dr)};
  std::map<std::array<int, 3>, int> id;  // grid point on the surface -> vertex
  auto vertex = [&](const std::array<int, 3>& g) {
    const auto [it, fresh] = id.emplace(g, static_cast<int>(s.vertex.size()));
    if (fresh) {
      s.vertex.push_back(
          lo + Vec3(size.x() * g[0] / n[0], size.y() * g[1] / n[1], size.z() * g[2] / n[2]));
    }
    return it->second;
  };
  for (int d = 0; d < 3; ++d) {
    const int a = (d + 1) % 3, b = (d + 2) % 3;  // e_a x e_b = e_d
    for (const int side : {0, n[d]}) {
      for (int i = 0; i < n[a]; ++i) {
        for (int j = 0; j < n[b]; ++j) {
          auto corner = [&](int di, int dj) {
            std::array<int, 3> g{};
            g[d] = side;
            g[a] = i + di;
            g[b] = j + dj;
            return vertex(g);
          };
          // Counter-clockwise about +e_d; reversed on the low side, so all normals point out.
          std::array<int, 4> q = {corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1)};
          if (side == 0) std::swap(q[1], q[3]);
          s.triangle.push_back({q[0], q[1], q[2]});
          s.triangle.push_back({q[0], q[2], q[3]});
        }
      }
    }
  }
  return s;
}

TriangleSurface3D cylinder_surface(const std::string& name, const Vec3& base_centre,
                                   const Vec3& axis, double radius, int n_segments, double dr,
                                   FluidSide fluid) {
  if (n_segments < 3 || !(radius > 0.0) || !(axis.norm() > 0.0)) {
    throw InputError("cylinder '" + name +
                     "': needs radius > 0, a non-zero axis and at least 3 segments (got " +
                     std::to_string(n_segments) + ")");
  }
  TriangleSurface3D s{name, {}, {}, fluid};
  const Vec3 e3 = axis.normalized();
  const Vec3 trial = std::abs(e3.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 e1 = (trial - trial.dot(e3) * e3).normalized();
  const Vec3 e2 = e3.cross(e1);
  const int n = n_segments, n_axial = cells(axis.norm(), dr), n_radial = cells(radius, dr);
  auto ring_point = [&](double r, int k, double along) {
    const double phi = 2.0 * std::numbers::pi * k / n;
    return Vec3(base_centre + along * axis + r * (std::cos(phi) * e1 + std::sin(phi) * e2));
  };
  // Side rings l = 0..n_axial, vertex l * n + k.
  for (int l = 0; l <= n_axial; ++l) {
    for (int k = 0; k < n; ++k)
      s.vertex.push_back(ring_point(radius, k, static_cast<double>(l) / n_axial));
  }
  auto side = [&](int l, int k) { return l * n + (k % n); };
  for (int l = 0; l < n_axial; ++l) {
    for (int k = 0; k < n; ++k) {  // (phi, then up): normal out of the cylinder
      s.triangle.push_back({side(l, k), side(l, k + 1), side(l + 1, k + 1)});
      s.triangle.push_back({side(l, k), side(l + 1, k + 1), side(l + 1, k)});
    }
  }
  for (const int l : {0, n_axial}) {
    // Rings r = 0 (the centre) to n_radial (the side ring at this end).
    const int centre = static_cast<int>(s.vertex.size());
    s.vertex.push_back(base_centre + (static_cast<double>(l) / n_axial) * axis);
    std::vector<int> ring_start(n_radial + 1, 0);
    for (int r = 1; r < n_radial; ++r) {
      ring_start[r] = static_cast<int>(s.vertex.size());
      for (int k = 0; k < n; ++k) {
        s.vertex.push_back(ring_point(radius * r / n_radial, k, static_cast<double>(l) / n_axial));
      }
    }
    auto at = [&](int r, int k) { return r == n_radial ? side(l, k) : ring_start[r] + (k % n); };
    std::vector<std::array<int, 3>> cap;
    for (int k = 0; k < n; ++k) {  // counter-clockwise about +axis
      cap.push_back({centre, at(1, k), at(1, k + 1)});
      for (int r = 1; r < n_radial; ++r) {
        cap.push_back({at(r, k), at(r + 1, k), at(r + 1, k + 1)});
        cap.push_back({at(r, k), at(r + 1, k + 1), at(r, k + 1)});
      }
    }
    for (auto t : cap) {
      if (l == 0) std::swap(t[1], t[2]);  // the base faces -axis
      s.triangle.push_back(t);
    }
  }
  return s;
}

}  // namespace sluice
