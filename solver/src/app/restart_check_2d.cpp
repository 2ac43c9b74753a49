// Checkpoint validation on restart; see restart_check_2d.hpp.
#include "restart_check_2d.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <vector>

#include "format.hpp"
#include "input_error.hpp"
#include "particles.hpp"

namespace sluice {

void add_fingerprint(FieldSet& state, const Scene& scene) {
  for (const auto& [item, hash] : scene.fingerprint) {
    state.counters[fingerprint_counter(item)] = std::bit_cast<std::int64_t>(hash);
  }
}

void check_restart_state_2d(const FieldSet& f, const Scene& scene, const BoundaryMesh2D& mesh,
                            const std::string& file) {
  const auto fail = [&](const std::string& what) {
    throw InputError(file + ": cannot restart: " + what);
  };

  // The scene first: a checkpoint of another scene is named as such, not by its first odd value.
  std::string differ, missing;
  for (const auto& [item, hash] : scene.fingerprint) {
    const auto found = f.counters.find(fingerprint_counter(item));
    if (found == f.counters.end()) {
      missing += (missing.empty() ? "" : ", ") + item;
    } else if (std::bit_cast<std::uint64_t>(found->second) != hash) {
      differ += (differ.empty() ? "" : ", ") + item;
    }
  }
  for (const auto& [name, value] : f.counters) {
    const std::string prefix = fingerprint_counter("");
    if (name.starts_with(prefix) && !scene.fingerprint.contains(name.substr(prefix.size()))) {
      differ += (differ.empty() ? "" : ", ") + name.substr(prefix.size()) + " (not in this scene)";
    }
  }
  if (!differ.empty() || !missing.empty()) {
    fail("the checkpoint was written by another scene: " +
         (differ.empty() ? "" : "'" + differ + "' differ") +
         (differ.empty() || missing.empty() ? "" : "; ") +
         (missing.empty() ? "" : "no fingerprint of '" + missing + "'") +
         " (a restart may change only title, time.end, [output] and [[probe]])");
  }

  const std::size_t n = f.n_points;
  if (f.dimension != 2) fail("dimension " + std::to_string(f.dimension) + ", not 2");
  const auto real = [&](const std::string& name, int components) -> const std::vector<double>& {
    const auto found = f.real.find(name);
    if (found == f.real.end()) fail("no field '" + name + "'");
    if (f.components.at(name) != components || found->second.size() != n * components) {
      fail("field '" + name + "' has " + std::to_string(f.components.at(name)) +
           " components, not " + std::to_string(components));
    }
    return found->second;
  };
  const auto integer = [&](const std::string& name) -> const std::vector<std::int32_t>& {
    const auto found = f.integer.find(name);
    if (found == f.integer.end() || found->second.size() != n)
      fail("no integer field '" + name + "'");
    return found->second;
  };
  const auto& position = real("position", 2);
  const auto& velocity = real("velocity", 2);
  const auto& pressure = real("pressure", 1);
  const auto& volume = real("volume", 1);
  const auto& kind = integer("kind");
  const auto& vertex_id = integer("vertex_id");
  const auto& free_surface = integer("free_surface");
  const auto& id = integer("id");
  // Temperature: present exactly when the scene switches it on (the fingerprint of [temperature]
  // says the same for a checkpoint of this solver; this names the field).
  const bool with_temperature = scene.flow && scene.flow->temperature;
  if (!with_temperature && f.real.count("temperature")) {
    fail("field 'temperature', but the scene has no [temperature]");
  }
  const std::vector<double>* temperature = with_temperature ? &real("temperature", 1) : nullptr;
  // k and epsilon: present exactly when the scene has [turbulence], positive and finite
  const bool with_turbulence = scene.flow && scene.flow->turbulence;
  for (const char* name : {"k", "epsilon"}) {
    if (!with_turbulence && f.real.count(name)) fail(std::string("field '") + name + "', but the scene has no [turbulence]");
  }
  const std::vector<double>* k = with_turbulence ? &real("k", 1) : nullptr;
  const std::vector<double>* epsilon = with_turbulence ? &real("epsilon", 1) : nullptr;
  const auto next_id = f.counters.find("next_id");
  if (next_id == f.counters.end()) fail("no counter 'next_id'");
  // ids are unique and below next_id (particles.hpp): a duplicate would merge two pathlines
  std::vector<std::int32_t> sorted_ids(id.begin(), id.end());
  std::sort(sorted_ids.begin(), sorted_ids.end());
  if (!sorted_ids.empty() && (sorted_ids.front() < 0 || sorted_ids.back() >= next_id->second)) {
    fail("particle id " +
         std::to_string(sorted_ids.front() < 0 ? sorted_ids.front() : sorted_ids.back()) +
         " is outside [0, next_id = " + std::to_string(next_id->second) + ")");
  }
  if (const auto twin = std::adjacent_find(sorted_ids.begin(), sorted_ids.end());
      twin != sorted_ids.end()) {
    fail("particle id " + std::to_string(*twin) + " is used twice");
  }

  // Free particles stay within the boundaries' box (one period in a periodic direction), give or
  // take a support; a wider margin than the domain needs, but a particle of another scene is far.
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& v : mesh.vertex) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const double margin = 2.0 * scene.numerics.h();
  std::vector<int> particle_of_vertex(mesh.n_vertices(), -1);
  for (std::size_t a = 0; a < n; ++a) {
    const std::string particle = "particle " + std::to_string(a);
    const Vec2 x(position[2 * a], position[2 * a + 1]);
    if (!x.allFinite()) fail(particle + ": position " + format_point<2>(x) + " is not finite");
    if (!std::isfinite(velocity[2 * a]) || !std::isfinite(velocity[2 * a + 1])) {
      fail(particle + ": velocity (" + format_number(velocity[2 * a]) + ", " +
           format_number(velocity[2 * a + 1]) + ") is not finite");
    }
    if (!std::isfinite(pressure[a]))
      fail(particle + ": pressure " + format_number(pressure[a]) + " is not finite");
    if (temperature && !std::isfinite((*temperature)[a]))
      fail(particle + ": temperature " + format_number((*temperature)[a]) + " is not finite");
    if (k && !(std::isfinite((*k)[a]) && (*k)[a] > 0.0))
      fail(particle + ": k " + format_number((*k)[a]) + " is not finite and positive");
    if (epsilon && !(std::isfinite((*epsilon)[a]) && (*epsilon)[a] > 0.0))
      fail(particle + ": epsilon " + format_number((*epsilon)[a]) + " is not finite and positive");
    if (free_surface[a] != 0 && free_surface[a] != 1) {
      fail(particle + ": free_surface = " + std::to_string(free_surface[a]) +
           " is neither 0 nor 1");
    }
    if (kind[a] == static_cast<std::int32_t>(ParticleKind::free)) {
      if (vertex_id[a] != -1)
        fail(particle + " is free but has vertex_id " + std::to_string(vertex_id[a]));
      if (!(volume[a] > 0.0 && std::isfinite(volume[a]))) {
        fail(particle + ": volume " + format_number(volume[a]) +
             " of a free particle must be positive and finite");
      }
      for (int d = 0; d < 2; ++d) {
        const bool periodic = scene.periodicity.periodic[d];
        const double from = periodic ? scene.periodicity.lo[d] : lo[d] - margin;
        const double to =
            periodic ? scene.periodicity.lo[d] + scene.periodicity.length[d] : hi[d] + margin;
        if (!(x[d] >= from && x[d] <= to)) {
          fail(particle + ": position " + format_point<2>(x) + " lies outside the scene's box [" +
               format_number(from) + ", " + format_number(to) + "] in " + (d == 0 ? "x" : "y"));
        }
      }
    } else if (kind[a] == static_cast<std::int32_t>(ParticleKind::vertex)) {
      const std::int32_t v = vertex_id[a];
      if (v < 0 || static_cast<std::size_t>(v) >= mesh.n_vertices()) {
        fail(particle + ": vertex_id " + std::to_string(v) + " is outside [0, " +
             std::to_string(mesh.n_vertices()) + ") (this scene's boundary vertices)");
      }
      if (particle_of_vertex[static_cast<std::size_t>(v)] >= 0) {
        fail(particle + ": vertex_id " + std::to_string(v) + " is also that of particle " +
             std::to_string(particle_of_vertex[static_cast<std::size_t>(v)]));
      }
      particle_of_vertex[static_cast<std::size_t>(v)] = static_cast<int>(a);
      if ((x - mesh.vertex[static_cast<std::size_t>(v)]).norm() > 1e-9 * scene.numerics.h()) {
        fail(particle + ": vertex particle at " + format_point<2>(x) + " is not at its vertex " +
             std::to_string(v) + " " + format_point<2>(mesh.vertex[static_cast<std::size_t>(v)]));
      }
      // An open vertex's mass may be negative (it lends fluid out, eqs 15-18): finite is all.
      if (!std::isfinite(volume[a]))
        fail(particle + ": volume " + format_number(volume[a]) + " is not finite");
    } else {
      fail(particle + ": kind = " + std::to_string(kind[a]) +
           " is neither free (0) nor vertex (1)");
    }
  }
  for (std::size_t v = 0; v < particle_of_vertex.size(); ++v) {
    if (particle_of_vertex[v] < 0)
      fail("boundary vertex " + std::to_string(v) + " has no vertex particle");
  }

  const auto scalar = [&](const std::string& name) {
    const auto found = f.scalars.find(name);
    if (found == f.scalars.end()) fail("no scalar '" + name + "'");
    if (!std::isfinite(found->second))
      fail("scalar '" + name + "' = " + format_number(found->second) + " is not finite");
    return found->second;
  };
  const auto counter = [&](const std::string& name) {
    const auto found = f.counters.find(name);
    if (found == f.counters.end()) fail("no counter '" + name + "'");
    if (found->second < 0)
      fail("counter '" + name + "' = " + std::to_string(found->second) + " is negative");
    return found->second;
  };
  const double time = scalar("time");
  const double end = scene.flow->time.end_time;
  if (time < 0.0) fail("time " + format_number(time) + " is negative");
  if (time > end) {
    fail("time " + format_number(time) + " is past time.end = " + format_number(end) +
         " (raise time.end to run on, e.g. --set time.end=...)");
  }
  // The clock lands on output and checkpoint times within 1e-12 end (flow_run_2d.cpp).
  for (const char* name : {"next_output", "next_checkpoint"}) {
    if (scalar(name) < time - 1e-9 * end)
      fail("scalar '" + std::string(name) + "' = " + format_number(scalar(name)) +
           " is before the time " + format_number(time));
  }
  counter("step");
  std::size_t n_openings = 0;
  for (const auto& line : scene.boundaries) n_openings += line.kind != BoundaryKind::wall;
  if (n_openings > 0) scalar("ledger_initial_mass");
  for (std::size_t i = 0; i < n_openings; ++i) {
    const std::string key = "ledger_" + std::to_string(i);
    scalar(key + "_in"), scalar(key + "_out");
    counter(key + "_created"), counter(key + "_removed");
  }
}

}  // namespace sluice
