// The wall renormalisation factor gamma_a (eq. 6) and the triangle gradients grad gamma_as
// (eq. 7) in 3-D for the Wendland C2 kernel, all lengths in units of h below.
//
// grad gamma_as = n_s integral over s of w dS, in closed form (Mayrhofer et al. 2015, as written
// out in shared/notes/usaw_math.md section 1.3: edge terms I_e plus the uncut kernel disc, the
// latter with the sign corrected, see gamma_3d.cpp).
//
// gamma_a = 1 - sum_s gamma_as (divergence theorem, Violeau et al. 2014), with
//   gamma_as = z integral over s of Ftilde(|r_a - r'|) dS,
//   Ftilde(q) = 1/(4 pi q^3) - F(q),  F(q) = q^-3 integral_0^min(q,2) t^2 w(t) dt,
// z the signed height of r_a above the triangle's plane (> 0 on the fluid side). The singular part
// is the solid angle, exact (Van Oosterom & Strackee 1983): z integral of 1/(4 pi q^3) =
// Omega_s/4pi. The rest, z integral of F, is a sum over the edges of 1-D integrals (polar
// coordinates about the foot of r_a in the plane), each of a smooth function, by Gauss-Legendre on
// pieces split where q = 2 and graded towards the foot of the perpendicular; its error is measured
// in gamma_3d_test (below 1e-13 against twice the points).
//
// A vertex particle v: gamma_v = Omega_v / 4pi - sum_s gamma_as over the triangles not at v
// (those at v have z = 0 and subtend no angle at their own corner).
#pragma once

#include <span>

#include "boundary_mesh_3d.hpp"
#include "vec.hpp"

namespace sluice {

// Gauss-Legendre points per piece of the edge integrals of gamma_as.
inline constexpr int kGamma3DGaussPoints = 10;

// grad gamma_as of triangle (v0, v1, v2), counter-clockwise seen from the fluid.
Vec3 triangle_grad_gamma_3d(const Vec3& r_a, const Vec3& v0, const Vec3& v1, const Vec3& v2,
                            double h);

// gamma_as of the same triangle; n_gauss points per piece (the default, or more to measure the
// error).
double triangle_gamma_3d(const Vec3& r_a, const Vec3& v0, const Vec3& v1, const Vec3& v2, double h,
                         int n_gauss = kGamma3DGaussPoints);

// gamma of a free particle at r_a from the given triangles (those within 2h of it; any others add
// nothing). A particle sitting on a mesh vertex gets the vertex's value.
double gamma_free_3d(const Vec3& r_a, const BoundaryMesh3D& mesh, std::span<const int> triangles,
                     double h);

// gamma of the vertex particle on mesh vertex v.
double gamma_vertex_3d(int v, const BoundaryMesh3D& mesh, std::span<const int> triangles, double h);

// Eq. (8): grad gamma_a = sum_s grad gamma_as over the given triangles.
Vec3 grad_gamma_3d(const Vec3& r_a, const BoundaryMesh3D& mesh, std::span<const int> triangles,
                   double h);

}  // namespace sluice
