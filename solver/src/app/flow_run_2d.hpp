// A 2-D flow run from a scene to its end time (`sluice run`): set-up, the time loop around the
// projection step, and everything a run leaves behind in its output folder:
//   resolved_scene.toml   the scene with every default filled in;
//   diagnostics.csv       per step: time, dt, kinetic energy, volume, particle and free-surface
//                         counts, PPE iterations and residual, wall time per stage;
//   probes/<name>.csv     at every output time;
//   snapshots.xmf, snapshots/snap_*.h5   fields at every output time (ParaView opens the .xmf);
//   checkpoint.h5         the state at the last checkpoint (restart with --restart): at every
//                         output.checkpoint_interval, or by default at the first output time
//                         after each output.checkpoint_wall_time (60 s) of wall time; at the
//                         end; on SIGINT / SIGTERM;
//   summary.json          status (ok / failed / interrupted, with step, time and cause),
//                         provenance and cost.
// A failure (PPE divergence, NaN, a particle leaving the domain) stops the run with exit status 3;
// what was written before stays valid. SIGINT or SIGTERM stops it after the current step with a
// checkpoint and exit status 4. The time series are flushed and synced before every checkpoint.
#pragma once

#include <filesystem>

#include "scene_spec.hpp"

namespace sluice {

struct FlowRunOptions {
  std::filesystem::path out_dir;
  bool restart = false;   // continue from out_dir/checkpoint.h5
  bool progress = false;  // a progress line on stderr
  // write the initial particles and the boundary as snapshot 0 and a summary, then stop
  bool dry_run = false;
};

// Returns the process exit status: 0 done, 3 failed during the run, 4 interrupted.
int run_flow_2d(const Scene& scene, const FlowRunOptions& options);

}  // namespace sluice
