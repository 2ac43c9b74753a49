// Closed forms of gamma_as and |grad gamma_as| for the 2-D Wendland C2 kernel; see gamma_2d.hpp.
#include "gamma_2d.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sluice {
namespace {

constexpr double kPi = std::numbers::pi;

// Below this |d| (in units of h) the asinh terms, weighted by d^4, vanish to round-off (and
// asinh(t / d) would overflow).
constexpr double kTinyDistance = 1e-12;

// Antiderivative of f(sqrt(delta^2 + t^2)), f(q) = (1 - q/2)^4 (2q + 1): the line integral of w.
double line_integral_G(double t, double delta) {
  const double t2 = t * t, t3 = t2 * t, t5 = t3 * t2;
  const double d2 = delta * delta, d4 = d2 * d2, d6 = d4 * d2;
  const double s = std::sqrt(d2 + t2);
  double g = t - (5.0 / 6.0) * t3 - (3.0 / 16.0) * t5 - 2.5 * d2 * t - (5.0 / 8.0) * d2 * t3 -
             (15.0 / 16.0) * d4 * t +
             s * t *
                 (t2 * t2 / 48.0 + (5.0 / 8.0) * t2 + (13.0 / 192.0) * d2 * t2 +
                  (25.0 / 16.0) * d2 + (11.0 / 128.0) * d4);
  if (delta > kTinyDistance) g += ((15.0 / 16.0) * d4 + (5.0 / 128.0) * d6) * std::asinh(t / delta);
  return g;
}

// Antiderivative of the smooth part of the gamma integrand, (7/4pi) Q(q)/q^2 along the line.
double line_integral_H(double t, double delta) {
  const double t2 = t * t, t3 = t2 * t, t5 = t3 * t2;
  const double d2 = delta * delta, d4 = d2 * d2, d6 = d4 * d2;
  const double s = std::sqrt(d2 + t2);
  double g = 0.5 * t - (5.0 / 24.0) * t3 - t5 / 32.0 - (5.0 / 8.0) * d2 * t -
             (5.0 / 48.0) * d2 * t3 - (5.0 / 32.0) * d4 * t +
             s * t *
                 (t2 * t2 / 336.0 + t2 / 8.0 + (13.0 / 1344.0) * d2 * t2 + (5.0 / 16.0) * d2 +
                  (11.0 / 896.0) * d4);
  if (delta > kTinyDistance) g += ((3.0 / 16.0) * d4 + (5.0 / 896.0) * d6) * std::asinh(t / delta);
  return g;
}

}  // namespace

SegmentGamma segment_gamma_2d(const Vec2& r_a, const Vec2& v0, const Vec2& v1, double h) {
  const Vec2 edge = v1 - v0;
  const Vec2 e = edge / edge.norm();
  const Vec2 n(-e.y(), e.x());
  // Every length from the end nearer r_a: next to a corner d and t are tiny, and measured from
  // the far end they would carry its rounding error (1e-16 |edge|) into the subtended angle.
  const Vec2 to_v0 = v0 - r_a, to_v1 = v1 - r_a;
  const double d = -(to_v0.squaredNorm() <= to_v1.squaredNorm() ? to_v0 : to_v1).dot(n) / h;
  SegmentGamma out;
  if (std::abs(d) >= 2.0) return out;
  const double t0 = to_v0.dot(e) / h;
  const double t1 = to_v1.dot(e) / h;
  const double half_chord = std::sqrt(4.0 - d * d);
  const double t0c = std::clamp(t0, -half_chord, half_chord);
  const double t1c = std::clamp(t1, -half_chord, half_chord);
  if (t1c <= t0c) return out;
  const double delta = std::abs(d);
  const double grad_magnitude =
      7.0 / (4.0 * kPi * h) * (line_integral_G(t1c, delta) - line_integral_G(t0c, delta));
  out.grad_gamma_as = grad_magnitude * n;
  if (d != 0.0) {
    // The subtended angle atan(t1 / d) - atan(t0 / d), taken from the two (clipped) end vectors
    // (t0, -d) and (t1, -d) directly: atan2(cross, dot) stays exact as d and t tend to 0 together
    // next to a corner, where t / d is anything and the difference of atans loses it.
    const double angle = std::atan2(d * (t1c - t0c), t0c * t1c + d * d);
    out.gamma_as =
        angle / (2.0 * kPi) -
        7.0 / (4.0 * kPi) * d * (line_integral_H(t1c, delta) - line_integral_H(t0c, delta));
  } else {
    // On the segment's own line: the limit from the fluid side (d -> 0+), where the angle tends
    // to pi inside the segment and 0 beyond its ends. At an end point (t = 0) the limit depends
    // on the direction; gamma_free_2d takes a particle sitting on a mesh vertex to the vertex
    // value instead.
    const auto sign = [](double t) { return t > 0.0 ? 1.0 : (t < 0.0 ? -1.0 : 0.0); };
    out.gamma_as = 0.25 * (sign(t1c) - sign(t0c));
  }
  return out;
}

double gamma_free_2d(const Vec2& r_a, const BoundaryMesh2D& mesh, std::span<const int> segments,
                     double h, const Periodicity<2>& periodicity) {
  // A free particle released at an opening's vertex (seed section 5.1) sits on it: its gamma is
  // the vertex's, theta_v / (2 pi) less the other segments (the limit from inside the fluid).
  for (const int s : segments) {
    for (const int v : mesh.segment_vertices[static_cast<std::size_t>(s)]) {
      if (periodicity.min_image(r_a - mesh.vertex[static_cast<std::size_t>(v)]).norm() <= kTinyDistance * h) {
        return gamma_vertex_2d(v, mesh, segments, h, periodicity);
      }
    }
  }
  double gamma = 1.0;
  for (const int s : segments) {
    gamma -= segment_gamma_2d(image_near_segment(r_a, mesh, s, periodicity), mesh.segment_start(s),
                              mesh.segment_end(s), h).gamma_as;
  }
  return gamma;
}

double gamma_vertex_2d(int v, const BoundaryMesh2D& mesh, std::span<const int> segments, double h,
                       const Periodicity<2>& periodicity) {
  const auto [s_in, s_out] = mesh.vertex_segments[v];
  double gamma = mesh.vertex_angle[v] / (2.0 * kPi);
  for (const int s : segments) {
    if (s == s_in || s == s_out) continue;
    gamma -= segment_gamma_2d(image_near_segment(mesh.vertex[v], mesh, s, periodicity),
                              mesh.segment_start(s), mesh.segment_end(s), h).gamma_as;
  }
  return gamma;
}

}  // namespace sluice
