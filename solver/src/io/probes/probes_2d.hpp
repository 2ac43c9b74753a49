// Probes: Shepard-interpolated pressure or velocity at points and along lines, and the discharge
// (per unit width) through a section, sum over its points of u . n ds. Written at every output
// time; the V&V cases read them instead of whole snapshots.
#pragma once

#include <cstdio>
#include <filesystem>
#include <vector>

#include "flow_spec.hpp"
#include "usaw_discretisation_2d.hpp"

namespace sluice {

class ProbeWriter {
 public:
  // Opens out_dir/probes/<name>.csv for each probe; append keeps rows already there (a restart).
  ProbeWriter(const std::vector<ProbeSpec>& probes, const std::filesystem::path& out_dir, bool append);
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
};

// Shepard interpolation sum_b V_b A_b w / sum_b V_b w at x over all particles; NaN when no
// particle is within the support.
double shepard_pressure(const UsawDiscretisation2D& disc, const Vec2& x);
Vec2 shepard_velocity(const UsawDiscretisation2D& disc, const Vec2& x);

}  // namespace sluice
