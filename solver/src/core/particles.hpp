// Particles as a struct of arrays (seed paper section 3): free particles a in F and vertex
// particles v in V together form the set P over which the SPH sums run.
//
// Each particle has a persistent id: push_back hands out next_id and increments it, so ids follow
// the order of creation (the initial free particles, then the vertices, then what the openings
// create), are never reused after a particle leaves, and travel with the particle through
// reorder() and keep(). Snapshots write it for pathlines; checkpoints keep ids and next_id, so a
// restart gives the ids of the uninterrupted run.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <vector>

#include "vec.hpp"

namespace sluice {

enum class ParticleKind : std::uint8_t { free = 0, vertex = 1 };

template <int Dim>
struct Particles {
  std::vector<Vec<Dim>> position;
  std::vector<double> volume;  // V_b = m_b / rho
  std::vector<double> gamma;   // eq. (6)
  std::vector<ParticleKind> kind;
  std::vector<int> vertex_id;  // boundary vertex of a vertex particle, -1 for a free particle
  std::vector<Vec<Dim>> velocity;
  std::vector<double> pressure;
  std::vector<std::uint8_t> free_surface;  // 1 where the position divergence marks the surface
  std::vector<std::int32_t> id;            // persistent, unique over the run (see above)
  // Optional fields: empty unless switched on (a scene without temperature carries no T).
  bool has_temperature = false;
  std::vector<double> temperature;  // K
  bool has_turbulence = false;      // k-epsilon (k_epsilon_2d.hpp)
  std::vector<double> k;            // turbulent kinetic energy, m^2/s^2
  std::vector<double> epsilon;      // its dissipation rate, m^2/s^3

  std::int64_t next_id = 0;                // the id of the next particle created

  std::size_t size() const { return position.size(); }

  void push_back(const Vec<Dim>& x, double v, ParticleKind k, int vertex) {
    position.push_back(x);
    volume.push_back(v);
    gamma.push_back(1.0);
    kind.push_back(k);
    vertex_id.push_back(vertex);
    velocity.push_back(Vec<Dim>::Zero());
    pressure.push_back(0.0);
    free_surface.push_back(0);
    if (has_temperature) temperature.push_back(0.0);
    if (has_turbulence) this->k.push_back(0.0), epsilon.push_back(0.0);
    // int32 ids, as the output files store them: 2^31 - 1 creations per run
    if (next_id > std::numeric_limits<std::int32_t>::max()) {
      throw std::overflow_error("particle ids exhausted: 2^31 - 1 particles created in one run");
    }
    id.push_back(static_cast<std::int32_t>(next_id++));
  }

  // Keeps the particles listed (in that order) and drops the others.
  void keep(std::span<const int> order) {
    reorder(order);
    const std::size_t n = order.size();
    position.resize(n), volume.resize(n), gamma.resize(n), kind.resize(n), vertex_id.resize(n);
    velocity.resize(n), pressure.resize(n), free_surface.resize(n), id.resize(n);
    if (has_temperature) temperature.resize(n);
    if (has_turbulence) k.resize(n), epsilon.resize(n);
  }

  // new[i] = old[order[i]]
  void reorder(std::span<const int> order) {
    auto permute = [&](auto& field) {
      auto old = field;
      for (std::size_t i = 0; i < order.size(); ++i) field[i] = old[static_cast<std::size_t>(order[i])];
    };
    permute(position);
    permute(volume);
    permute(gamma);
    permute(kind);
    permute(vertex_id);
    permute(velocity);
    permute(pressure);
    permute(free_surface);
    permute(id);
    if (has_temperature) permute(temperature);
    if (has_turbulence) permute(k), permute(epsilon);
  }

  // Switches the temperature field on, every particle at t0.
  void enable_temperature(double t0) {
    has_temperature = true;
    temperature.assign(size(), t0);
  }

  // Switches k and epsilon on, every particle at (k0, eps0).
  void enable_turbulence(double k0, double eps0) {
    has_turbulence = true;
    k.assign(size(), k0);
    epsilon.assign(size(), eps0);
  }
};

}  // namespace sluice
