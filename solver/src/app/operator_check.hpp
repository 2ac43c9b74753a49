// The operator consistency run behind `sluice operators`: builds the USAW discretisation of a
// scene, evaluates G+ (eq. 5), G- (eq. 9), D (eq. 10) and L (eq. 12) on a manufactured field with
// its exact boundary data, and writes the raw per-particle values next to the exact ones.
// The V&V suite (reports/) turns them into errors and orders.
#pragma once

#include <filesystem>

#include "scene_spec.hpp"

namespace sluice {

// Writes out_dir/particles.csv, out_dir/resolved_scene.toml and out_dir/summary.json; returns
// the exit status: 0, or 4 when SIGINT or SIGTERM stopped it (summary status "interrupted", no
// particles.csv).
int run_operator_check(const Scene& scene, const std::filesystem::path& out_dir);

}  // namespace sluice
