// The step that the time loop takes: the allowed dt, shortened to land exactly on the next target
// time (an output, a checkpoint, the end). Where one allowed step would stop short of the target
// but two would pass it, the remaining interval is split into two equal steps, so that no step is
// shorter than half the allowed one: cutting only the last step to the remainder gave steps of
// 2e-7 s beside steps of 1e-3 s, and the schedule of the output then changed the flow.
#pragma once

#include <algorithm>
#include <initializer_list>
#include <limits>

namespace sluice {

// eps: times closer than it count as equal (the target is reached).
inline double landing_step(double allowed, double time, std::initializer_list<double> targets,
                           double eps) {
  double next = std::numeric_limits<double>::infinity();
  for (const double target : targets) {
    if (target > time + eps) next = std::min(next, target);
  }
  const double remaining = next - time;
  if (remaining < allowed + eps) return remaining;
  if (remaining < 2.0 * allowed) return 0.5 * remaining;
  return allowed;
}

}  // namespace sluice
