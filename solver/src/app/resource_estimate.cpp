// The resource estimate; see resource_estimate.hpp. Every count is a double so that a scene of
// 1e300 particles is a number to refuse, not an overflow.
#include "resource_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <vector>

#include "boundary_mesh_2d.hpp"
#include "format.hpp"
#include "input_error.hpp"

namespace sluice {
namespace {

constexpr double kIndexLimit = 2147483647.0;  // 2^31 - 1: particle, vertex and cell indices are int

// Bytes per particle beyond its neighbour pairs (fields, step work arrays) and per neighbour pair
// (pair lists, PPE matrix entries and preconditioner); measured peak resident memory of the
// dam break at 1.6e5 particles is below this.
constexpr double kBytesPerParticle = 1024.0;
constexpr double kBytesPerPair = 64.0;
constexpr double kBytesPerCell = 16.0;

double polygon_area(const std::vector<Vec2>& poly) {
  double twice = 0.0;
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Vec2& a = poly[k];
    const Vec2& b = poly[(k + 1) % poly.size()];
    twice += a.x() * b.y() - b.x() * a.y();
  }
  return 0.5 * std::abs(twice);
}

struct Box {
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity());
  Vec2 hi = Vec2::Constant(-std::numeric_limits<double>::infinity());
  void add(const Vec2& p) { lo = lo.cwiseMin(p), hi = hi.cwiseMax(p); }
  double area() const { return (hi - lo).prod(); }
};

std::string mib(double bytes) {
  return format_number(std::round(bytes / (1024.0 * 1024.0))) + " MiB";
}

std::string count(double n) {
  std::ostringstream out;
  if (n < 1e7) {
    out.precision(0);
    out << std::fixed << n;
  } else {
    out.precision(3);
    out << n;
  }
  return out.str();
}

}  // namespace

ResourceEstimate estimate_resources(const Scene& scene) {
  ResourceEstimate e;
  const double dr = scene.numerics.dr, h = scene.numerics.h();
  Box all;
  for (const auto& line : scene.boundaries) {
    double length = 0.0;
    const std::size_t n = line.points.size();
    for (std::size_t k = 0; k + 1 < n + (line.closed ? 1 : 0); ++k) {
      const double l = (line.points[(k + 1) % n] - line.points[k]).norm();
      length += l;
      // Its m segments of length l / m each see 4 h m / l segments of the same wall: many more
      // than 4 h / dr where the points lie much closer than dr.
      const double m = line.refine ? std::max(1.0, std::round(l / dr)) : 1.0;
      e.n_boundary_pairs += m * m * 4.0 * h / l;
    }
    e.n_vertices += line.refine ? std::max(std::ceil(length / dr) + 1.0, static_cast<double>(n))
                                : static_cast<double>(n);
    for (const auto& p : line.points) all.add(p);
  }
  for (const auto& region : scene.fluids) {
    Box box;
    for (const auto& p : region.polygon) box.add(p), all.add(p);
    e.n_free += polygon_area(region.polygon) / (dr * dr);
    e.n_lattice_points += box.area() / (dr * dr);
  }
  e.n_edge_pairs = crossing_check_work(scene.boundaries, dr).pairs;
  Vec2 extent = all.hi - all.lo;
  if (scene.periodicity.periodic[0]) extent.x() = scene.periodicity.length.x();
  const double cell = 2.0 * h;
  e.n_cells = (std::floor(extent.x() / cell) + 1.0) * (std::floor(extent.y() / cell) + 1.0);
  const double pairs = std::numbers::pi * 4.0 * scene.numerics.h_over_dr * scene.numerics.h_over_dr;
  e.memory_bytes =
      e.n_particles() * (kBytesPerParticle + pairs * kBytesPerPair) + e.n_cells * kBytesPerCell;
  if (!scene.flow) {
    e.n_steps = 0.0;
    return e;
  }
  const auto& flow = *scene.flow;
  const double end = flow.time.end_time;
  e.n_snapshots = std::floor(end / flow.output.interval) + 1.0;
  double values_per_particle = 2.0;  // position
  for (const auto& f : flow.output.fields) values_per_particle += f == "velocity" ? 2.0 : 1.0;
  e.snapshot_bytes = e.n_snapshots * e.n_particles() * 8.0 * values_per_particle;
  double probe_points = 0.0;
  for (const auto& probe : flow.probes) {
    // an elevation gauge passes over the particles once per gauge (then searches its column)
    probe_points += probe.kind == ProbeSpec::Kind::point ? 1.0
                    : probe.kind == ProbeSpec::Kind::elevation
                        ? static_cast<double>(probe.x.size())
                        : static_cast<double>(probe.n_points);
  }
  // The first dt, as ProjectionStep2D::allowed_dt takes it, from the initial velocity and the
  // openings' inflow speeds; a step never crosses an output time.
  double speed = flow.initial.velocity.norm();
  for (const auto& line : scene.boundaries) {
    if (line.kind != BoundaryKind::velocity) continue;
    speed = std::max(speed, std::abs(line.opening.speed));
    for (const auto& entry : line.opening.speed_table) speed = std::max(speed, std::abs(entry.y()));
  }
  // the viscous limit only with the explicit viscous step
  const double viscous_dt = flow.time.viscous_step == ViscousStep::explicit_step
                                ? flow.time.viscous * h * h / flow.fluid.nu
                                : std::numeric_limits<double>::infinity();
  double dt = std::min({viscous_dt, flow.time.dt_max, flow.output.interval, end});
  if (speed > 0.0) dt = std::min(dt, flow.time.cfl * h / speed);
  const double g = flow.fluid.gravity.norm();
  if (g > 0.0) dt = std::min(dt, flow.time.force * std::sqrt(h / g));
  e.first_dt = dt;
  e.n_steps = end / dt;
  const double n_evaluations = flow.output.probe_every_step ? e.n_steps : e.n_snapshots;
  e.probe_evaluations = probe_points * e.n_particles() * n_evaluations;
  return e;
}

std::string describe(const ResourceEstimate& e) {
  std::string s = "estimate: " + count(e.n_particles()) + " particles (" + count(e.n_free) +
                  " free, " + count(e.n_vertices) + " vertex), " + count(e.n_lattice_points) +
                  " lattice points, " + count(e.n_cells) + " cells, " + mib(e.memory_bytes);
  if (e.n_steps > 0.0) {
    s += ", " + count(e.n_snapshots) + " snapshots (" + mib(e.snapshot_bytes) + "), first dt " +
         format_number(e.first_dt) + " s, " + count(e.n_steps) + " steps at that dt";
  }
  return s;
}

void check_resources(const Scene& scene, bool force, std::ostream& log,
                     const ResourceBudget& budget) {
  const ResourceEstimate e = estimate_resources(scene);
  log << "sluice: " << describe(e) << "\n";
  std::string hard, over;
  const auto item = [](std::string& list, const std::string& what, const std::string& value,
                       const std::string& limit) {
    list += (list.empty() ? "" : "; ") + what + " " + value + " > " + limit;
  };
  const auto limit = [&](const std::string& what, double value, double allowed,
                         bool bytes = false) {
    const std::string v = bytes ? mib(value) : count(value),
                      a = bytes ? mib(allowed) : count(allowed);
    if (!(value <= allowed)) item(over, what, v, a);
  };
  for (const auto& [what, value] : {std::pair<std::string, double>{"particles", e.n_particles()},
                                    {"lattice points", e.n_lattice_points},
                                    {"cells", e.n_cells}}) {
    if (!(value <= kIndexLimit)) item(hard, what, count(value), count(kIndexLimit));
  }
  if (!std::isfinite(e.memory_bytes) || !std::isfinite(e.n_steps) ||
      !std::isfinite(e.snapshot_bytes)) {
    item(hard, "a count", "that is not finite", "any number");
  }
  if (!hard.empty()) {
    throw InputError(scene.source + ": the scene is beyond what sluice can index (" + hard +
                     "), forced or not: " + describe(e));
  }
  limit("particles", e.n_particles(), budget.particles);
  limit("lattice points", e.n_lattice_points, budget.lattice_points);
  limit("cells", e.n_cells, budget.cells);
  limit("boundary edge pairs", e.n_edge_pairs, budget.edge_pairs);
  limit("boundary neighbour pairs", e.n_boundary_pairs, budget.boundary_pairs);
  limit("memory", e.memory_bytes, budget.memory_bytes, true);
  if (scene.flow) {
    limit("snapshots", e.n_snapshots, budget.snapshots);
    limit("snapshot volume", e.snapshot_bytes, budget.snapshot_bytes, true);
    limit("probe kernel evaluations", e.probe_evaluations, budget.probe_evaluations);
    limit("steps", e.n_steps, budget.steps);
  }
  if (over.empty()) return;
  if (force) {
    log << "sluice: over the budget (" << over << "), run anyway (--force)\n";
    return;
  }
  throw InputError(scene.source + ": the resource estimate is over the budget: " + over +
                   " (numerics.dr = " + format_number(scene.numerics.dr) +
                   "); --force runs it anyway");
}

}  // namespace sluice
