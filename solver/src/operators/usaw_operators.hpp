// The USAW differential operators at particle a (seed paper section 3), for scalar (double) and
// vector (Vec<Dim>) fields alike; boundary terms take per-segment boundary data so a Dirichlet
// value A_s or a Neumann gradient (dA/dn)_s can be prescribed on every segment:
//   G+ (eq. 5):  (1/gamma_a) sum_b V_b (A_a + A_b) grad w_ab - (1/gamma_a) sum_s (A_a + A_s) grad gamma_as
//   G- (eq. 9): -(1/gamma_a) sum_b V_b A_ab (x) grad w_ab + (1/gamma_a) sum_s A_as (x) grad gamma_as
//   D  (eq. 10): -(1/gamma_a) sum_b V_b A_ab . grad w_ab  + (1/gamma_a) sum_s A_as . grad gamma_as
//   L  (eq. 12): (1/gamma_a) sum_b V_b (B_a + B_b) A_ab r_ab . grad w_ab / r_ab^2
//                - (2/gamma_a) sum_s B_s (dA/dn)_s |grad gamma_as|
// n_s points into the fluid, so (grad A)_s . grad gamma_as = (dA/dn)_s |grad gamma_as|.
// Each operator is the sum of a pair part and a boundary part, exposed separately so the
// antisymmetry of the pair terms can be checked on its own.
#pragma once

#include <span>
#include <type_traits>

#include "usaw_view.hpp"
#include "vec.hpp"

namespace sluice {

template <class T, int Dim>
using GradientOf = std::conditional_t<std::is_same_v<T, double>, Vec<Dim>, Mat<Dim>>;

template <class T>
T zero() {
  if constexpr (std::is_same_v<T, double>) {
    return 0.0;
  } else {
    return T::Zero();
  }
}

// A (x) g: a vector for a scalar A, the matrix A g^T for a vector A.
template <int Dim>
Vec<Dim> outer(double A, const Vec<Dim>& g) {
  return A * g;
}
template <int Dim>
Mat<Dim> outer(const Vec<Dim>& A, const Vec<Dim>& g) {
  return A * g.transpose();
}

template <int Dim, class T>
GradientOf<T, Dim> gradient_plus_pairs(const UsawView<Dim>& u, std::span<const T> A, std::size_t a) {
  GradientOf<T, Dim> sum = zero<GradientOf<T, Dim>>();
  for (const int b : u.particle_pairs.of(a)) {
    const Vec<Dim> grad_w = u.kernel.grad_w(u.r_ab(a, b));
    sum += u.volume[b] * outer<Dim>(T(A[a] + A[b]), grad_w);
  }
  return sum;
}

template <int Dim, class T>
GradientOf<T, Dim> gradient_plus_boundary(const UsawView<Dim>& u, std::span<const T> A,
                                          std::span<const T> A_s, std::size_t a) {
  GradientOf<T, Dim> sum = zero<GradientOf<T, Dim>>();
  const auto segments = u.segment_pairs.of(a);
  const auto* grad_gamma = u.grad_gamma.data() + u.segment_pairs.offset[a];
  for (std::size_t k = 0; k < segments.size(); ++k) {
    sum -= outer<Dim>(T(A[a] + A_s[segments[k]]), grad_gamma[k]);
  }
  return sum;
}

// eq. (5)
template <int Dim, class T>
GradientOf<T, Dim> gradient_plus(const UsawView<Dim>& u, std::span<const T> A,
                                 std::span<const T> A_s, std::size_t a) {
  return (gradient_plus_pairs(u, A, a) + gradient_plus_boundary(u, A, A_s, a)) / u.gamma[a];
}

// eq. (9)
template <int Dim, class T>
GradientOf<T, Dim> gradient_minus(const UsawView<Dim>& u, std::span<const T> A,
                                  std::span<const T> A_s, std::size_t a) {
  GradientOf<T, Dim> sum = zero<GradientOf<T, Dim>>();
  for (const int b : u.particle_pairs.of(a)) {
    const Vec<Dim> grad_w = u.kernel.grad_w(u.r_ab(a, b));
    sum -= u.volume[b] * outer<Dim>(T(A[a] - A[b]), grad_w);
  }
  const auto segments = u.segment_pairs.of(a);
  const auto* grad_gamma = u.grad_gamma.data() + u.segment_pairs.offset[a];
  for (std::size_t k = 0; k < segments.size(); ++k) {
    sum += outer<Dim>(T(A[a] - A_s[segments[k]]), grad_gamma[k]);
  }
  return sum / u.gamma[a];
}

// eq. (10)
template <int Dim>
double divergence(const UsawView<Dim>& u, std::span<const Vec<Dim>> A,
                  std::span<const Vec<Dim>> A_s, std::size_t a) {
  double sum = 0.0;
  for (const int b : u.particle_pairs.of(a)) {
    sum -= u.volume[b] * (A[a] - A[b]).dot(u.kernel.grad_w(u.r_ab(a, b)));
  }
  const auto segments = u.segment_pairs.of(a);
  const auto* grad_gamma = u.grad_gamma.data() + u.segment_pairs.offset[a];
  for (std::size_t k = 0; k < segments.size(); ++k) {
    sum += (A[a] - A_s[segments[k]]).dot(grad_gamma[k]);
  }
  return sum / u.gamma[a];
}

// The concentration deficit d_a = sum_b V_b grad w_ab - sum_s grad gamma_as = (gamma_a / 2) G+_a{1}.
// In the continuum the particle sum equals grad gamma_a over the whole fluid boundary, so d_a is the
// part of that boundary the segments do not describe: a free surface (d_a then points into the
// fluid), or the lattice's own mismatch next to a wall. For a linear field c . r the pair part of
// eq. (12) is exactly 2 c . d_a, which is the first-order error of the Laplacian there.
template <int Dim>
Vec<Dim> concentration_deficit(const UsawView<Dim>& u, std::size_t a) {
  Vec<Dim> d = Vec<Dim>::Zero();
  for (const int b : u.particle_pairs.of(a)) d += u.volume[b] * u.kernel.grad_w(u.r_ab(a, b));
  const auto segments = u.segment_pairs.of(a);
  const auto* grad_gamma = u.grad_gamma.data() + u.segment_pairs.offset[a];
  for (std::size_t k = 0; k < segments.size(); ++k) d -= grad_gamma[k];
  return d;
}

// The first moment M_a of eq. (9): G-_a{c . r} = M_a c for every linear field, M_a = I in the
// continuum. r_as(s) returns r_a - r_s for segment s (its midpoint, minimum image), the point
// where the mean of the two vertex values sits for a linear field.
template <int Dim, class SegmentOffset>
Mat<Dim> gradient_moment(const UsawView<Dim>& u, SegmentOffset&& r_as, std::size_t a) {
  Mat<Dim> m = Mat<Dim>::Zero();
  for (const int b : u.particle_pairs.of(a)) {
    const Vec<Dim> r = u.r_ab(a, b);
    m -= u.volume[b] * u.kernel.grad_w(r) * r.transpose();
  }
  const auto segments = u.segment_pairs.of(a);
  const auto* grad_gamma = u.grad_gamma.data() + u.segment_pairs.offset[a];
  for (std::size_t k = 0; k < segments.size(); ++k) m += grad_gamma[k] * r_as(segments[k]).transpose();
  return m / u.gamma[a];
}

// G- renormalised by its first moment (Bonet & Lok 1999 applied to eq. 9): exact for linear
// fields whatever the truncation of the kernel by walls or a free surface. Where the moment is
// nearly singular (a particle with few neighbours, det M < min_det) it falls back to G-.
template <int Dim, class SegmentOffset>
Mat<Dim> inverse_gradient_moment(const UsawView<Dim>& u, SegmentOffset&& r_as, std::size_t a, double min_det = 0.1) {
  const Mat<Dim> m = gradient_moment<Dim>(u, r_as, a);
  return m.determinant() > min_det ? Mat<Dim>(m.inverse()) : Mat<Dim>(Mat<Dim>::Identity());
}

template <int Dim, class SegmentOffset>
Vec<Dim> gradient_renormalised(const UsawView<Dim>& u, SegmentOffset&& r_as, std::span<const double> A,
                               std::span<const double> A_s, std::size_t a, double min_det = 0.1) {
  return inverse_gradient_moment<Dim>(u, r_as, a, min_det) * gradient_minus<Dim, double>(u, A, A_s, a);
}

// Pair part of eq. (12) with B_a + B_b; B empty means B = 1 everywhere.
template <int Dim, class T>
T laplacian_pairs(const UsawView<Dim>& u, std::span<const double> B, std::span<const T> A,
                  std::size_t a) {
  T sum = zero<T>();
  for (const int b : u.particle_pairs.of(a)) {
    const double r = u.r_ab(a, b).norm();
    const double B_ab = B.empty() ? 2.0 : B[a] + B[b];
    // r_ab . grad w_ab / r_ab^2 = w'(r) / r
    sum += (u.volume[b] * B_ab * u.kernel.dw_over_r(r)) * T(A[a] - A[b]);
  }
  return sum;
}

// Boundary part of eq. (12) with Neumann data given per particle-segment pair:
// flux(k, s) returns B_s (dA/dn)_s for the k-th segment s of a (e.g. the wall shear of eq. 20).
template <int Dim, class T, class Flux>
T laplacian_boundary_with(const UsawView<Dim>& u, Flux&& flux, std::size_t a) {
  T sum = zero<T>();
  const auto segments = u.segment_pairs.of(a);
  const std::size_t first = u.segment_pairs.offset[a];
  for (std::size_t k = 0; k < segments.size(); ++k) {
    sum -= (2.0 * u.grad_gamma[first + k].norm()) * T(flux(first + k, segments[k]));
  }
  return sum;
}

// Boundary part of eq. (12) with Neumann data per segment; B_s empty means B_s = 1.
template <int Dim, class T>
T laplacian_boundary(const UsawView<Dim>& u, std::span<const double> B_s,
                     std::span<const T> dAdn_s, std::size_t a) {
  return laplacian_boundary_with<Dim, T>(
      u, [&](std::size_t, int s) { return T((B_s.empty() ? 1.0 : B_s[s]) * dAdn_s[s]); }, a);
}

// eq. (12): div(B grad A) at a, with the Neumann data (dA/dn)_s on every segment.
template <int Dim, class T>
T laplacian(const UsawView<Dim>& u, std::span<const double> B, std::span<const double> B_s,
            std::span<const T> A, std::span<const T> dAdn_s, std::size_t a) {
  return (laplacian_pairs(u, B, A, a) + laplacian_boundary(u, B_s, dAdn_s, a)) / u.gamma[a];
}

// eq. (12) with B = 1.
template <int Dim, class T>
T laplacian(const UsawView<Dim>& u, std::span<const T> A, std::span<const T> dAdn_s, std::size_t a) {
  return laplacian<Dim, T>(u, {}, {}, A, dAdn_s, a);
}

}  // namespace sluice
