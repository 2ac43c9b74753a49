// The 2-D flow run; see flow_run_2d.hpp.
#include "flow_run_2d.hpp"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>

#include "checkpoint.hpp"
#include "field_set.hpp"
#include "format.hpp"
#include "input_error.hpp"
#include "interrupt.hpp"
#include "landing_step.hpp"
#include "lattice_fill_2d.hpp"
#include "probes_2d.hpp"
#include "projection_step_2d.hpp"
#include "restart_check_2d.hpp"
#include "run_failure.hpp"
#include "run_summary.hpp"
#include "snapshot_writer.hpp"
#include "usaw_discretisation_2d.hpp"

namespace sluice {
namespace {

// What a snapshot's "kind" field says of a particle; numbered so that fluid stays 0, as in
// ParticleKind, and a wall vertex 1. Checkpoints keep ParticleKind itself.
enum class OutputKind : std::int32_t {
  fluid = 0,
  wall_vertex = 1,
  velocity_opening_vertex = 2,  // an inlet, eqs (19)-(22)
  pressure_opening_vertex = 3,  // an outlet, eqs (25)-(26)
};

std::int32_t output_kind(const Particles<2>& p, std::size_t a, const BoundaryMesh2D& mesh) {
  if (p.kind[a] == ParticleKind::free) return static_cast<std::int32_t>(OutputKind::fluid);
  const auto polyline = mesh.vertex_polyline[static_cast<std::size_t>(p.vertex_id[a])];
  switch (mesh.polyline_kind[static_cast<std::size_t>(polyline)]) {
    case BoundaryKind::velocity:
      return static_cast<std::int32_t>(OutputKind::velocity_opening_vertex);
    case BoundaryKind::pressure:
      return static_cast<std::int32_t>(OutputKind::pressure_opening_vertex);
    case BoundaryKind::wall:
      break;
  }
  return static_cast<std::int32_t>(OutputKind::wall_vertex);
}

SnapshotWriter::Boundary boundary_for_snapshots(const BoundaryMesh2D& mesh) {
  SnapshotWriter::Boundary b;
  b.dimension = 2;
  for (const auto& v : mesh.vertex) b.vertex.push_back(v.x()), b.vertex.push_back(v.y());
  for (std::size_t s = 0; s < mesh.n_segments(); ++s) {
    b.segment_vertices.push_back(mesh.segment_vertices[s][0]);
    b.segment_vertices.push_back(mesh.segment_vertices[s][1]);
    const auto kind = mesh.segment_kind[s];
    b.kind.push_back(static_cast<std::int32_t>(
        kind == BoundaryKind::velocity   ? OutputKind::velocity_opening_vertex
        : kind == BoundaryKind::pressure ? OutputKind::pressure_opening_vertex
                                         : OutputKind::wall_vertex));
    b.polyline.push_back(mesh.segment_polyline[s]);
  }
  return b;
}

std::vector<double> pack(const std::vector<Vec2>& v) {
  std::vector<double> out(2 * v.size());
  for (std::size_t a = 0; a < v.size(); ++a) out[2 * a] = v[a].x(), out[2 * a + 1] = v[a].y();
  return out;
}

// The fields of a snapshot: position and id always, the others as output.fields lists them, each
// with its SI unit ("1" for a number without one).
FieldSet snapshot_fields(const Particles<2>& p, const std::vector<std::string>& names,
                         const BoundaryMesh2D& mesh) {
  FieldSet f;
  f.n_points = p.size();
  f.dimension = 2;
  f.add_vector_field("position", pack(p.position));
  f.units["position"] = "m";
  f.add_integer_field("id", p.id);
  f.units["id"] = "1";
  for (const auto& name : names) {
    if (name == "velocity") f.add_vector_field(name, pack(p.velocity)), f.units[name] = "m/s";
    if (name == "pressure") f.add_scalar_field(name, p.pressure), f.units[name] = "Pa";
    if (name == "gamma") f.add_scalar_field(name, p.gamma), f.units[name] = "1";
    if (name == "volume") f.add_scalar_field(name, p.volume), f.units[name] = "m^2";
    if (name == "free_surface") {
      f.add_integer_field(name,
                          std::vector<std::int32_t>(p.free_surface.begin(), p.free_surface.end()));
      f.units[name] = "1";
    }
    if (name == "kind") {
      std::vector<std::int32_t> kind(p.size());
      for (std::size_t a = 0; a < p.size(); ++a) kind[a] = output_kind(p, a, mesh);
      f.add_integer_field(name, kind);
      f.units[name] = "1";
    }
  }
  if (p.has_temperature) {
    // always where the scene has temperature (vertex particles: their imposed or no-exchange value)
    f.add_scalar_field("temperature", p.temperature);
    f.units["temperature"] = "K";
  }
  if (p.has_turbulence) {
    // always where the scene has k-epsilon (vertex particles: their no-exchange means)
    f.add_scalar_field("k", p.k);
    f.units["k"] = "m^2/s^2";
    f.add_scalar_field("epsilon", p.epsilon);
    f.units["epsilon"] = "m^2/s^3";
  }
  return f;
}

// One row of diagnostics.csv: its columns are declared here once, for the header and the values.
struct DiagnosticsState {
  std::int64_t step = 0;
  double time = 0.0, volume = 0.0;
  std::size_t n_particles = 0;
  double max_speed = 0.0, step_seconds = 0.0;
  // free particles beyond the scene's physical bounds (physical_bounds), -1 where none is declared
  std::int64_t n_faster_than_bound = -1, n_above_bound = -1;
};

// The particle columns of a diagnostics row, from one pass over the particles: the volume of all,
// the largest speed of the free ones, and the stray ones (faster than bounds.speed or above
// bounds.elevation).
void measure_particles(const Particles<2>& p, const PhysicalBounds& bounds, const Vec2& gravity, DiagnosticsState& s) {
  s.n_particles = p.size();
  if (bounds.speed) s.n_faster_than_bound = 0;
  if (bounds.elevation) s.n_above_bound = 0;
  const Vec2 up = gravity.norm() > 0.0 ? Vec2(-gravity / gravity.norm()) : Vec2(Vec2::Zero());
  for (std::size_t a = 0; a < p.size(); ++a) {
    s.volume += p.volume[a];
    if (p.kind[a] != ParticleKind::free) continue;
    const double speed = p.velocity[a].norm();
    s.max_speed = std::max(s.max_speed, speed);
    if (bounds.speed && speed > *bounds.speed) ++s.n_faster_than_bound;
    if (bounds.elevation && up.dot(p.position[a]) > *bounds.elevation) ++s.n_above_bound;
  }
}

struct CsvColumn {
  const char* name;
  double value;
  int significant_digits;  // 17 for values read back exactly, 0 for integers
  const char* unit;        // SI; "1" for counts and ratios; energies are per unit depth in 2-D
};

std::vector<CsvColumn> diagnostics_row(const DiagnosticsState& s, const StepReport& r, bool temperature,
                                       bool turbulence = false) {
  const auto& e = r.energy;
  std::vector<CsvColumn> row = {{"step", static_cast<double>(s.step), 0, "1"},
          {"time", s.time, 17, "s"},
          {"dt", r.dt, 17, "s"},
          {"kinetic_energy", e.kinetic, 17, "J/m"},
          {"volume", s.volume, 17, "m^2"},
          {"n_particles", static_cast<double>(s.n_particles), 0, "1"},
          {"n_free_surface", static_cast<double>(r.n_free_surface), 0, "1"},
          {"max_speed", s.max_speed, 17, "m/s"},
          {"ppe_iterations", static_cast<double>(r.ppe.iterations), 0, "1"},
          {"ppe_residual", r.ppe.relative_residual, 6, "1"},
          {"seconds_neighbours", r.seconds.neighbours, 6, "s"},
          {"seconds_operators", r.seconds.operators, 6, "s"},
          {"seconds_ppe_assembly", r.seconds.ppe_assembly, 6, "s"},
          {"seconds_ppe_solve", r.seconds.ppe_solve, 6, "s"},
          {"seconds_ppe_setup", r.ppe.setup_seconds, 6, "s"},  // the part of the solve (AMG only)
          {"seconds_step", s.step_seconds, 6, "s"},
          {"n_held_off_walls", static_cast<double>(r.n_held_off_walls), 0, "1"},
          {"ppe_solves", r.ppe_resolved ? 2.0 : 1.0, 0, "1"},
          {"n_faster_than_bound", static_cast<double>(s.n_faster_than_bound), 0, "1"},
          {"n_above_bound", static_cast<double>(s.n_above_bound), 0, "1"},
          // the energy budget of the step (energy_budget.hpp), J per unit depth in 2-D
          {"potential_energy", e.potential, 17, "J/m"},
          {"work_viscous", e.work_viscous, 17, "J/m"},
          {"work_body_force", e.work_body_force, 17, "J/m"},
          {"work_pressure", e.work_pressure, 17, "J/m"},
          {"energy_safeguard", e.safeguard, 17, "J/m"},
          {"energy_filter", e.filter, 17, "J/m"},
          {"potential_advection", e.potential_advection, 17, "J/m"},
          {"potential_shifting", e.potential_shifting, 17, "J/m"},
          {"energy_openings", e.openings, 17, "J/m"}};
  if (temperature) {
    // the heat balance of the step (temperature_2d.hpp): heat_content after it and the rates that
    // changed it, heat_content^n+1 - heat_content^n = dt (heat_rate_walls + heat_rate_source) at
    // the step's positions; per unit depth and over rho c_p (times rho c_p: J/m and W/m)
    const auto& h = r.heat;
    row.push_back({"heat_content", h.content, 17, "K m^2"});
    row.push_back({"heat_rate_walls", h.wall_rate, 17, "K m^2/s"});
    row.push_back({"heat_rate_source", h.source_rate, 17, "K m^2/s"});
    row.push_back({"temperature_min", h.t_min, 17, "K"});
    row.push_back({"temperature_max", h.t_max, 17, "K"});
  }
  if (turbulence) {
    // k-epsilon (k_epsilon_2d.hpp): the mean shear velocity of the wall function's stress,
    // sqrt(|sum_a V_a gamma_a (wall term)_a| / sum |s|), and the largest nu_T and k after the step
    const auto& t = r.turbulence;
    row.push_back({"wall_u_star", t.u_star(), 17, "m/s"});
    row.push_back({"wall_force", t.wall_force, 17, "m^3/s^2"});
    row.push_back({"nu_t_max", t.nu_t_max, 17, "m^2/s"});
    row.push_back({"k_max", t.k_max, 17, "m^2/s^2"});
  }
  return row;
}

std::string csv_header(const std::vector<CsvColumn>& row) {
  std::string line;
  for (const auto& c : row) {
    if (!line.empty()) line += ',';
    line += c.name;
  }
  return line;
}

// diagnostics_units.json: {"column": "unit", ...} in the header's order, beside diagnostics.csv
// (whose header stays plain names for numpy's genfromtxt(names=True)).
std::string csv_units_json(const std::vector<CsvColumn>& row) {
  std::string text = "{";
  for (const auto& c : row) {
    text +=
        std::string(text.size() > 1 ? ",\n " : "\n ") + "\"" + c.name + "\": \"" + c.unit + "\"";
  }
  return text + "\n}\n";
}

std::string csv_values(const std::vector<CsvColumn>& row) {
  std::string line;
  char buffer[40];
  for (const auto& c : row) {
    if (c.significant_digits == 0) {
      std::snprintf(buffer, sizeof buffer, "%lld", static_cast<long long>(c.value));
    } else {
      std::snprintf(buffer, sizeof buffer, "%.*g", c.significant_digits, c.value);
    }
    if (!line.empty()) line += ',';
    line += buffer;
  }
  return line;
}

std::string wall_seconds_text(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g s", seconds);
  return text;
}

struct Clock {
  double time = 0.0;
  std::int64_t step = 0;
  double next_output = 0.0;
  double next_checkpoint = 0.0;
};

FieldSet checkpoint_state(const Particles<2>& p, const Clock& clock) {
  FieldSet f;
  f.n_points = p.size();
  f.dimension = 2;
  f.add_vector_field("position", pack(p.position));
  f.add_vector_field("velocity", pack(p.velocity));
  f.add_scalar_field("pressure", p.pressure);
  f.add_scalar_field("volume", p.volume);
  f.add_integer_field("free_surface",
                      std::vector<std::int32_t>(p.free_surface.begin(), p.free_surface.end()));
  std::vector<std::int32_t> kind(p.size());
  for (std::size_t a = 0; a < p.size(); ++a) kind[a] = static_cast<std::int32_t>(p.kind[a]);
  f.add_integer_field("kind", kind);
  f.add_integer_field("vertex_id",
                      std::vector<std::int32_t>(p.vertex_id.begin(), p.vertex_id.end()));
  f.add_integer_field("id", p.id);
  if (p.has_temperature) f.add_scalar_field("temperature", p.temperature);
  if (p.has_turbulence) f.add_scalar_field("k", p.k), f.add_scalar_field("epsilon", p.epsilon);
  f.counters["next_id"] = p.next_id;
  f.scalars["time"] = clock.time;
  f.scalars["next_output"] = clock.next_output;
  f.scalars["next_checkpoint"] = clock.next_checkpoint;
  f.counters["step"] = clock.step;
  return f;
}

void restore_state(Particles<2>& p, Clock& clock, const FieldSet& f, const std::string& file) {
  const std::size_t n = f.n_points;
  auto need = [&](const std::string& name, bool integer) {
    if (integer ? !f.integer.count(name) : !f.real.count(name)) {
      throw InputError(file + ": checkpoint has no field '" + name + "'");
    }
  };
  for (const char* name : {"position", "velocity", "pressure", "volume"}) need(name, false);
  for (const char* name : {"kind", "vertex_id", "free_surface", "id"}) need(name, true);
  p = Particles<2>{};
  p.has_temperature = f.real.count("temperature") != 0;  // restart_check_2d matched it to the scene
  p.has_turbulence = f.real.count("k") != 0;              // and k, epsilon
  for (std::size_t a = 0; a < n; ++a) {
    const auto kind = static_cast<ParticleKind>(f.integer.at("kind")[a]);
    p.push_back(Vec2(f.real.at("position")[2 * a], f.real.at("position")[2 * a + 1]), f.real.at("volume")[a],
                kind, f.integer.at("vertex_id")[a]);
    p.velocity[a] = Vec2(f.real.at("velocity")[2 * a], f.real.at("velocity")[2 * a + 1]);
    p.pressure[a] = f.real.at("pressure")[a];
    p.free_surface[a] = static_cast<std::uint8_t>(f.integer.at("free_surface")[a]);
    p.id[a] = f.integer.at("id")[a];
    if (p.has_temperature) p.temperature[a] = f.real.at("temperature")[a];
    if (p.has_turbulence) p.k[a] = f.real.at("k")[a], p.epsilon[a] = f.real.at("epsilon")[a];
  }
  p.next_id = f.counters.at("next_id");
  clock.time = f.scalars.at("time");
  clock.next_output = f.scalars.at("next_output");
  clock.next_checkpoint = f.scalars.at("next_checkpoint");
  clock.step = f.counters.at("step");
}

// On restart a time series keeps its header and the rows whose first column (the step of
// diagnostics.csv and mass_ledger.csv, the time of a probe) is at most the checkpoint's: steps are
// integers and times are printed with 17 digits, both exact as doubles. A last row without its
// newline (torn by a kill) and a row whose first column is not a number are dropped; the rows up
// to the checkpoint were synced before it was written. The file is replaced by a rename.
void truncate_after(const std::filesystem::path& path, double last) {
  if (!std::filesystem::exists(path)) return;
  std::ifstream in(path, std::ios::binary);
  std::ostringstream kept;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (in.eof()) break;  // no newline after it: torn
    if (header) {
      kept << line << "\n";
      header = false;
      continue;
    }
    const std::string first = line.substr(0, line.find(','));
    char* parsed_to = nullptr;
    const double value = std::strtod(first.c_str(), &parsed_to);
    if (!first.empty() && *parsed_to == '\0' && value <= last) kept << line << "\n";
  }
  in.close();
  const auto tmp = std::filesystem::path(path.string() + ".tmp");
  std::ofstream outfile(tmp, std::ios::binary | std::ios::trunc);
  outfile << kept.str();
  outfile.close();
  if (!outfile) throw std::runtime_error("cannot write " + tmp.string());
  std::filesystem::rename(tmp, path);
}

}  // namespace

int run_flow_2d(const Scene& scene, const FlowRunOptions& options) {
  RunCost cost;
  const InterruptGuard interrupt;  // from here on SIGINT / SIGTERM stop the run cleanly
  const auto& flow = *scene.flow;
  const auto& out = options.out_dir;
  std::filesystem::create_directories(out);
  std::ofstream(out / "resolved_scene.toml") << scene.resolved_toml;

  const double dr = scene.numerics.dr, h = scene.numerics.h();
  auto mesh = build_boundary_mesh_2d(scene.boundaries, dr, scene.source, scene.periodicity);
  check_probes_in_fluid_domain_2d(flow.probes, mesh, dr, scene.source, scene.periodicity);
  std::vector<std::string> fill_warnings;  // fluid regions trimmed by the walls
  const auto fluid = fill_fluid_2d(scene.fluids, mesh, dr, scene.lattice, scene.source, scene.periodicity,
                                   &fill_warnings);
  std::string warnings;
  for (const auto& w : fill_warnings) {
    std::cerr << "sluice: warning: " << w << "\n";
    warnings += (warnings.empty() ? "" : "; ") + w;
  }
  auto disc = make_usaw_discretisation_2d(std::move(mesh), fluid, dr, h, scene.source, scene.periodicity);
  auto& p = disc.particles;

  Clock clock;
  const auto checkpoint_path = out / "checkpoint.h5";
  std::optional<FieldSet> restored;
  if (options.restart) {
    if (!std::filesystem::exists(checkpoint_path)) {
      throw InputError(checkpoint_path.string() + ": no checkpoint to restart from");
    }
    try {
      restored = read_checkpoint(checkpoint_path);
    } catch (const std::runtime_error& e) {
      throw InputError(e.what());  // a damaged checkpoint is bad input to a restart: exit 2
    }
    check_restart_state_2d(*restored, scene, disc.mesh, checkpoint_path.string());
    restore_state(p, clock, *restored, checkpoint_path.string());
    disc.index_vertices();
    disc.refresh();
    truncate_after(out / "diagnostics.csv", static_cast<double>(clock.step));
    truncate_after(out / "mass_ledger.csv", static_cast<double>(clock.step));
    for (const auto& probe : flow.probes) truncate_after(out / "probes" / (probe.name + ".csv"), clock.time);
  } else {
    const double g = flow.fluid.gravity.norm();
    for (std::size_t a = 0; a < p.size(); ++a) {
      if (p.kind[a] == ParticleKind::free) p.velocity[a] = flow.initial.velocity;
      if (flow.initial.hydrostatic_level) {
        p.pressure[a] = std::max(0.0, flow.fluid.rho * g * (*flow.initial.hydrostatic_level - p.position[a].y()));
      }
    }
    clock.next_checkpoint = flow.output.checkpoint_interval > 0.0 ? flow.output.checkpoint_interval
                                                                  : flow.time.end_time;
  }

  std::vector<ThermalBoundarySpec> thermal;
  for (const auto& line : scene.boundaries) thermal.push_back(line.thermal);
  ProjectionStep2D stepper(disc, flow, dr, thermal);
  if (!options.restart) stepper.empty_dry_open_vertices();
  if (!options.restart && stepper.temperature()) stepper.temperature()->initialise();
  if (!options.restart && stepper.turbulence()) stepper.turbulence()->initialise();
  if (restored) {
    // a checkpoint from before the lagged-gradient rule has no previous dt: then take none (0)
    const auto found = restored->scalars.find("previous_dt");
    if (found != restored->scalars.end()) {
      if (!(std::isfinite(found->second) && found->second >= 0.0)) {
        throw InputError(checkpoint_path.string() + ": previous_dt = " + format_number(found->second) +
                         " must be a finite non-negative step");
      }
      stepper.set_previous_dt(found->second);
    }
  }
  SnapshotWriter snapshots(out);
  snapshots.write_boundary(boundary_for_snapshots(disc.mesh));
  if (options.dry_run) {
    // the initial state and the boundary, to look at before the run; nothing is computed
    snapshots.write(snapshot_fields(p, flow.output.fields, disc.mesh), clock.time, clock.step);
    std::size_t n_free = 0;
    for (auto k : p.kind) n_free += k == ParticleKind::free;
    write_run_summary(out / "summary.json", "dry_run", scene.source, cost,
                      {{"dr", dr},
                       {"h", h},
                       {"n_particles", static_cast<double>(p.size())},
                       {"n_free", static_cast<double>(n_free)},
                       {"n_boundary_segments", static_cast<double>(disc.mesh.n_segments())}},
                      {{"command", "run --dry-run"}});
    return 0;
  }
  ProbeWriter probes(flow.probes, out, options.restart, dr);
  std::FILE* diag = std::fopen((out / "diagnostics.csv").c_str(), options.restart ? "a" : "w");
  if (!diag) throw std::runtime_error("cannot write " + (out / "diagnostics.csv").string());
  if (!options.restart) {
    std::fprintf(diag, "%s\n", csv_header(diagnostics_row({}, StepReport{}, flow.temperature.has_value(), flow.turbulence.has_value())).c_str());
    std::ofstream(out / "diagnostics_units.json")
        << csv_units_json(diagnostics_row({}, StepReport{}, flow.temperature.has_value(), flow.turbulence.has_value()));
    snapshots.write(snapshot_fields(p, flow.output.fields, disc.mesh), clock.time, clock.step);
    probes.write(disc, clock.time);
    clock.next_output = flow.output.interval;
  }

  // The mass ledger of the openings (eqs 15-18): initial mass, cumulative mass in and out, and its
  // closure, fluid mass now - (initial + in - out), which the vertex-mass scheme keeps at round-off.
  auto& openings = stepper.open_boundaries();
  auto& ledger = openings.ledger();
  double initial_mass = openings.fluid_mass();
  if (restored && openings.any()) {
    initial_mass = restored->scalars.at("ledger_initial_mass");
    for (std::size_t i = 0; i < ledger.size(); ++i) {
      const std::string key = "ledger_" + std::to_string(i);
      ledger[i].mass_in = restored->scalars.at(key + "_in");
      ledger[i].mass_out = restored->scalars.at(key + "_out");
      ledger[i].created = restored->counters.at(key + "_created");
      ledger[i].removed = restored->counters.at(key + "_removed");
    }
  }
  // The Orlanski state p_s^n of radiative segments (eq. 24): a resumed run continues from it.
  const auto radiative_key = [](std::size_t s) { return "radiative_pressure_" + std::to_string(s); };
  if (restored && openings.any()) {
    std::vector<double> p_s = openings.radiative_pressures();
    for (std::size_t s = 0; s < p_s.size(); ++s) {
      if (!openings.is_radiative(static_cast<int>(s))) continue;
      const auto found = restored->scalars.find(radiative_key(s));
      if (found == restored->scalars.end()) {
        throw InputError(checkpoint_path.string() + ": checkpoint has no scalar '" +
                         radiative_key(s) + "' (the radiative opening's pressure state)");
      }
      p_s[s] = found->second;
    }
    openings.restore_radiative_pressures(p_s);
  }
  const auto state = [&]() {
    FieldSet f = checkpoint_state(p, clock);
    f.scalars["previous_dt"] = stepper.previous_dt();
    add_fingerprint(f, scene);
    f.scalars["ledger_initial_mass"] = initial_mass;
    for (std::size_t i = 0; i < ledger.size(); ++i) {
      const std::string key = "ledger_" + std::to_string(i);
      f.scalars[key + "_in"] = ledger[i].mass_in;
      f.scalars[key + "_out"] = ledger[i].mass_out;
      f.counters[key + "_created"] = ledger[i].created;
      f.counters[key + "_removed"] = ledger[i].removed;
    }
    const auto& p_s = openings.radiative_pressures();
    for (std::size_t s = 0; s < p_s.size(); ++s) {
      if (openings.is_radiative(static_cast<int>(s))) f.scalars[radiative_key(s)] = p_s[s];
    }
    return f;
  };
  std::FILE* ledger_file = nullptr;
  double worst_closure = 0.0;
  if (openings.any()) {
    ledger_file = std::fopen((out / "mass_ledger.csv").c_str(), options.restart ? "a" : "w");
    if (!ledger_file) throw std::runtime_error("cannot write " + (out / "mass_ledger.csv").string());
    if (!options.restart) {
      std::fprintf(ledger_file, "step,time,fluid_mass,initial_mass");
      for (const auto& e : ledger) {
        std::fprintf(ledger_file, ",%s_in,%s_out,%s_created,%s_removed", e.name.c_str(), e.name.c_str(), e.name.c_str(), e.name.c_str());
      }
      std::fprintf(ledger_file, ",closure\n");
    }
  }
  // Every row written so far reaches the disk before a checkpoint names its step: a restart after
  // a kill finds them whole (truncate_after drops the rows after it, torn or not).
  const auto checkpoint = [&]() {
    for (std::FILE* f : {diag, ledger_file}) {
      if (f && (std::fflush(f) != 0 || ::fsync(::fileno(f)) != 0)) {
        throw std::runtime_error("cannot write the time series in " + out.string() + ": " +
                                 std::strerror(errno));
      }
    }
    probes.flush(true);
    write_checkpoint(checkpoint_path, state());
  };
  double last_checkpoint_wall = 0.0;
  const double end = flow.time.end_time;
  const double eps = 1e-12 * end;
  std::int64_t ppe_iterations = 0, n_steps_here = 0, held_off_walls = 0, ppe_resolves = 0, stray_total = 0;
  double max_residual = 0.0;
  StageSeconds total;
  std::string status = "ok", cause;
  const auto write_summary = [&]() {
    std::size_t n_free = 0;
    for (auto k : p.kind) n_free += k == ParticleKind::free;
    write_run_summary(out / "summary.json", status, scene.source, cost,
                      {{"dr", dr}, {"h", h}, {"h_over_dr", scene.numerics.h_over_dr},
                       {"time", clock.time}, {"end_time", end},
                       {"n_steps", static_cast<double>(clock.step)},
                       {"n_steps_this_run", static_cast<double>(n_steps_here)},
                       {"n_particles", static_cast<double>(p.size())},
                       {"n_free", static_cast<double>(n_free)},
                       {"particle_steps", static_cast<double>(n_free) * static_cast<double>(n_steps_here)},
                       {"ppe_iterations_total", static_cast<double>(ppe_iterations)},
                       {"held_off_walls_total", static_cast<double>(held_off_walls)},
                       {"ppe_resolves_total", static_cast<double>(ppe_resolves)},
                       {"stray_particle_steps", static_cast<double>(stray_total)},
                       {"ppe_residual_max", max_residual},
                       {"seconds_neighbours", total.neighbours}, {"seconds_operators", total.operators},
                       {"seconds_ppe_assembly", total.ppe_assembly}, {"seconds_ppe_solve", total.ppe_solve},
                       {"ledger_initial_mass", initial_mass}, {"ledger_worst_closure", worst_closure}},
                      warnings.empty() ? std::map<std::string, std::string>{{"command", "run"}, {"cause", cause}}
                                       : std::map<std::string, std::string>{
                                             {"command", "run"}, {"cause", cause}, {"warnings", warnings}});
  };
  // One line on stderr when the run starts and when it ends (the progress line covers a terminal),
  // and both in OUT/run.log, appended across restarts.
  const double start_time = clock.time;
  const auto log_line = [&](const std::string& line) {
    if (!options.progress) std::cerr << line << "\n";
    std::ofstream(out / "run.log", std::ios::app) << line << "\n";
  };
  log_line("sluice: run " + scene.source + (options.restart ? " (restart)" : "") + ": t = " + format_number(clock.time) +
           " to " + format_number(end) + ", " + std::to_string(p.size()) + " particles, into " + out.string());
  try {
    while (clock.time < end - eps && interrupt.signal() == 0) {
      const auto t0 = std::chrono::steady_clock::now();
      const double dt = landing_step(stepper.allowed_dt(), clock.time, {clock.next_output, clock.next_checkpoint, end}, eps);
      const StepReport report = stepper.advance(dt, clock.step + 1, clock.time);
      ++clock.step;
      ++n_steps_here;
      clock.time += dt;
      ppe_iterations += report.ppe.iterations;
      ppe_resolves += report.ppe_resolved ? 1 : 0;
      held_off_walls += report.n_held_off_walls;
      max_residual = std::max(max_residual, report.ppe.relative_residual);
      total.neighbours += report.seconds.neighbours;
      total.operators += report.seconds.operators;
      total.ppe_assembly += report.seconds.ppe_assembly;
      total.ppe_solve += report.seconds.ppe_solve;
      DiagnosticsState now{clock.step, clock.time};
      measure_particles(p, flow.bounds, flow.fluid.gravity, now);
      now.step_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      stray_total += std::max<std::int64_t>(now.n_faster_than_bound, 0) + std::max<std::int64_t>(now.n_above_bound, 0);
      std::fprintf(diag, "%s\n", csv_values(diagnostics_row(now, report, flow.temperature.has_value(), flow.turbulence.has_value())).c_str());
      if (ledger_file) {
        const double mass = openings.fluid_mass();
        double net = 0.0;
        std::fprintf(ledger_file, "%lld,%.17g,%.17g,%.17g", static_cast<long long>(clock.step), clock.time, mass, initial_mass);
        for (const auto& e : ledger) {
          std::fprintf(ledger_file, ",%.17g,%.17g,%ld,%ld", e.mass_in, e.mass_out, e.created, e.removed);
          net += e.mass_in - e.mass_out;
        }
        const double closure = mass - (initial_mass + net);
        worst_closure = std::max(worst_closure, std::abs(closure));
        std::fprintf(ledger_file, ",%.17g\n", closure);
      }
      const bool output_now = clock.time >= clock.next_output - eps;
      if (output_now || flow.output.probe_every_step) probes.write(disc, clock.time);
      if (output_now) {
        for (std::FILE* f : {diag, ledger_file}) {
          if (f && std::fflush(f) != 0)
            throw std::runtime_error("cannot write the time series: " +
                                     std::string(std::strerror(errno)));
        }
        snapshots.write(snapshot_fields(p, flow.output.fields, disc.mesh), clock.time, clock.step);
        clock.next_output += flow.output.interval;
      }
      if (clock.time >= clock.next_checkpoint - eps) {
        clock.next_checkpoint = flow.output.checkpoint_interval > 0.0
                                    ? clock.next_checkpoint + flow.output.checkpoint_interval
                                    : 2.0 * end;
        checkpoint();
        last_checkpoint_wall = cost.wall_seconds();
      } else if (flow.output.checkpoint_interval == 0.0 && output_now &&
                 cost.wall_seconds() - last_checkpoint_wall >= flow.output.checkpoint_wall_time) {
        checkpoint();  // the default: at the first output time after checkpoint_wall_time
        last_checkpoint_wall = cost.wall_seconds();
      }
      if (options.progress) {
        const double elapsed = cost.wall_seconds();
        const double rate = n_steps_here / std::max(elapsed, 1e-9);
        // from the mean rate of simulated time so far (the last dt may be one cut to an output)
        const double eta = (end - clock.time) * elapsed / std::max(clock.time - start_time, 1e-300);
        std::fprintf(stderr, "\rt = %.5g / %.5g  step %lld  %.1f steps/s  ETA %.0f s   ", clock.time, end,
                     static_cast<long long>(clock.step), rate, eta);
      }
    }
  } catch (const RunFailure& e) {
    status = "failed";
    cause = e.what();
  } catch (const std::exception& e) {
    // Anything else thrown mid-run (no memory for a grid a flung particle asks for, an output
    // that cannot be written) fails the run the same way, keeping the rows written so far.
    status = "failed";
    cause = "at step " + std::to_string(clock.step + 1) + ": " + e.what();
  }
  if (options.progress) std::fprintf(stderr, "\n");
  if (status == "ok" && interrupt.signal() != 0) {
    status = "interrupted";
    cause = std::string(InterruptGuard::name(interrupt.signal())) + " after step " +
            std::to_string(clock.step) + ", t = " + format_number(clock.time) +
            ": continue with --restart";
  }
  if (status != "failed") {
    try {
      checkpoint();
    } catch (const std::exception& e) {  // a full disk at the end: a failed run with its step
      status = "failed";
      cause = "final checkpoint after step " + std::to_string(clock.step) + ": " + e.what();
    }
  }
  std::fclose(diag);
  if (ledger_file) std::fclose(ledger_file);
  write_summary();
  log_line("sluice: run " + status + " at step " + std::to_string(clock.step) + ", t = " + format_number(clock.time) +
           ", " + std::to_string(n_steps_here) + " steps in " + wall_seconds_text(cost.wall_seconds()) +
           (cause.empty() ? "" : ": " + cause));
  if (status == "interrupted") {
    std::cerr << "sluice: interrupted (" << cause << ")\n";
    return 4;
  }
  if (status != "ok") {
    std::cerr << "sluice: run failed at step " << clock.step << ", t = " << format_number(clock.time) << ": "
              << cause << "\n";
    return 3;
  }
  return 0;
}

}  // namespace sluice
