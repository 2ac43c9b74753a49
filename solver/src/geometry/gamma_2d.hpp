// The wall renormalisation factor gamma_a (eq. 6) and the segment gradients grad gamma_as (eq. 7)
// in 2-D, in closed form for the Wendland C2 kernel (shared/notes/usaw_math.md section 1.2;
// Ferrand et al. 2013 for grad gamma_as, Leroy et al. 2014 for the analytical gamma):
//   gamma_a = 1 - sum_s gamma_as            for a free particle inside the fluid,
//   gamma_v = theta_v / (2 pi) - sum_s gamma_as   over segments not adjacent to vertex v,
//   gamma_as = (1/2pi)[atan(t1/d) - atan(t0/d)] - (7/4pi) d [H(t1) - H(t0)],
//   |grad gamma_as| = (7 / (4 pi h)) [G(t1) - G(t0)],  grad gamma_as = |grad gamma_as| n_s,
// with d the signed distance (in h) to the segment line and t0, t1 the clipped end abscissae.
#pragma once

#include <span>

#include "boundary_mesh_2d.hpp"
#include "vec.hpp"

namespace sluice {

struct SegmentGamma {
  double gamma_as = 0.0;
  Vec2 grad_gamma_as = Vec2::Zero();
};

// Contribution of the segment v0 -> v1 (fluid on its left) to gamma_a and to grad gamma_a.
SegmentGamma segment_gamma_2d(const Vec2& r_a, const Vec2& v0, const Vec2& v1, double h);

// The image of r_a nearest the start of segment s: r_a itself, bit for bit, unless a period is
// added (start + (r_a - start) would round r_a, which next to a corner moves it by a visible
// fraction of its distance to the corner).
inline Vec2 image_near_segment(const Vec2& r_a, const BoundaryMesh2D& mesh, int s, const Periodicity<2>& periodicity) {
  const Vec2 offset = r_a - mesh.segment_start(s);
  const Vec2 image = periodicity.min_image(offset);
  return image == offset ? r_a : Vec2(mesh.segment_start(s) + image);
}

// gamma of a free particle at r_a, from the segments within its support.
double gamma_free_2d(const Vec2& r_a, const BoundaryMesh2D& mesh, std::span<const int> segments,
                     double h, const Periodicity<2>& periodicity = {});

// gamma of the vertex particle sitting on mesh vertex v.
double gamma_vertex_2d(int v, const BoundaryMesh2D& mesh, std::span<const int> segments, double h,
                       const Periodicity<2>& periodicity = {});

}  // namespace sluice
