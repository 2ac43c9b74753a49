// The log-law inlet of the seed paper (section 7.3, eqs 38-39): a velocity opening of
// profile = "log_law" imposes, at height z above its lowest point (along -g), 0 < z <= d,
//   u(z)   = u_* ((1/kappa) ln(z u_* / nu) + C_r)          (eq. 38; the sublayer's u_* z+ below
//                                                             y+_c, wall_function.hpp)
//   k(z)   = u_*^2 / sqrt(C_mu) (1 - z/d)
//   eps(z) = u_*^3 / (kappa z) (1 - z/d)
// along the inward normal, u_* the root of eq. (39), U = u_* ((ln(u_* d / nu) - 1)/kappa + C_r),
// for the opening's depth-mean speed U and depth d (Newton, wall_function.hpp; eq. 39 is the depth
// mean of eq. 38's u, unit test WallFunction.DepthMeanShearVelocityIsEq39AndTable2). Above d the
// opening takes no flux and imposes u = 0; whether it is dry there (p = 0) is measured, as for any
// opening, from the fluid beside it (OpenBoundaries2D::is_dry). The particles only sample u at the opening's vertices, and the
// trapezoid of eq. (15) over them (zero at the bed's wall vertex and at the first dry vertex) is
// not U d: OpenBoundaries2D scales the vertex speeds by U d / (that trapezoid) so that the opening
// passes exactly q = U d (as it scales the parabola). k and epsilon are the vertices' values where
// k-epsilon is on (KEpsilon2D), and the particles the inlet releases carry them.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "boundary_mesh_2d.hpp"
#include "wall_function.hpp"

namespace sluice {

struct LogLawInlet {
  TurbulenceSpec constants;  // kappa, C_r, C_mu of the opening
  double nu = 1e-6, mean_speed = 0.0, depth = 0.0, u_star = 0.0;

  explicit LogLawInlet(const OpeningSpec& spec) : nu(spec.log_law_nu), mean_speed(spec.mean_speed()), depth(spec.depth) {
    constants.kappa = spec.log_law_kappa;
    constants.c_r = spec.log_law_c_r;
    constants.c_mu = spec.log_law_c_mu;
    u_star = depth_mean_shear_velocity(constants, mean_speed, depth, nu);  // eq. (39)
  }

  // whether height z lies in the inflow, 0 < z <= d
  bool inflows(double z) const { return z > 0.0 && z <= depth * (1.0 + 1e-12); }

  // eq. (38), first line, at height z above the bed (0 above d or at the bed)
  double speed(double z) const { return inflows(z) ? log_law_profile(constants, u_star, z, depth, nu).u : 0.0; }

  // eq. (38) at height z (0 < z); k and epsilon vanish at z = d (the caller floors them)
  LogLawState state(double z) const { return log_law_profile(constants, u_star, z, depth, nu); }
};

// The residual of eq. (39) at u_*, relative to U: the iteration's convergence.
inline double eq39_residual(const TurbulenceSpec& c, double u_star, double U, double d, double nu) {
  return (u_star * ((std::log(u_star * d / nu) - 1.0) / c.kappa + c.c_r) - U) / U;
}

// The lowest point of polyline i along up = -g / |g| (its segments' end points: a corner with the
// bed is a wall vertex).
inline double polyline_bed_level(const BoundaryMesh2D& mesh, int polyline, const Vec2& up) {
  double bed = std::numeric_limits<double>::infinity();
  for (std::size_t s = 0; s < mesh.n_segments(); ++s) {
    if (mesh.segment_polyline[s] != polyline) continue;
    bed = std::min({bed, mesh.segment_start(s).dot(up), mesh.segment_end(s).dot(up)});
  }
  return bed;
}

}  // namespace sluice
