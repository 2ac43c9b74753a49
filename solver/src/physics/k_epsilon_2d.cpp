// k-epsilon on the USAW particles; see k_epsilon_2d.hpp for the scheme and its wall terms.
#include "k_epsilon_2d.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "k_epsilon_closure.hpp"
#include "log_law_inlet.hpp"
#include "neighbour_list.hpp"
#include "temperature_2d.hpp"
#include "wall_function.hpp"

namespace sluice {
namespace {

bool is_free(const Particles<2>& p, std::size_t a) { return p.kind[a] == ParticleKind::free; }

}  // namespace

KEpsilon2D::KEpsilon2D(UsawDiscretisation2D& disc, const TurbulenceSpec& spec, const FluidProperties& fluid,
                       double dr)
    : disc_(disc), spec_(spec), fluid_(fluid), dr_(dr) {
  // log-law inlets (eq. 38): their bed along -g, where their vertices' k and epsilon are imposed
  const auto& mesh = disc_.mesh;
  for (std::size_t i = 0; i < mesh.polyline_name.size(); ++i) {
    if (mesh.polyline_kind[i] != BoundaryKind::velocity || mesh.polyline_opening[i].profile != OpeningSpec::Profile::log_law) continue;
    if (!(fluid_.gravity.norm() > 0.0)) continue;  // OpenBoundaries2D refuses the scene
    log_law_bed_.resize(mesh.polyline_name.size(), 0.0);
    log_law_bed_[i] = polyline_bed_level(mesh, static_cast<int>(i), -fluid_.gravity.normalized());
  }
}

void KEpsilon2D::initialise() {
  auto& p = disc_.particles;
  p.enable_turbulence(spec_.initial_k, spec_.initial_epsilon);
  if (spec_.log_law_u_star) {
    for (std::size_t a = 0; a < p.size(); ++a) {
      if (!is_free(p, a)) continue;
      // the distance to the nearest wall segment of the whole mesh (once: all pairs)
      double y = std::numeric_limits<double>::infinity();
      const auto& mesh = disc_.mesh;
      for (std::size_t s = 0; s < mesh.n_segments(); ++s) {
        if (mesh.segment_kind[s] != BoundaryKind::wall) continue;
        const int is = static_cast<int>(s);
        const Vec2 image = mesh.segment_start(is) + disc_.r_a_to_segment_start(a, is);
        y = std::min(y, distance_to_segment(image, mesh.segment_start(is), mesh.segment_end(is)));
      }
      if (!std::isfinite(y)) continue;  // no wall: the uniform start
      // eq. (38), its factor (1 - y/d) held at 0.1 or above: the middle of a channel starts turbulent
      const LogLawState s = log_law_profile(spec_, *spec_.log_law_u_star, y, spec_.log_law_depth, fluid_.nu, 0.1);
      p.velocity[a] = Vec2(s.u, 0.0);
      p.k[a] = s.k;
      p.epsilon[a] = s.epsilon;
    }
  }
  set_vertex_values();
  update_eddy_viscosity();
}

double KEpsilon2D::nearest_wall(std::size_t a, Vec2& normal, Vec2& wall_velocity) const {
  const auto& mesh = disc_.mesh;
  double best = std::numeric_limits<double>::infinity();
  for (const int s : disc_.segment_pairs.of(a)) {
    if (mesh.segment_kind[s] != BoundaryKind::wall) continue;
    const Vec2 image = mesh.segment_start(s) + disc_.r_a_to_segment_start(a, s);
    const double d = distance_to_segment(image, mesh.segment_start(s), mesh.segment_end(s));
    if (d < best) {
      best = d;
      normal = mesh.segment_normal[s];
      wall_velocity = mesh.segment_wall_velocity[s];
    }
  }
  return best;
}

double KEpsilon2D::first_row_shear_velocity(std::span<const Vec2> velocity, std::size_t a, double& y) const {
  Vec2 n = Vec2::Zero(), u_w = Vec2::Zero();
  y = nearest_wall(a, n, u_w);
  if (!std::isfinite(y)) return 0.0;
  y = std::max(y, 0.5 * dr_);
  const Vec2 rel = velocity[a] - u_w;
  const Vec2 tangential = rel - rel.dot(n) * n;
  return wall_shear_velocity(spec_, tangential.norm(), y, fluid_.nu);
}

// Stage 1: the no-exchange means on the vertex particles, nu_T = 0 there.
void KEpsilon2D::set_vertex_values() {
  auto& p = disc_.particles;
  const auto view = disc_.view();
  const auto& mesh = disc_.mesh;
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (is_free(p, a)) continue;
    const auto v = static_cast<std::size_t>(p.vertex_id[a]);
    const auto line = static_cast<std::size_t>(mesh.vertex_polyline[v]);
    if (mesh.vertex_kind[v] == BoundaryKind::velocity && mesh.polyline_opening[line].profile == OpeningSpec::Profile::log_law &&
        line < log_law_bed_.size()) {
      // a log-law inlet imposes eq. (38) where it is wet (the particles it releases carry it)
      const LogLawInlet inlet(mesh.polyline_opening[line]);
      const double z = mesh.vertex[v].dot(-fluid_.gravity.normalized()) - log_law_bed_[line];
      if (inlet.inflows(z)) {
        const LogLawState s = inlet.state(z);
        p.k[a] = std::max(s.k, spec_.k_min);
        p.epsilon[a] = std::max(s.epsilon, spec_.epsilon_min);
        continue;
      }
    }
    double weight = 0.0, k = 0.0, eps = 0.0;
    for (const int b : disc_.particle_pairs.of(a)) {
      if (!is_free(p, static_cast<std::size_t>(b))) continue;
      const double f = p.volume[b] * disc_.kernel.dw_over_r(view.r_ab(a, static_cast<std::size_t>(b)).norm());
      weight += f;
      k += f * p.k[b];
      eps += f * p.epsilon[b];
    }
    if (weight != 0.0) {
      p.k[a] = std::max(k / weight, spec_.k_min);
      p.epsilon[a] = std::max(eps / weight, spec_.epsilon_min);
    }
  }
}

void KEpsilon2D::update_eddy_viscosity() {
  auto& p = disc_.particles;
  const auto& mesh = disc_.mesh;
  nu_t_.assign(p.size(), 0.0);
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (is_free(p, a)) nu_t_[a] = sluice::eddy_viscosity(spec_, p.k[a], p.epsilon[a]);  // eq. (2)
  }
  // c_s = |s| / (2 sum_{a free} V_a |grad gamma_as|), in particle order (thread-independent)
  wall_scale_.assign(mesh.n_segments(), 0.0);
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (!is_free(p, a)) continue;
    const auto segments = disc_.segment_pairs.of(a);
    const std::size_t first = disc_.segment_pairs.offset[a];
    for (std::size_t k = 0; k < segments.size(); ++k) {
      wall_scale_[static_cast<std::size_t>(segments[k])] += p.volume[a] * disc_.grad_gamma[first + k].norm();
    }
  }
  for (std::size_t s = 0; s < mesh.n_segments(); ++s) {
    wall_scale_[s] = wall_scale_[s] > 0.0 ? mesh.segment_length[s] / (2.0 * wall_scale_[s]) : 0.0;
  }
}

double KEpsilon2D::max_eddy_viscosity() const {
  const auto& p = disc_.particles;
  double m = 0.0;
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (is_free(p, a)) m = std::max(m, sluice::eddy_viscosity(spec_, p.k[a], p.epsilon[a]));
  }
  return m;
}

Mat<2> KEpsilon2D::velocity_gradient(std::span<const Vec2> velocity, std::size_t a) const {
  const auto& p = disc_.particles;
  const auto view = disc_.view();
  Mat<2> sum = Mat<2>::Zero(), moment = Mat<2>::Zero();
  for (const int ib : disc_.particle_pairs.of(a)) {
    const auto b = static_cast<std::size_t>(ib);
    if (!is_free(p, b)) continue;
    const Vec2 r = view.r_ab(a, b);
    const Vec2 grad_w = disc_.kernel.grad_w(r);
    sum += p.volume[b] * (velocity[b] - velocity[a]) * grad_w.transpose();
    moment -= p.volume[b] * r * grad_w.transpose();
  }
  // G M = sum: exact for u = u_0 + G x (M = I in the bulk of a lattice)
  if (std::abs(moment.determinant()) < 1e-2) return sum;
  return sum * moment.inverse();
}

double KEpsilon2D::scalar_diffusion(std::span<const double> field, double sigma, std::size_t a) const {
  const auto& p = disc_.particles;
  const auto view = disc_.view();
  const double b_a = fluid_.nu + nu_t_[a] / sigma;
  double sum = 0.0;
  for (const int ib : disc_.particle_pairs.of(a)) {
    const auto b = static_cast<std::size_t>(ib);
    const double volume = std::max(p.volume[b], 0.0);
    const double b_ab = b_a + fluid_.nu + nu_t_[b] / sigma;  // nu_T = 0 on vertices
    sum += volume * b_ab * disc_.kernel.dw_over_r(view.r_ab(a, b).norm()) * (field[a] - field[b]);
  }
  return sum / p.gamma[a];  // no boundary term: zero flux through the walls
}

void KEpsilon2D::advance(double dt, double expansion) {
  auto& p = disc_.particles;
  set_vertex_values();
  update_eddy_viscosity();  // nu_T^n
  k_next_.assign(p.size(), 0.0);
  eps_next_.assign(p.size(), 0.0);
  const bool buoyant = expansion != 0.0 && p.has_temperature;
  const auto n = static_cast<std::ptrdiff_t>(p.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t ia = 0; ia < n; ++ia) {
    const auto a = static_cast<std::size_t>(ia);
    if (!is_free(p, a)) continue;
    const KEpsilonValues now{p.k[a], p.epsilon[a]};
    double y = 0.0;
    const double u_star = first_row_shear_velocity(p.velocity, a, y);
    const bool first_row = u_star > 0.0 && y < kFirstRow * dr_;
    double P = 0.0;
    if (first_row) {
      P = u_star * u_star * u_star / (spec_.kappa * y);  // the wall function's production
    } else {
      P = production(spec_, now.k, now.epsilon, strain_rate(velocity_gradient(p.velocity, a)));  // eq. (3)
    }
    double G = 0.0;
    if (buoyant) {
      Vec2 grad_t = Vec2::Zero();
      const auto view = disc_.view();
      Mat<2> moment = Mat<2>::Zero();
      for (const int ib : disc_.particle_pairs.of(a)) {
        const auto b = static_cast<std::size_t>(ib);
        if (!is_free(p, b)) continue;
        const Vec2 r = view.r_ab(a, b);
        const Vec2 grad_w = disc_.kernel.grad_w(r);
        grad_t += p.volume[b] * (p.temperature[b] - p.temperature[a]) * grad_w;
        moment -= p.volume[b] * r * grad_w.transpose();
      }
      if (std::abs(moment.determinant()) >= 1e-2) grad_t = moment.transpose().inverse() * grad_t;
      G = buoyancy_production(expansion, nu_t_[a] / kTurbulentPrandtl, grad_t, fluid_.gravity);  // eq. (4)
    }
    const double d_k = scalar_diffusion(p.k, spec_.sigma_k, a);
    const double d_eps = scalar_diffusion(p.epsilon, spec_.sigma_eps, a);
    KEpsilonValues next = k_epsilon_step(spec_, now, dt, P, G, d_k, d_eps);  // eq. (13)
    if (first_row) {
      next.epsilon = std::max(std::pow(spec_.c_mu, 0.75) * std::pow(next.k, 1.5) / (spec_.kappa * y), spec_.epsilon_min);
    }
    k_next_[a] = next.k;
    eps_next_[a] = next.epsilon;
  }
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (!is_free(p, a)) continue;
    p.k[a] = k_next_[a];
    p.epsilon[a] = eps_next_[a];
  }
  set_vertex_values();
  update_eddy_viscosity();  // nu_T^{n+1} for the momentum equation
}

// c_s u_*,as^2 t_as on a wall segment (see the header).
Vec2 KEpsilon2D::wall_stress(std::span<const Vec2> velocity, std::size_t a, int s) const {
  const auto& mesh = disc_.mesh;
  const Vec2& n = mesh.segment_normal[s];
  const double y = std::max(disc_.r_a_to_segment_start(a, s).dot(n), 0.5 * dr_);
  const Vec2 rel = velocity[a] - mesh.segment_wall_velocity[s];
  const Vec2 tangential = rel - rel.dot(n) * n;
  const double u_t = tangential.norm();
  if (u_t == 0.0) return Vec2::Zero();
  const double u_star = wall_shear_velocity(spec_, u_t, y, fluid_.nu);
  return wall_scale_[s] * u_star * u_star * (tangential / u_t);
}

Vec2 KEpsilon2D::viscous_acceleration(std::span<const Vec2> velocity, std::size_t a) const {
  const auto& p = disc_.particles;
  const auto& mesh = disc_.mesh;
  const auto view = disc_.view();
  const double b_a = fluid_.nu + nu_t_[a];
  Vec2 sum = Vec2::Zero();
  for (const int ib : disc_.particle_pairs.of(a)) {
    const auto b = static_cast<std::size_t>(ib);
    if (!is_free(p, b) && mesh.vertex_kind[static_cast<std::size_t>(p.vertex_id[b])] == BoundaryKind::wall) continue;
    const double b_ab = b_a + fluid_.nu + nu_t_[b];
    sum += (p.volume[b] * b_ab * disc_.kernel.dw_over_r(view.r_ab(a, b).norm())) * (velocity[a] - velocity[b]);
  }
  const auto segments = disc_.segment_pairs.of(a);
  const std::size_t first = disc_.segment_pairs.offset[a];
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const int s = segments[k];
    Vec2 flux = Vec2::Zero();  // B_s (du/dn)_as
    if (mesh.segment_kind[s] == BoundaryKind::wall) {
      flux = wall_stress(velocity, a, s);
    } else if (mesh.segment_kind[s] == BoundaryKind::velocity) {
      const double normal_distance = disc_.r_a_to_segment_start(a, s).dot(mesh.segment_normal[s]);
      const auto [v0, v1] = mesh.segment_vertices[s];
      const Vec2 u_s = 0.5 * (velocity[disc_.particle_of_vertex[v0]] + velocity[disc_.particle_of_vertex[v1]]);
      flux = b_a * (velocity[a] - u_s) / std::max(normal_distance, dr_);  // eqs (20), (21)
    }  // pressure opening: (du/dn)_s = 0, eq. (25)
    sum -= 2.0 * disc_.grad_gamma[first + k].norm() * flux;
  }
  return sum / p.gamma[a];
}

TurbulenceReport KEpsilon2D::report(std::span<const Vec2> velocity) const {
  const auto& p = disc_.particles;
  const auto& mesh = disc_.mesh;
  TurbulenceReport r;
  Vec2 force = Vec2::Zero();
  std::vector<char> beside(mesh.n_segments(), 0);
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (!is_free(p, a)) continue;
    r.nu_t_max = std::max(r.nu_t_max, nu_t_[a]);
    r.k_max = std::max(r.k_max, p.k[a]);
    const auto segments = disc_.segment_pairs.of(a);
    const std::size_t first = disc_.segment_pairs.offset[a];
    for (std::size_t k = 0; k < segments.size(); ++k) {
      const int s = segments[k];
      if (mesh.segment_kind[s] != BoundaryKind::wall) continue;
      beside[static_cast<std::size_t>(s)] = 1;
      // V_a gamma_a times the acceleration's wall part -(2 / gamma_a) |grad gamma_as| flux
      force += p.volume[a] * 2.0 * disc_.grad_gamma[first + k].norm() * wall_stress(velocity, a, s);
    }
  }
  for (std::size_t s = 0; s < mesh.n_segments(); ++s) {
    if (beside[s]) r.wall_length += mesh.segment_length[s];
  }
  r.wall_force = force.norm();
  return r;
}

}  // namespace sluice
