// Lattice filling of 3-D fluid regions; see lattice_fill_3d.hpp.
#include "lattice_fill_3d.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace sluice {
namespace {

// Triangles binned on a grid of cubic cells of side dr, each in every cell its bounding box
// grown by dr/2 touches.
class TriangleBins {
 public:
  TriangleBins(const BoundaryMesh3D& mesh, double dr) : dr_(dr) {
    lo_ = hi_ = mesh.vertex.front();
    for (const Vec3& v : mesh.vertex) {
      lo_ = lo_.cwiseMin(v);
      hi_ = hi_.cwiseMax(v);
    }
    lo_ -= Vec3::Constant(dr);
    for (int d = 0; d < 3; ++d)
      n_[d] = static_cast<int>(std::floor((hi_[d] + dr - lo_[d]) / dr)) + 1;
    cells_.resize(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2]);
    for (std::size_t t = 0; t < mesh.n_triangles(); ++t) {
      const auto c = mesh.corners(t);
      const Vec3 a = c[0].cwiseMin(c[1]).cwiseMin(c[2]) - Vec3::Constant(0.5 * dr);
      const Vec3 b = c[0].cwiseMax(c[1]).cwiseMax(c[2]) + Vec3::Constant(0.5 * dr);
      const auto ia = cell_of(a), ib = cell_of(b);
      for (int i = ia[0]; i <= ib[0]; ++i)
        for (int j = ia[1]; j <= ib[1]; ++j)
          for (int k = ia[2]; k <= ib[2]; ++k)
            cells_[index({i, j, k})].push_back(static_cast<int>(t));
    }
  }

  // Triangles whose grown box may hold p (empty outside the grid).
  const std::vector<int>& near(const Vec3& p) const {
    const auto c = cell_of(p);
    for (int d = 0; d < 3; ++d) {
      if (c[d] < 0 || c[d] >= n_[d]) return empty_;
    }
    return cells_[index(c)];
  }

 private:
  std::array<int, 3> cell_of(const Vec3& p) const {
    std::array<int, 3> c{};
    for (int d = 0; d < 3; ++d) {
      c[d] = std::clamp(static_cast<int>(std::floor((p[d] - lo_[d]) / dr_)), -1, n_[d]);
    }
    return c;
  }
  std::size_t index(const std::array<int, 3>& c) const {
    return (static_cast<std::size_t>(c[0]) * n_[1] + c[1]) * n_[2] + c[2];
  }

  double dr_;
  Vec3 lo_, hi_;
  std::array<int, 3> n_{};
  std::vector<std::vector<int>> cells_;
  std::vector<int> empty_;
};

}  // namespace

double winding_number_3d(const BoundaryMesh3D& mesh, const Vec3& p) {
  double sum = 0.0;
  for (std::size_t t = 0; t < mesh.n_triangles(); ++t) {
    const auto c = mesh.corners(t);
    sum += triangle_solid_angle(p, c[0], c[1], c[2]);
  }
  return sum / (4.0 * std::numbers::pi);
}

std::vector<Vec3> fill_fluid_3d(const BoundaryMesh3D& mesh, double dr, const Vec3& origin,
                                const std::optional<LatticeBox3D>& clip) {
  std::vector<Vec3> out;
  if (mesh.n_triangles() == 0) return out;
  Vec3 lo = mesh.vertex.front(), hi = lo;
  for (const Vec3& v : mesh.vertex) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  if (clip) {
    lo = lo.cwiseMax(clip->lo);
    hi = hi.cwiseMin(clip->hi);
  }
  std::array<int, 3> first{}, last{};
  for (int d = 0; d < 3; ++d) {
    first[d] = static_cast<int>(std::ceil((lo[d] - origin[d]) / dr - 1e-9));
    last[d] = static_cast<int>(std::floor((hi[d] - origin[d]) / dr + 1e-9));
  }
  const TriangleBins bins(mesh, dr);
  for (int i = first[0]; i <= last[0]; ++i) {
    for (int j = first[1]; j <= last[1]; ++j) {
      std::optional<int> winding;  // of the previous point of this column
      bool previous_near = true;
      for (int k = first[2]; k <= last[2]; ++k) {
        const Vec3 p = origin + dr * Vec3(i, j, k);
        const auto& near = bins.near(p);
        // The step from the previous point (dr along z) lies in its cell and p's: with no
        // triangle's box in either, it crosses no triangle and the winding number stays.
        if (!winding || previous_near || !near.empty()) {
          winding = static_cast<int>(std::lround(winding_number_3d(mesh, p)));
        }
        previous_near = !near.empty();
        if (*winding != 1) continue;
        const bool off_walls = std::all_of(near.begin(), near.end(), [&](int t) {
          const auto c = mesh.corners(static_cast<std::size_t>(t));
          return distance_to_triangle(p, c[0], c[1], c[2]) >= 0.5 * dr;
        });
        if (off_walls) out.push_back(p);
      }
    }
  }
  return out;
}

}  // namespace sluice
