// Open boundaries in 2-D; see open_boundaries_2d.hpp.
#include "open_boundaries_2d.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "characteristic_outlet.hpp"
#include "format.hpp"
#include "input_error.hpp"
#include "log_law_inlet.hpp"

namespace sluice {
namespace {

bool is_free(const Particles<2>& p, std::size_t a) { return p.kind[a] == ParticleKind::free; }

}  // namespace

OpenBoundaries2D::OpenBoundaries2D(UsawDiscretisation2D& disc, double rho, const Vec2& gravity,
                                   double dr)
    : disc_(disc), rho_(rho), dr_(dr), gravity_(gravity) {
  const auto& mesh = disc_.mesh;
  ledger_of_polyline_.assign(mesh.polyline_name.size(), -1);
  for (std::size_t i = 0; i < mesh.polyline_name.size(); ++i) {
    if (mesh.polyline_kind[i] == BoundaryKind::wall) continue;
    ledger_of_polyline_[i] = static_cast<int>(ledger_.size());
    ledger_.push_back({mesh.polyline_name[i]});
    bool has_open_vertex = false;
    for (std::size_t v = 0; v < mesh.n_vertices(); ++v) {
      has_open_vertex = has_open_vertex || (mesh.vertex_kind[v] != BoundaryKind::wall && mesh.vertex_polyline[v] == static_cast<int>(i));
    }
    // sum_s S_s (u_v0 + u_v1) / 2 of the unscaled parabola over the opening's segments
    double discrete = 0.0, length = 0.0;
    for (std::size_t k = 0; k < mesh.n_segments(); ++k) {
      if (mesh.segment_polyline[k] != static_cast<int>(i)) continue;
      const auto [v0, v1] = mesh.segment_vertices[k];
      const auto shape = [&](int v) {
        if (mesh.vertex_kind[static_cast<std::size_t>(v)] == BoundaryKind::wall) return 0.0;
        const double s = mesh.vertex_arc[static_cast<std::size_t>(v)];
        return 6.0 * s * (1.0 - s);
      };
      discrete += mesh.segment_length[k] * 0.5 * (shape(v0) + shape(v1));
      length += mesh.segment_length[k];
    }
    parabolic_scale_.resize(mesh.polyline_name.size(), 1.0);
    parabolic_scale_[i] = discrete > 0.0 ? length / discrete : 1.0;
    if (mesh.polyline_kind[i] == BoundaryKind::velocity && mesh.polyline_opening[i].profile == OpeningSpec::Profile::log_law) {
      log_law_scale_.resize(mesh.polyline_name.size(), 1.0);
      log_law_scale_[i] = log_law_flux_scale(static_cast<int>(i), gravity);
    }
    if (!has_open_vertex) {
      throw InputError(disc_.source + ": opening '" + mesh.polyline_name[i] +
                       "' has no vertex of its own (its segments end on walls): refine it so that mass "
                       "leaving or entering through it has a vertex to go to");
    }
  }
  // The lowest point of each opening along -g, its segments' end points included (the corner
  // with the bed is a wall vertex): the bed of a solitary-wave inlet.
  bed_level_.assign(mesh.polyline_name.size(), std::numeric_limits<double>::infinity());
  if (gravity_.norm() > 0.0) {
    const Vec2 up = -gravity_.normalized();
    for (std::size_t s = 0; s < mesh.n_segments(); ++s) {
      const auto i = static_cast<std::size_t>(mesh.segment_polyline[s]);
      bed_level_[i] = std::min({bed_level_[i], mesh.segment_start(s).dot(up), mesh.segment_end(s).dot(up)});
    }
  }
  for (std::size_t i = 0; i < mesh.polyline_name.size(); ++i) {
    if (mesh.polyline_kind[i] == BoundaryKind::velocity && mesh.polyline_opening[i].profile == OpeningSpec::Profile::solitary &&
        !(gravity_.norm() > 0.0)) {
      throw InputError(disc_.source + ": opening '" + mesh.polyline_name[i] + "' has profile = \"solitary\", which needs gravity");
    }
  }
  // A characteristic opening measures depths along -g across a section of the flow: it needs
  // gravity and segments along g (a vertical section), the shallow-water picture it rests on.
  for (std::size_t s = 0; s < mesh.n_segments(); ++s) {
    const auto i = static_cast<std::size_t>(mesh.segment_polyline[s]);
    if (mesh.polyline_kind[i] != BoundaryKind::pressure ||
        mesh.polyline_opening[i].condition != OpeningSpec::PressureCondition::characteristic) {
      continue;
    }
    const std::string key = disc_.source + ": boundary '" + mesh.polyline_name[i] + "', condition = \"characteristic\"";
    if (!(gravity_.norm() > 0.0)) throw InputError(key + " needs gravity (fluid_properties.gravity is zero)");
    const Vec2 e = (mesh.segment_end(s) - mesh.segment_start(s)).normalized();
    if (std::abs(e.dot(gravity_.normalized())) < 1.0 - 1e-9) {
      throw InputError(key + " needs an opening along gravity (a vertical section): the segment from " +
                       format_point<2>(mesh.segment_start(s)) + " to " + format_point<2>(mesh.segment_end(s)) + " is not");
    }
  }
  level_.assign(mesh.polyline_name.size(), 0.0);
  measured_depth_.assign(mesh.polyline_name.size(), 0.0);
  measured_speed_.assign(mesh.polyline_name.size(), 0.0);
  vertex_pressure_.assign(mesh.n_vertices(), 0.0);
  segment_pressure_.assign(mesh.n_segments(), 0.0);
  for (std::size_t s = 0; s < mesh.n_segments(); ++s) {
    if (is_radiative(static_cast<int>(s))) {
      // p_s^0: pressure, over the still water's hydrostatic field where the opening has a level
      segment_pressure_[s] = spec_of_segment(static_cast<int>(s)).pressure +
                             still_pressure(static_cast<int>(s), mesh.segment_midpoint(s));
    }
  }
  evaluate_pressure_conditions();
}

bool OpenBoundaries2D::is_open_vertex(std::size_t a) const {
  const auto& p = disc_.particles;
  return p.kind[a] == ParticleKind::vertex &&
         disc_.mesh.vertex_kind[static_cast<std::size_t>(p.vertex_id[a])] != BoundaryKind::wall;
}

int OpenBoundaries2D::opening_of(int s) const {
  return ledger_of_polyline_[static_cast<std::size_t>(disc_.mesh.segment_polyline[static_cast<std::size_t>(s)])];
}

Vec2 OpenBoundaries2D::vertex_normal(int v) const {
  const auto& mesh = disc_.mesh;
  const auto [s_in, s_out] = mesh.vertex_segments[static_cast<std::size_t>(v)];
  return (mesh.segment_normal[s_in] + mesh.segment_normal[s_out]).normalized();
}

double OpenBoundaries2D::normal_speed(int v) const {
  const auto& mesh = disc_.mesh;
  const auto& spec = mesh.polyline_opening[static_cast<std::size_t>(mesh.vertex_polyline[static_cast<std::size_t>(v)])];
  const double speed = spec.speed_at(time_);
  if (spec.profile == OpeningSpec::Profile::uniform) return speed;
  if (spec.profile == OpeningSpec::Profile::log_law) {  // eq. (38), scaled to pass U d; a time table scales it
    const LogLawInlet inlet(spec);
    const std::size_t i = static_cast<std::size_t>(mesh.vertex_polyline[static_cast<std::size_t>(v)]);
    return log_law_scale_[i] * (speed / inlet.mean_speed) * inlet.speed(height_above_bed(v));
  }
  const double s = mesh.vertex_arc[static_cast<std::size_t>(v)];
  // 6 s (1 - s) has mean 1 over [0, 1]; the factor makes the discrete flux through the opening's
  // segments (trapezoidal on the vertices) equal to speed times its length.
  return parabolic_scale_[static_cast<std::size_t>(mesh.vertex_polyline[static_cast<std::size_t>(v)])] * 6.0 * speed * s * (1.0 - s);
}

// U d / the discrete flux of the unscaled eq. (38) (log_law_inlet.hpp): the trapezoid of eq. (15)
// over the opening's segments as exchange_mass takes it, zero at wall vertices and at the vertices
// above d, so that the scaled vertex speeds pass exactly q = U d.
double OpenBoundaries2D::log_law_flux_scale(int polyline, const Vec2& gravity) const {
  const auto& mesh = disc_.mesh;
  const auto& spec = mesh.polyline_opening[static_cast<std::size_t>(polyline)];
  if (!(gravity.norm() > 0.0)) {
    throw InputError(disc_.source + ": opening '" + mesh.polyline_name[static_cast<std::size_t>(polyline)] +
                     "' has profile = \"log_law\", which needs gravity (its depth is measured along -g)");
  }
  const LogLawInlet inlet(spec);
  const Vec2 up = -gravity.normalized();
  const double bed = polyline_bed_level(mesh, polyline, up);
  double discrete = 0.0;
  for (std::size_t k = 0; k < mesh.n_segments(); ++k) {
    if (mesh.segment_polyline[k] != polyline) continue;
    for (const int v : mesh.segment_vertices[k]) {
      if (mesh.vertex_kind[static_cast<std::size_t>(v)] == BoundaryKind::wall) continue;
      discrete += 0.5 * mesh.segment_length[k] * inlet.speed(mesh.vertex[static_cast<std::size_t>(v)].dot(up) - bed);
    }
  }
  if (!(discrete > 0.0)) {
    throw InputError(disc_.source + ": opening '" + mesh.polyline_name[static_cast<std::size_t>(polyline)] +
                     "' has profile = \"log_law\" but no vertex of its own below depth = " + format_number(spec.depth) +
                     ": nothing would flow in");
  }
  return inlet.mean_speed * inlet.depth / discrete;
}

const OpeningSpec& OpenBoundaries2D::spec_of_vertex(int v) const {
  const auto& mesh = disc_.mesh;
  return mesh.polyline_opening[static_cast<std::size_t>(mesh.vertex_polyline[static_cast<std::size_t>(v)])];
}

SolitaryWave OpenBoundaries2D::solitary_wave(const OpeningSpec& spec) const {
  return {spec.amplitude, spec.depth, gravity_.norm()};
}

// Height of mesh vertex v above the lowest point of its opening, along -g.
double OpenBoundaries2D::height_above_bed(int v) const {
  const Vec2 up = -gravity_.normalized();
  return disc_.mesh.vertex[static_cast<std::size_t>(v)].dot(up) -
         bed_level_[static_cast<std::size_t>(disc_.mesh.vertex_polyline[static_cast<std::size_t>(v)])];
}

bool OpenBoundaries2D::above_the_wave(int v) const {
  const auto& spec = spec_of_vertex(v);
  if (disc_.mesh.vertex_kind[static_cast<std::size_t>(v)] != BoundaryKind::velocity) return false;
  // a log-law inlet takes in fluid up to its depth d, as a solitary-wave inlet up to d + eta(t)
  if (spec.profile == OpeningSpec::Profile::log_law) return !LogLawInlet(spec).inflows(height_above_bed(v));
  return spec.profile == OpeningSpec::Profile::solitary && height_above_bed(v) > solitary_wave(spec).total_depth(time_);
}

bool OpenBoundaries2D::is_dry(std::size_t a) const {
  const int v = disc_.particles.vertex_id[a];
  if (spec_of_vertex(v).profile == OpeningSpec::Profile::log_law) {
    // below d always wet (it passes q); above d by its measured wetness, as any opening: forced dry,
    // the vertices between d and a free surface above it took p = 0 inside the water, and at
    // dr = Hp / 20 the Creager weir blew up there (30 m/s beside the inlet at t = 1.4 s)
    return above_the_wave(v) && !dry_vertex_.empty() && dry_vertex_[static_cast<std::size_t>(v)];
  }
  if (spec_of_vertex(v).profile == OpeningSpec::Profile::solitary &&
      disc_.mesh.vertex_kind[static_cast<std::size_t>(v)] == BoundaryKind::velocity) {
    return above_the_wave(v);  // the wave says where the inlet is wet, not the fluid beside it
  }
  return !dry_vertex_.empty() && dry_vertex_[static_cast<std::size_t>(v)];
}

Vec2 OpenBoundaries2D::vertex_velocity(std::size_t a) const {
  const auto& p = disc_.particles;
  const int v = p.vertex_id[a];
  if (disc_.mesh.vertex_kind[static_cast<std::size_t>(v)] == BoundaryKind::velocity) {
    const auto& spec = spec_of_vertex(v);
    if (spec.profile == OpeningSpec::Profile::solitary) {  // eq. (33)
      const Vec2 u = solitary_wave(spec).velocity(height_above_bed(v), time_);
      return u.x() * vertex_normal(v) - u.y() * gravity_.normalized();
    }
    return normal_speed(v) * vertex_normal(v);  // eq. (19)
  }
  // eq. (26): the Shepard mean of the free particles
  Vec2 sum = Vec2::Zero();
  double weight = 0.0;
  for (const int b : disc_.particle_pairs.of(a)) {
    if (!is_free(p, static_cast<std::size_t>(b))) continue;
    const double w = p.volume[b] * disc_.kernel.w(disc_.periodicity.min_image(p.position[a] - p.position[b]).norm());
    sum += w * p.velocity[b];
    weight += w;
  }
  return weight > 0.0 ? Vec2(sum / weight) : Vec2::Zero();
}

double OpenBoundaries2D::vertex_pressure(std::size_t a) const {
  const auto& p = disc_.particles;
  const int v = p.vertex_id[a];
  const auto& mesh = disc_.mesh;
  if (mesh.vertex_kind[static_cast<std::size_t>(v)] == BoundaryKind::pressure) {
    return vertex_pressure_[static_cast<std::size_t>(v)];  // the opening's condition
  }
  // eq. (20) with the Shepard mean over the free particles
  double sum = 0.0, weight = 0.0;
  for (const int b : disc_.particle_pairs.of(a)) {
    if (!is_free(p, static_cast<std::size_t>(b))) continue;
    const double w = p.volume[b] * disc_.kernel.w(disc_.periodicity.min_image(p.position[a] - p.position[b]).norm());
    sum += w * p.pressure[b];
    weight += w;
  }
  return weight > 0.0 ? sum / weight : 0.0;
}

double OpenBoundaries2D::segment_pressure(int s) const {
  return segment_pressure_[static_cast<std::size_t>(s)];
}

double OpenBoundaries2D::segment_pressure_at(int s, const Vec2& r) const {
  const auto& mesh = disc_.mesh;
  const auto& spec = spec_of_segment(s);
  using Condition = OpeningSpec::PressureCondition;
  if (spec.condition == Condition::hydrostatic) return hydrostatic_pressure(r, spec.level);
  if (spec.condition == Condition::characteristic) {
    return hydrostatic_pressure(r, level_[static_cast<std::size_t>(mesh.segment_polyline[static_cast<std::size_t>(s)])]);
  }
  if (spec.condition == Condition::radiative) {
    // The state p_s is the segment's; with a level, its part relative to the still water's field,
    // which varies along the opening as the hydrostatic condition's does (the foot point, above).
    return segment_pressure_[static_cast<std::size_t>(s)] + still_pressure(s, r) -
           still_pressure(s, mesh.segment_midpoint(static_cast<std::size_t>(s)));
  }
  if (spec.condition != Condition::bernoulli) return segment_pressure_[static_cast<std::size_t>(s)];
  const auto [v0, v1] = mesh.segment_vertices[static_cast<std::size_t>(s)];
  const bool open0 = mesh.vertex_kind[static_cast<std::size_t>(v0)] != BoundaryKind::wall;
  const bool open1 = mesh.vertex_kind[static_cast<std::size_t>(v1)] != BoundaryKind::wall;
  if (!(open0 && open1)) return segment_pressure_[static_cast<std::size_t>(s)];  // its open vertex's value
  const Vec2 p0 = mesh.segment_start(static_cast<std::size_t>(s)), e = mesh.segment_end(static_cast<std::size_t>(s)) - p0;
  const double t = std::clamp((r - p0).dot(e) / e.squaredNorm(), 0.0, 1.0);
  return (1.0 - t) * vertex_pressure_[static_cast<std::size_t>(v0)] + t * vertex_pressure_[static_cast<std::size_t>(v1)];
}

const OpeningSpec& OpenBoundaries2D::spec_of_segment(int s) const {
  const auto& mesh = disc_.mesh;
  return mesh.polyline_opening[static_cast<std::size_t>(
      mesh.segment_polyline[static_cast<std::size_t>(s)])];
}

bool OpenBoundaries2D::is_radiative(int s) const {
  return disc_.mesh.segment_kind[static_cast<std::size_t>(s)] == BoundaryKind::pressure &&
         spec_of_segment(s).condition == OpeningSpec::PressureCondition::radiative;
}

double OpenBoundaries2D::still_pressure(int s, const Vec2& x) const {
  const auto& spec = spec_of_segment(s);
  return spec.radiative_about_level ? hydrostatic_pressure(x, spec.level) : 0.0;
}

double OpenBoundaries2D::hydrostatic_pressure(const Vec2& x, double level) const {
  // rho |g| (level - x . (-g/|g|)) = rho (|g| level + g . x); no division, so g = 0 gives p = 0.
  return std::max(0.0, rho_ * (gravity_.norm() * level + gravity_.dot(x)));
}

void OpenBoundaries2D::measure_characteristic_levels() {
  const auto& mesh = disc_.mesh;
  const auto& p = disc_.particles;
  const auto is_characteristic = [&](std::size_t i) {
    return mesh.polyline_kind[i] == BoundaryKind::pressure &&
           mesh.polyline_opening[i].condition == OpeningSpec::PressureCondition::characteristic;
  };
  bool any = false;
  for (std::size_t i = 0; i < mesh.polyline_name.size(); ++i) any = any || is_characteristic(i);
  if (!any) return;
  // The band dr <= distance <= L, L the kernel support, and each free particle as the cell of
  // width dr about it (along the normal): its weight is the cell's share inside the band. The band
  // starts at dr, not 0: a lattice whose particles sit at multiples of dr from the opening (the
  // opening's own row removed) leaves its first half cell empty, and volume / L over 0 <= distance
  // < L then read 3/4 of a still column's depth at h/dr = 2; from dr on, both a lattice on and off
  // the opening give the depth exactly, and the weight is continuous as particles move.
  const double band_from = dr_, band_to = disc_.kernel.support(), width = band_to - band_from;
  std::vector<double> volume(mesh.polyline_name.size(), 0.0), flux(mesh.polyline_name.size(), 0.0);
  for (std::size_t b = 0; b < p.size(); ++b) {
    if (!is_free(p, b)) continue;
    // Each particle counts once per opening: for the first of its segments whose extent it faces
    // (foot parameter in [0, 1]) within reach of the band.
    int counted = -1;
    for (std::size_t s = 0; s < mesh.n_segments(); ++s) {
      const int i = mesh.segment_polyline[s];
      if (i == counted || !is_characteristic(static_cast<std::size_t>(i))) continue;
      const Vec2 p0 = mesh.segment_start(s), e = mesh.segment_end(s) - p0;
      const Vec2 r = disc_.periodicity.min_image(p.position[b] - p0);
      const double t = r.dot(e) / e.squaredNorm();
      const double distance = r.dot(mesh.segment_normal[s]);  // along the inward normal
      if (t < 0.0 || t > 1.0) continue;
      const double share = (std::min(distance + 0.5 * dr_, band_to) - std::max(distance - 0.5 * dr_, band_from)) / dr_;
      if (!(share > 0.0)) continue;
      volume[static_cast<std::size_t>(i)] += share * p.volume[b];
      flux[static_cast<std::size_t>(i)] -= share * p.volume[b] * p.velocity[b].dot(mesh.segment_normal[s]);  // outward
      counted = i;
    }
  }
  const double g = gravity_.norm();
  for (std::size_t i = 0; i < mesh.polyline_name.size(); ++i) {
    if (!is_characteristic(i)) continue;
    measured_depth_[i] = volume[i] / width;
    measured_speed_[i] = volume[i] > 0.0 ? flux[i] / volume[i] : 0.0;
    level_[i] = bed_level_[i] + characteristic_outlet_depth(measured_depth_[i], measured_speed_[i], g,
                                                            mesh.polyline_opening[i].downstream_depth);
  }
}

void OpenBoundaries2D::evaluate_pressure_conditions() {
  using Condition = OpeningSpec::PressureCondition;
  const auto& mesh = disc_.mesh;
  measure_characteristic_levels();
  for (std::size_t v = 0; v < mesh.n_vertices(); ++v) {
    if (mesh.vertex_kind[v] != BoundaryKind::pressure) continue;
    const auto& spec = mesh.polyline_opening[static_cast<std::size_t>(mesh.vertex_polyline[v])];
    double& p_v = vertex_pressure_[v];
    switch (spec.condition) {
      case Condition::constant:
        p_v = spec.pressure;
        break;
      case Condition::hydrostatic:
        p_v = hydrostatic_pressure(mesh.vertex[v], spec.level);
        break;
      case Condition::characteristic:
        p_v = hydrostatic_pressure(mesh.vertex[v], level_[static_cast<std::size_t>(mesh.vertex_polyline[v])]);
        break;
      case Condition::bernoulli:
        p_v = -0.5 * rho_ *
              vertex_velocity(static_cast<std::size_t>(disc_.particle_of_vertex[v])).squaredNorm();
        break;
      case Condition::radiative: {
        // eq. (24), second line: both segments of an open vertex belong to its opening; with a
        // level, the mean of their parts relative to the still water's field, over that field at v
        const auto [s_in, s_out] = mesh.vertex_segments[v];
        const auto relative = [&](int s) {
          return segment_pressure_[static_cast<std::size_t>(s)] - still_pressure(s, mesh.segment_midpoint(static_cast<std::size_t>(s)));
        };
        p_v = still_pressure(s_in, mesh.vertex[v]) + 0.5 * (relative(s_in) + relative(s_out));
        break;
      }
    }
  }
  for (std::size_t s = 0; s < mesh.n_segments(); ++s) {
    if (mesh.segment_kind[s] != BoundaryKind::pressure) continue;
    const auto& spec = spec_of_segment(static_cast<int>(s));
    switch (spec.condition) {
      case Condition::constant:
        segment_pressure_[s] = spec.pressure;
        break;
      case Condition::hydrostatic:
        // the prescribed field where the segment term of eq. (28) acts (the mean of the vertices
        // except on the segment the level cuts, and at a wall vertex, whose p is the PPE's)
        segment_pressure_[s] = hydrostatic_pressure(mesh.segment_midpoint(s), spec.level);
        break;
      case Condition::characteristic:
        segment_pressure_[s] = hydrostatic_pressure(mesh.segment_midpoint(s), level_[static_cast<std::size_t>(mesh.segment_polyline[s])]);
        break;
      case Condition::bernoulli: {
        // The mean of its open vertices' p_v: a wall vertex at the end of the opening has no
        // Bernoulli value (u = 0 there), as it has no share of the flux in exchange_mass.
        double sum = 0.0;
        int n_open = 0;
        for (const int v : mesh.segment_vertices[s]) {
          if (mesh.vertex_kind[static_cast<std::size_t>(v)] == BoundaryKind::wall) continue;
          sum += vertex_pressure_[static_cast<std::size_t>(v)];
          ++n_open;
        }
        segment_pressure_[s] = n_open > 0 ? sum / n_open : 0.0;
        break;
      }
      case Condition::radiative:
        break;  // the state, advanced by advance_orlanski
    }
  }
}

// Eq. (24), first line, with the sign of the outgoing-wave condition (see the header):
//   p_s^{n+1} = p_s^n + (C dt / alpha_s) sum_{b in F} V_b (p_b^n - p_s^n) / dr_sb w_sb,
// alpha_s = sum_{b in F} V_b w_sb about the segment midpoint r_s, dr_sb = max((r_b - r_s) . n_s,
// dr) (the floor of eq. 21). A segment without fluid in its support keeps its p_s.
// With a still-water level (issue 11) the same update acts on p' = p - p_0, p_0 = rho |g| (level
// - z) the still water's field: eq. (23) is the same for p', since p_0 neither changes in time nor
// varies along the normal of an opening along g. The discrete sum is not: as printed it reads the
// vertical difference p_b - p_s of the hydrostatic field as a normal gradient, which cancels only
// where the support is full above and below r_s; next to the bed (fluid above r_s only) it pulls
// p_s below the still water's, next to the surface above, and from p_s^0 = 0 it starts far off:
// the flume drained through the opening before any wave arrived (README of the solitary wave).
// For p' still water gives p'_b = p'_s = 0: it stays.
void OpenBoundaries2D::advance_orlanski(double dt) {
  const auto& p = disc_.particles;
  const auto& mesh = disc_.mesh;
  std::vector<double> alpha(mesh.n_segments(), 0.0), sum(mesh.n_segments(), 0.0);
  for (std::size_t b = 0; b < p.size(); ++b) {
    if (!is_free(p, b)) continue;
    // segment_pairs holds the segments within the support of b, a superset of the midpoints
    for (const int s : disc_.segment_pairs.of(b)) {
      if (!is_radiative(s)) continue;
      const Vec2 r = disc_.periodicity.min_image(
          p.position[b] - mesh.segment_midpoint(static_cast<std::size_t>(s)));
      const double vw = p.volume[b] * disc_.kernel.w(r.norm());
      const double dr_sb = std::max(r.dot(mesh.segment_normal[static_cast<std::size_t>(s)]), dr_);
      const Vec2 r_s = mesh.segment_midpoint(static_cast<std::size_t>(s));
      const double p_b = p.pressure[b] - still_pressure(s, r_s + r);
      const double p_s = segment_pressure_[static_cast<std::size_t>(s)] - still_pressure(s, r_s);
      alpha[static_cast<std::size_t>(s)] += vw;
      sum[static_cast<std::size_t>(s)] += vw * (p_b - p_s) / dr_sb;
    }
  }
  for (std::size_t s = 0; s < mesh.n_segments(); ++s) {
    if (!is_radiative(static_cast<int>(s)) || !(alpha[s] > 0.0)) continue;
    const auto& spec = spec_of_segment(static_cast<int>(s));
    segment_pressure_[s] += spec.celerity * dt * sum[s] / alpha[s];
  }
}

void OpenBoundaries2D::update_pressure_conditions(double dt) {
  advance_orlanski(dt);
  evaluate_pressure_conditions();
}

void OpenBoundaries2D::restore_radiative_pressures(const std::vector<double>& p_s) {
  for (std::size_t s = 0; s < segment_pressure_.size(); ++s) {
    if (is_radiative(static_cast<int>(s))) segment_pressure_[s] = p_s.at(s);
  }
  evaluate_pressure_conditions();
}

void OpenBoundaries2D::impose_vertex_velocities() {
  auto& p = disc_.particles;
  std::vector<Vec2> u(p.size());
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (is_open_vertex(a)) u[a] = vertex_velocity(a);
  }
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (is_open_vertex(a)) p.velocity[a] = u[a];
  }
}

double OpenBoundaries2D::fluid_mass() const {
  const auto& p = disc_.particles;
  double volume = 0.0;
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (is_free(p, a) || is_open_vertex(a)) volume += p.volume[a];
  }
  return rho_ * volume;
}

void OpenBoundaries2D::exchange_mass(double dt) {
  auto& p = disc_.particles;
  const auto& mesh = disc_.mesh;
  const double v_ref = dr_ * dr_;  // m_ref / rho: a free particle's volume
  const std::size_t n = p.size();
  std::vector<double> gained(n, 0.0);
  std::vector<char> leaves(n, 0);
  // Free particles behind an opening segment (within its extent) leave; eq. (16) splits their mass
  // between its vertices linearly in the foot point, all of it to the open one next to a wall vertex.
  for (std::size_t a = 0; a < n; ++a) {
    if (!is_free(p, a)) continue;
    for (const int s : disc_.segment_pairs.of(a)) {
      const int opening = opening_of(s);
      if (opening < 0) continue;
      const Vec2 p0 = mesh.segment_start(s), e = mesh.segment_end(s) - p0;
      const Vec2 x = p0 + disc_.r_a_to_segment_start(a, s);
      double t = (x - p0).dot(e) / e.squaredNorm();
      // Within the segment, or up to half a segment past its end: a particle leaving by the corner
      // between an opening and a wall is still behind the opening's line and must go to it.
      if (t < -0.5 || t > 1.5 || (x - p0).dot(mesh.segment_normal[s]) >= 0.0) continue;
      t = std::clamp(t, 0.0, 1.0);
      const auto [v0, v1] = mesh.segment_vertices[s];
      double w0 = 1.0 - t, w1 = t;
      if (mesh.vertex_kind[v0] == BoundaryKind::wall) w0 = 0.0, w1 = 1.0;
      if (mesh.vertex_kind[v1] == BoundaryKind::wall) w1 = 0.0, w0 = 1.0;
      if (mesh.vertex_kind[v0] == BoundaryKind::wall && mesh.vertex_kind[v1] == BoundaryKind::wall) {
        throw InputError("the particle at " + format_point<2>(p.position[a]) + " left through opening '" +
                         ledger_[static_cast<std::size_t>(opening)].name + "' between two wall vertices: its mass has no vertex to go to");
      }
      gained[static_cast<std::size_t>(disc_.particle_of_vertex[v0])] += w0 * p.volume[a];
      gained[static_cast<std::size_t>(disc_.particle_of_vertex[v1])] += w1 * p.volume[a];
      leaves[a] = 1;
      ++ledger_[static_cast<std::size_t>(opening)].removed;
      break;
    }
  }
  // Eq. (15) with v_s = 0 (fixed openings), u_s the mean of its vertices' Eulerian velocities, then
  // eq. (18) and the release of particles at +m_ref / 2.
  struct Release {
    Vec2 x, u;
    double p;
    double t;  // the vertex's temperature (an inlet's imposed one) where temperature is on
    double k, epsilon;  // the vertex's k and epsilon where k-epsilon is on
  };
  std::vector<Release> released;
  for (std::size_t a = 0; a < n; ++a) {
    if (!is_open_vertex(a)) continue;
    const int v = p.vertex_id[a];
    // Eq. (15) with N_sv = 2: each vertex takes the flux through its half of each of its segments,
    // (S_s / 2) u_v . n_s with its own velocity u_v; the half of a vertex that takes no share (a
    // wall vertex, one above a solitary wave) goes to the segment's other vertex with that
    // vertex's velocity, so that the opening passes the whole trapezoidal flux of its segments.
    // With u_s = (u_v0 + u_v1) / 2 over the whole segment instead, the vertex next to a no-slip
    // wall took (3 u_1 + u_2) S / 4 + u_1 S / 2 = 1.25 u_1 S on a linear profile, a quarter more
    // than the particle row it feeds carries (u_1 S), and the slow near-wall rows over-filled the
    // open channel (+1.7 % of its mass at dr = 0.05, issue 13).
    double flux = 0.0;  // m_dot_v / rho: volume per unit time
    int opening = -1;
    for (const int s : mesh.vertex_segments[static_cast<std::size_t>(v)]) {
      if (opening_of(s) < 0) continue;
      opening = opening_of(s);
      const auto [v0, v1] = mesh.segment_vertices[static_cast<std::size_t>(s)];
      const auto velocity_of = [&](int w) { return p.velocity[static_cast<std::size_t>(disc_.particle_of_vertex[w])]; };
      // A vertex above a solitary wave takes no share either: the segment at the wave's surface
      // passes its flux to its wet vertex.
      const auto takes_share = [&](int w) {
        return mesh.vertex_kind[static_cast<std::size_t>(w)] != BoundaryKind::wall && !above_the_wave(w);
      };
      if (!takes_share(v)) continue;
      const int other = v0 == v ? v1 : v0;
      Vec2 u_half = velocity_of(v);  // the velocity of v's half and, if w takes none, of w's
      if (!takes_share(other)) u_half += velocity_of(other);
      flux += 0.5 * mesh.segment_length[static_cast<std::size_t>(s)] * u_half.dot(mesh.segment_normal[static_cast<std::size_t>(s)]);
    }
    auto& entry = ledger_[static_cast<std::size_t>(opening)];
    // At an outflow vertex eq. (15) takes the flux of the vertex velocity, the Shepard mean of
    // eq. (26), while the mass comes back with the particles that actually cross. The two differ
    // where the velocity varies across the kernel support (next to a no-slip wall the Shepard
    // mean is the faster fluid further in), and the difference accumulates: in the open channel
    // the vertex beside the outlet's corner reached -3.5 m_ref (a negative volume in every
    // operator around it) and the run blew up at t = 3.9 s. A wet outflow vertex's mass is
    // therefore kept in the inlet's band [-m_ref/2, +m_ref/2], the mirror of the release cycle:
    // it runs down to -m_ref/2 while the next particle approaches (whose cell then reaches past
    // the opening) and jumps by m_ref when it crosses, and what passes m_ref/2 leaves at once; the
    // outflow then follows the particles and the ledger counts what actually left. With the band
    // [0, +m_ref/2] (no debt of particles still to cross) the outlet's vertices held m_ref/4 on
    // average, the concentration there was too high, and the shifting held the outflow back (a
    // mean shift of -5 % of u within h of the open channel's outlet, issue 13). A dry vertex
    // takes nothing in and gives out at most what it holds (band [0, +m_ref/2]).
    const bool dry = is_dry(a);
    if (dry) flux = std::min(flux, 0.0);
    const double before = p.volume[a] + gained[a];
    double change = dt * flux;
    if (flux <= 0.0) {
      change = std::clamp(before + change, std::min(before, dry ? 0.0 : -0.5 * v_ref), 0.5 * v_ref) - before;
    }
    (change > 0.0 ? entry.mass_in : entry.mass_out) += rho_ * std::abs(change);
    p.volume[a] += change + gained[a];
    if (flux > 0.0 && p.volume[a] > 0.5 * v_ref) {
      released.push_back({p.position[a], p.velocity[a], p.pressure[a], p.has_temperature ? p.temperature[a] : 0.0,
                          p.has_turbulence ? p.k[a] : 0.0, p.has_turbulence ? p.epsilon[a] : 0.0});
      p.volume[a] -= v_ref;
      ++entry.created;
    }
  }
  // Apply: drop the leavers, append the released particles.
  std::vector<int> kept;
  kept.reserve(n);
  for (std::size_t a = 0; a < n; ++a) {
    if (!leaves[a]) kept.push_back(static_cast<int>(a));
  }
  if (kept.size() != n) p.keep(kept);
  for (const auto& r : released) {
    p.push_back(r.x, v_ref, ParticleKind::free, -1);
    p.velocity.back() = r.u;
    p.pressure.back() = r.p;
    if (p.has_temperature) p.temperature.back() = r.t;
    if (p.has_turbulence) p.k.back() = r.k, p.epsilon.back() = r.epsilon;
  }
  if (kept.size() != n || !released.empty()) disc_.index_vertices();
}

}  // namespace sluice
