// Probes: Shepard-interpolated pressure or velocity at points and along lines, the discharge
// (per unit width) through a section, sum over its points of u . n ds, and surface-elevation gauges
// (see surface_elevation). Written at every output time (every step with output.probe_every_step);
// the V&V cases read them instead of whole snapshots.
#pragma once

#include <cstdio>
#include <filesystem>
#include <vector>

#include "flow_spec.hpp"
#include "usaw_discretisation_2d.hpp"

namespace sluice {

// Refuses (InputError naming the file, the probe's key and the point) a probe point that lies
// outside the walls or inside a solid, where the Shepard sums would interpolate the fluid on the
// other side of a wall or report NaN: a point probe's `at`, every sampled point of a line or a
// section (`from`, `to` and the points between). Points within dr/2 of a segment are on the wall
// and allowed (the dam break's floor line ends on its side walls). Elevation gauges are vertical
// lines and are checked by the scene reader against the boundaries' box only.
void check_probes_in_fluid_domain_2d(const std::vector<ProbeSpec>& probes, const BoundaryMesh2D& mesh,
                                     double dr, const std::string& source,
                                     const Periodicity<2>& periodicity = {});

class ProbeWriter {
 public:
  // Opens out_dir/probes/<name>.csv for each probe; append keeps rows already there (a restart).
  // dr: the lattice spacing, for the elevation gauges.
  ProbeWriter(const std::vector<ProbeSpec>& probes, const std::filesystem::path& out_dir,
              bool append, double dr);
  ~ProbeWriter();
  ProbeWriter(const ProbeWriter&) = delete;
  ProbeWriter& operator=(const ProbeWriter&) = delete;

  void write(const UsawDiscretisation2D& disc, double time);

  // Flushes every probe file and, with sync, fsyncs it (before a checkpoint names a time, so a
  // restart finds every row up to it). Throws std::runtime_error naming the file that fails.
  void flush(bool sync);

 private:
  std::vector<ProbeSpec> probes_;
  std::vector<std::FILE*> files_;
  std::vector<std::filesystem::path> paths_;
  double dr_;
};

// Shepard interpolation sum_b V_b A_b w / sum_b V_b w at x over all particles; NaN when no
// particle is within the support.
double shepard_pressure(const UsawDiscretisation2D& disc, const Vec2& x);
Vec2 shepard_velocity(const UsawDiscretisation2D& disc, const Vec2& x);

// The free-surface elevation (y, m) over the vertical line through x: the kernel-weighted
// interface estimate. The fluid concentration of the free particles,
//   C(y) = sum_b V_b w(|(x, y) - r_b|),
// is searched from above the highest free particle within the kernel support of the line (C = 0
// there) downwards, in steps of h / 8, for its first crossing of 1/2, which bisection then locates
// to 1e-9 h; the elevation is that level minus dr / 2. On a half-plane of lattice particles the
// crossing of 1/2 lies dr / 2 above the top row's centres (reflecting the full lattice through that
// level maps the rows below onto the rows above, so the half-lattice holds exactly half of the full
// lattice's sum, 1 up to its quadrature error), and the top row's centres are where the scheme
// imposes p = 0, the level that [initial] hydrostatic_level and a fluid box filled to d name: a
// lattice filled to d reads d. Chosen over the highest free-surface particle within a column of
// width h because it moves continuously with the particles (no jump of dr when one enters or leaves
// the column), resolves a rise of a fraction of dr (a wave of A = 0.1 d is 2 dr high at d = 20 dr)
// and ignores a lone particle thrown above the surface (V w(0) = 7 dr^2 / (4 pi h^2) = 0.14 at
// h = 2 dr, below 1/2). Vertex particles do not count: a gauge should stand at least 2h from a
// side wall or an opening, where the free particles fill its kernel support from both sides. NaN
// when no free particle lies within the support of the line or C never reaches 1/2.
double surface_elevation(const Particles<2>& particles, const WendlandC2<2>& kernel,
                         const Periodicity<2>& periodicity, double x, double dr);

}  // namespace sluice
