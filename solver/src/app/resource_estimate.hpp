// What a scene will cost before anything is allocated: particles (from the fluid regions' areas
// and the boundaries' lengths over dr), lattice points swept by the fill, neighbour-search cells,
// memory, snapshot volume, probe work and the steps implied by the first time step. sluice prints
// it before every run and refuses a scene over the budget (exit 2, with the numbers) unless run
// with --force; counts past what the solver's 32-bit indices hold are refused even then.
#pragma once

#include <ostream>
#include <string>

#include "scene_spec.hpp"

namespace sluice {

struct ResourceEstimate {
  double n_free = 0.0;            // sum of fluid region areas / dr^2
  double n_vertices = 0.0;        // boundary length / dr (+ one per polyline)
  double n_lattice_points = 0.0;  // sum of fluid region bounding boxes / dr^2, what the fill sweeps
  double n_cells = 0.0;           // cells of the neighbour grid (side 2 h) over the scene's box
  double n_edge_pairs = 0.0;      // pairs of input edges the crossing check compares (at most)
  double n_boundary_pairs = 0.0;  // segments within the support of each wall segment, summed
  double memory_bytes = 0.0;      // particle fields, neighbour pairs, PPE matrix, cells
  double n_snapshots = 0.0;       // flow runs: end / output.interval + 1
  double snapshot_bytes = 0.0;
  double probe_evaluations = 0.0;  // kernel evaluations of all probes over the run
  double first_dt = 0.0;  // dt = min(cfl h / |u|, viscous h^2 / nu, force sqrt(h / |g|), ...)
  double n_steps = 0.0;   // end / first_dt
  double n_particles() const { return n_free + n_vertices; }
};

// The declared budget: a scene estimated over any of these is refused unless forced.
struct ResourceBudget {
  double particles = 2e7;
  double lattice_points = 1e8;
  double cells = 2e8;
  // The crossing check compares only edges whose boxes share a cell of its grid (linear along a
  // wall of short edges); a tangle of long edges spanning each other's boxes is still quadratic.
  double edge_pairs = 2e7;
  // Points much closer than dr (a wall digitised finer than the particles) put thousands of
  // segments in each support: 1.6e8 pairs (20,000 points 1/1000 dr apart) ran for minutes.
  double boundary_pairs = 5e7;
  double memory_bytes = 16.0 * 1024 * 1024 * 1024;    // 16 GiB
  double snapshot_bytes = 50.0 * 1024 * 1024 * 1024;  // 50 GiB
  double snapshots = 1e5;
  double probe_evaluations = 1e13;
  double steps = 1e7;
};

ResourceEstimate estimate_resources(const Scene& scene);

// One line: "estimate: N particles (F free, V vertex), C cells, M MiB, S snapshots (B MiB), ...".
std::string describe(const ResourceEstimate& estimate);

// Prints the estimate to log, then throws InputError naming the scene, each item over the budget
// and its limit (ending "; --force runs it anyway") unless force; and, forced or not, when a
// count is not finite or past the 32-bit indices (2^31 - 1 particles, lattice points or cells).
void check_resources(const Scene& scene, bool force, std::ostream& log,
                     const ResourceBudget& budget = {});

}  // namespace sluice
