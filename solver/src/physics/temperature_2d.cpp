// Temperature; see temperature_2d.hpp for the scheme and its wall terms.
#include "temperature_2d.hpp"

#include <algorithm>
#include <limits>

#include "usaw_operators.hpp"

namespace sluice {

Temperature2D::Temperature2D(UsawDiscretisation2D& disc, const TemperatureSpec& spec,
                             std::vector<ThermalBoundarySpec> thermal, double dr)
    : disc_(disc), spec_(spec), thermal_(std::move(thermal)), dr_(dr) {
  const auto& mesh = disc_.mesh;
  thermal_.resize(mesh.polyline_kind.size());
  // What each vertex imposes: a Dirichlet wall its temperature, an inlet its inflow temperature.
  vertex_fixed_.assign(mesh.n_vertices(), 0);
  vertex_value_.assign(mesh.n_vertices(), spec_.initial);
  for (std::size_t v = 0; v < mesh.n_vertices(); ++v) {
    const auto i = static_cast<std::size_t>(mesh.vertex_polyline[v]);
    const BoundaryKind kind = mesh.polyline_kind[i];
    if (kind == BoundaryKind::velocity) {
      vertex_fixed_[v] = 1;
      vertex_value_[v] = thermal_[i].temperature.value_or(spec_.initial);
      continue;
    }
    // A Dirichlet wall holds T_w at both its ends: a polyline owns only its first vertex, its last
    // is the next polyline's (an adiabatic wall's, say), whose no-exchange mean lowered the
    // gradient of the wall's last segment. Between two Dirichlet walls: the mean of their values.
    int n_dirichlet = 0;
    double sum = 0.0;
    for (const int s : mesh.vertex_segments[v]) {
      if (s < 0 || mesh.segment_kind[static_cast<std::size_t>(s)] != BoundaryKind::wall) continue;
      const auto& imposed = thermal_[static_cast<std::size_t>(mesh.segment_polyline[static_cast<std::size_t>(s)])].temperature;
      if (!imposed) continue;
      ++n_dirichlet;
      sum += *imposed;
    }
    if (n_dirichlet > 0) {
      vertex_fixed_[v] = 1;
      vertex_value_[v] = sum / n_dirichlet;
    }
  }
  segment_condition_.assign(mesh.n_segments(), SegmentCondition::flux);
  segment_gradient_.assign(mesh.n_segments(), 0.0);
  for (std::size_t s = 0; s < mesh.n_segments(); ++s) {
    const auto i = static_cast<std::size_t>(mesh.segment_polyline[s]);
    if (mesh.segment_kind[s] != BoundaryKind::wall) continue;  // openings: (dT/dn)_s = 0, eq. (20)
    if (thermal_[i].temperature) {
      segment_condition_[s] = SegmentCondition::dirichlet;
    } else if (thermal_[i].heat_flux) {
      // q = -kappa dT/dn with n into the fluid
      segment_gradient_[s] = -*thermal_[i].heat_flux / spec_.diffusivity;
    }
  }
}

void Temperature2D::initialise() {
  auto& p = disc_.particles;
  p.enable_temperature(spec_.initial);
  set_vertex_temperatures();
}

void Temperature2D::set_vertex_temperatures() {
  auto& p = disc_.particles;
  const auto view = disc_.view();
  // The imposed fluxes' scale: |s| / (2 sum_{a free} V_a |grad gamma_as|) on each segment.
  const auto& mesh = disc_.mesh;
  flux_scale_.assign(mesh.n_segments(), 0.0);
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (p.kind[a] != ParticleKind::free) continue;
    const auto segments = disc_.segment_pairs.of(a);
    const std::size_t first = disc_.segment_pairs.offset[a];
    for (std::size_t k = 0; k < segments.size(); ++k) {
      flux_scale_[static_cast<std::size_t>(segments[k])] += p.volume[a] * disc_.grad_gamma[first + k].norm();
    }
  }
  for (std::size_t s = 0; s < mesh.n_segments(); ++s) {
    flux_scale_[s] = flux_scale_[s] > 0.0 ? mesh.segment_length[s] / (2.0 * flux_scale_[s]) : 0.0;
  }
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (p.kind[a] == ParticleKind::free) continue;
    const auto v = static_cast<std::size_t>(p.vertex_id[a]);
    if (vertex_fixed_[v]) {
      p.temperature[a] = vertex_value_[v];
      continue;
    }
    double weight = 0.0, sum = 0.0;
    for (const int b : disc_.particle_pairs.of(a)) {
      if (p.kind[static_cast<std::size_t>(b)] != ParticleKind::free) continue;
      const double f = p.volume[b] * disc_.kernel.dw_over_r(view.r_ab(a, static_cast<std::size_t>(b)).norm());
      weight += f;
      sum += f * p.temperature[b];
    }
    if (weight != 0.0) p.temperature[a] = sum / weight;  // else: the value it had
  }
}

double Temperature2D::diffusion(std::size_t a) const {
  const auto& p = disc_.particles;
  const auto& mesh = disc_.mesh;
  const auto view = disc_.view();
  const auto gradient = [&](std::size_t, int s) {
    if (segment_condition_[s] == SegmentCondition::flux) return segment_gradient_[s] * flux_scale_[s];
    // eqs (20), (21): (T_a - T_s) / max(r_as . n_s, dr), T_s the mean of its vertices
    const auto [v0, v1] = mesh.segment_vertices[s];
    const double t_s = 0.5 * (p.temperature[disc_.particle_of_vertex[v0]] + p.temperature[disc_.particle_of_vertex[v1]]);
    const double normal_distance = disc_.r_a_to_segment_start(a, s).dot(mesh.segment_normal[s]);
    return (p.temperature[a] - t_s) / std::max(normal_distance, dr_);
  };
  // The pair part of eq. (12), laplacian_pairs with B = 1, except that a vertex's volume counts
  // only where it is positive: an opening vertex may hold a negative one (eqs 15-18), which turned
  // its weight negative and pushed the fluid beside an inlet at T = 1 below T = 0 (by 1e-4 in the
  // open channel of Temperature2D.InletReleasesParticlesAtItsTemperature).
  double pairs = 0.0;
  for (const int b : disc_.particle_pairs.of(a)) {
    const double volume = std::max(p.volume[b], 0.0);
    pairs += (volume * 2.0 * disc_.kernel.dw_over_r(view.r_ab(a, static_cast<std::size_t>(b)).norm())) *
             (p.temperature[a] - p.temperature[b]);
  }
  const double lap = (pairs + laplacian_boundary_with<2, double>(view, gradient, a)) / p.gamma[a];
  return spec_.diffusivity * lap;
}

double Temperature2D::rate(std::size_t a) const {
  return diffusion(a) - spec_.mean_gradient.dot(disc_.particles.velocity[a]);
}

double Temperature2D::heat_content() const {
  const auto& p = disc_.particles;
  double content = 0.0;
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (p.kind[a] == ParticleKind::free) content += p.volume[a] * p.gamma[a] * p.temperature[a];
  }
  return content;
}

HeatReport Temperature2D::advance(double dt) {
  auto& p = disc_.particles;
  increment_.assign(p.size(), 0.0);
  diffusion_.assign(p.size(), 0.0);
  const auto n = static_cast<std::ptrdiff_t>(p.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t ia = 0; ia < n; ++ia) {
    const auto a = static_cast<std::size_t>(ia);
    if (p.kind[a] != ParticleKind::free) continue;
    diffusion_[a] = diffusion(a);
    increment_[a] = dt * (diffusion_[a] - spec_.mean_gradient.dot(p.velocity[a]));
  }
  // the sums in particle order: the same whatever the number of threads
  double wall_rate = 0.0, source_rate = 0.0;
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (p.kind[a] != ParticleKind::free) continue;
    wall_rate += p.volume[a] * p.gamma[a] * diffusion_[a];
    source_rate += p.volume[a] * p.gamma[a] * -spec_.mean_gradient.dot(p.velocity[a]);
  }
  HeatReport report;
  report.wall_rate = wall_rate;
  report.source_rate = source_rate;
  report.t_min = std::numeric_limits<double>::infinity();
  report.t_max = -report.t_min;
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (p.kind[a] != ParticleKind::free) continue;
    p.temperature[a] += increment_[a];
    report.t_min = std::min(report.t_min, p.temperature[a]);
    report.t_max = std::max(report.t_max, p.temperature[a]);
  }
  report.content = heat_content();
  return report;
}

}  // namespace sluice
