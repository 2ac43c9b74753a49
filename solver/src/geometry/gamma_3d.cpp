// grad gamma_as in closed form and gamma_as by solid angle plus edge quadrature; see gamma_3d.hpp.
#include "gamma_3d.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "gauss_legendre.hpp"

namespace sluice {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kAlpha = 21.0 / (16.0 * kPi);  // alpha_3 h^3

double sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

const GaussRule& rule(int n) {
  static const GaussRule standard = gauss_legendre(kGamma3DGaussPoints);
  if (n == kGamma3DGaussPoints) return standard;
  thread_local GaussRule other;
  if (static_cast<int>(other.x.size()) != n) other = gauss_legendre(n);
  return other;
}

// N(q) = integral_0^q t F(t) dt, F as in gamma_3d.hpp: a polynomial inside the support,
// (1/4pi)(3/2 - 1/q) beyond it. Coefficients of q^k for k = 2, 4, 5, 6, 7 (times alpha_3).
constexpr std::array<double, 8> kN = {0.0,        0.0,        1.0 / 6.0,     0.0,
                                      -1.0 / 8.0, 1.0 / 12.0, -15.0 / 672.0, 1.0 / 448.0};

double N_of(double q) {
  if (q >= 2.0) return (1.5 - 1.0 / q) / (4.0 * kPi);
  double sum = 0.0;
  for (int k = 7; k >= 0; --k) sum = sum * q + kN[k];
  return kAlpha * sum;
}

// [N(R) - N(z)] / (R^2 - z^2) with R^2 - z^2 = rho2 > 0, z >= 0: divided differences inside the
// support (no cancellation as R -> z).
double N_ratio(double R, double z, double rho2) {
  if (R > 2.0) return (N_of(R) - N_of(z)) / rho2;
  // D_k = (R^k - z^k) / (R - z) = sum_j R^j z^(k-1-j): D_1 = 1, D_(k+1) = R^k + z D_k.
  double sum = 0.0, D = 1.0, Rk = R;
  for (int k = 2; k <= 7; ++k) {
    D = Rk + z * D;
    Rk *= R;
    sum += kN[k] * D;
  }
  return kAlpha * sum / (R + z);
}

// integral from s0 to s1 of N_ratio along an edge line at in-plane distance c from the foot of
// r_a, r_a at height z (>= 0) above the plane.
double edge_integral(double c, double z, double s0, double s1, int n_gauss) {
  const double rho2 = z * z + c * c, rho = std::sqrt(rho2);
  std::vector<double> breaks = {s0, s1};
  auto add = [&](double s) {
    if (s > std::min(s0, s1) && s < std::max(s0, s1)) breaks.push_back(s);
  };
  add(0.0);
  if (rho2 < 4.0) {
    add(std::sqrt(4.0 - rho2));
    add(-std::sqrt(4.0 - rho2));
  }
  // R = sqrt(rho^2 + s^2) has branch points at s = +-i rho: grade the pieces geometrically
  // from s = 0 out to the ends, so each holds its nearest singularity at a fixed relative distance.
  const double reach = std::max(std::abs(s0), std::abs(s1));
  for (double g = rho; g < reach && breaks.size() < 120; g *= 2.0) {
    add(g);
    add(-g);
  }
  std::sort(breaks.begin(), breaks.end());
  const GaussRule& gl = rule(n_gauss);
  double total = 0.0;
  for (std::size_t i = 0; i + 1 < breaks.size(); ++i) {
    const double a = breaks[i], b = breaks[i + 1], mid = 0.5 * (a + b), half = 0.5 * (b - a);
    double piece = 0.0;
    for (std::size_t k = 0; k < gl.x.size(); ++k) {
      const double s = mid + half * gl.x[k];
      const double in_plane2 = c * c + s * s;
      piece += gl.w[k] * N_ratio(std::sqrt(z * z + in_plane2), z, in_plane2);
    }
    total += half * piece;
  }
  return s1 >= s0 ? total : -total;
}

bool touches_vertex(const BoundaryMesh3D& mesh, int t, int v) {
  const auto& tri = mesh.triangle[static_cast<std::size_t>(t)];
  return tri[0] == v || tri[1] == v || tri[2] == v;
}

}  // namespace

Vec3 triangle_grad_gamma_3d(const Vec3& r_a, const Vec3& v0, const Vec3& v1, const Vec3& v2,
                            double h) {
  const Vec3 n = (v1 - v0).cross(v2 - v0).normalized();
  // Lengths in h, relative to the barycentre (shared/notes/usaw_math.md section 1.3).
  const Vec3 centre = (v0 + v1 + v2) / 3.0;
  const Vec3 q = (r_a - centre) / h;
  const std::array<Vec3, 3> v = {(v0 - centre) / h, (v1 - centre) / h, (v2 - centre) / h};
  const double z = std::abs(q.dot(n));
  if (z >= 2.0) return Vec3::Zero();
  const double z2 = z * z, z4 = z2 * z2;
  double sum_edges = 0.0, theta_total = 0.0, theta_clipped = 0.0;
  for (int i = 0; i < 3; ++i) {
    const Vec3& vi = v[i];
    const Vec3& vj = v[(i + 1) % 3];
    const Vec3 u = (vi - vj).normalized();
    const Vec3 nu = n.cross(u);  // in the plane, out of the triangle
    const double p = nu.dot(q - vi);
    const double rho = std::sqrt(z2 + p * p);
    double si = (vi - q).dot(u), sj = (vj - q).dot(u);
    const double ap = std::abs(p);
    theta_total += sign(p) * (std::atan2(sj, ap) - std::atan2(si, ap));
    if (rho >= 2.0) continue;
    const double chord = std::sqrt(4.0 - rho * rho);
    si = sign(si) * std::min(std::abs(si), chord);
    sj = sign(sj) * std::min(std::abs(sj), chord);
    const double rho_i = std::min(std::sqrt(rho * rho + si * si), 2.0);
    const double rho_j = std::min(std::sqrt(rho * rho + sj * sj), 2.0);
    const double p2 = p * p, p4 = p2 * p2, p6 = p4 * p2;
    auto A = [&](double r, double s) {
      const double s2 = s * s;
      return 3.0 * z4 * (29.0 * r - 420.0) + p4 * (33.0 * r - 420.0) +
             2.0 * z2 * (756.0 * r - 210.0 * (8.0 + s2) + 19.0 * s2 * r) +
             4.0 * (336.0 + s2 * (s2 * (2.0 * r - 21.0) + 28.0 * (3.0 * r - 5.0))) +
             2.0 * p2 *
                 (420.0 * (r - 2.0) + 6.0 * z2 * (8.0 * r - 105.0) + s2 * (13.0 * r - 140.0));
    };
    const double B = 3.0 * (5.0 * p6 + 21.0 * p4 * (8.0 + z2) + 35.0 * p2 * z2 * (16.0 + z2) +
                            35.0 * z4 * (24.0 + z2));
    const double rho_floor = std::max(rho, 1e-7);  // acosh(rho_k / rho) as rho -> 0, times p -> 0
    const double angular = (std::atan2(z * sj, p * rho_j) - std::atan2(sj, p)) -
                           (std::atan2(z * si, p * rho_i) - std::atan2(si, p));
    const double radial = sj * A(rho_j, sj) - si * A(rho_i, si) +
                          B * (sign(sj) * std::acosh(std::max(rho_j / rho_floor, 1.0)) -
                               sign(si) * std::acosh(std::max(rho_i / rho_floor, 1.0)));
    sum_edges += (48.0 * z4 * z * (28.0 + z2) * angular + p * radial) / (2048.0 * kPi);
    theta_clipped += sign(p) * (std::atan2(sj, ap) - std::atan2(si, ap));
  }
  // The uncut part of the kernel disc, its sign corrected from the notes: with Theta as defined
  // there (sgn(p)[atan2(s_j,|p|) - atan2(s_i,|p|)]) Theta_tot is +2 pi for a foot inside the
  // triangle and the term is C (Theta_tot - Theta_clip); the notes' C (Theta_clip - Theta_tot)
  // gives -2 pi C under a large triangle (measured against quadrature in gamma_3d_test).
  const double c = 1.0 - 0.5 * z, c5 = c * c * c * c * c;
  const double disc =
      3.0 / (16.0 * kPi) * c5 * (2.0 + 5.0 * z + 4.0 * z2) * (theta_total - theta_clipped);
  return (sum_edges + disc) / h * n;
}

double triangle_gamma_3d(const Vec3& r_a, const Vec3& v0, const Vec3& v1, const Vec3& v2, double h,
                         int n_gauss) {
  if (distance_to_triangle(r_a, v0, v1, v2) >= 2.0 * h) return 0.0;
  const std::array<Vec3, 3> P = {(v0 - r_a) / h, (v1 - r_a) / h,
                                 (v2 - r_a) / h};  // r_a at the origin
  const Vec3 n = (P[1] - P[0]).cross(P[2] - P[0]).normalized();
  const double z = -P[0].dot(n);
  const Vec3 foot = -z * n;
  double edges = 0.0;
  for (int i = 0; i < 3; ++i) {
    const Vec3 &A = P[i], &B = P[(i + 1) % 3];
    const Vec3 t = (B - A).normalized();
    const double c = (A - foot).cross(t).dot(n);  // > 0 when the foot is on the triangle's side
    if (c == 0.0) continue;
    edges += c * edge_integral(c, std::abs(z), (A - foot).dot(t), (B - foot).dot(t), n_gauss);
  }
  return triangle_solid_angle(r_a, v0, v1, v2) / (4.0 * kPi) - z * edges;
}

double gamma_free_3d(const Vec3& r_a, const BoundaryMesh3D& mesh, std::span<const int> triangles,
                     double h) {
  for (const int t : triangles) {
    for (const int v : mesh.triangle[static_cast<std::size_t>(t)]) {
      if (r_a == mesh.vertex[static_cast<std::size_t>(v)])
        return gamma_vertex_3d(v, mesh, triangles, h);
    }
  }
  double gamma = 1.0;
  for (const int t : triangles) {
    const auto c = mesh.corners(static_cast<std::size_t>(t));
    gamma -= triangle_gamma_3d(r_a, c[0], c[1], c[2], h);
  }
  return gamma;
}

double gamma_vertex_3d(int v, const BoundaryMesh3D& mesh, std::span<const int> triangles,
                       double h) {
  const Vec3& r_v = mesh.vertex[static_cast<std::size_t>(v)];
  double gamma = mesh.vertex_solid_angle[static_cast<std::size_t>(v)] / (4.0 * kPi);
  for (const int t : triangles) {
    if (touches_vertex(mesh, t, v)) continue;
    const auto c = mesh.corners(static_cast<std::size_t>(t));
    gamma -= triangle_gamma_3d(r_v, c[0], c[1], c[2], h);
  }
  return gamma;
}

Vec3 grad_gamma_3d(const Vec3& r_a, const BoundaryMesh3D& mesh, std::span<const int> triangles,
                   double h) {
  Vec3 g = Vec3::Zero();
  for (const int t : triangles) {
    const auto c = mesh.corners(static_cast<std::size_t>(t));
    g += triangle_grad_gamma_3d(r_a, c[0], c[1], c[2], h);
  }
  return g;
}

}  // namespace sluice
