// The run summary (JSON) every command writes: status, provenance and cost of the run.
#pragma once

#include <chrono>
#include <ctime>
#include <filesystem>
#include <map>
#include <string>

namespace sluice {

struct RunCost {
  std::chrono::steady_clock::time_point wall_start = std::chrono::steady_clock::now();
  std::clock_t cpu_start = std::clock();
  double wall_seconds() const;
  double cpu_seconds() const;
};

// Peak resident memory of this process, in MiB.
double peak_memory_mib();

// Writes {"status", "version", "compiler", "build_type", "scene", "wall_time_s", "cpu_time_s",
// "peak_memory_mib", plus the given numbers and strings} to path.
void write_run_summary(const std::filesystem::path& path, const std::string& status,
                       const std::string& scene_file, const RunCost& cost,
                       const std::map<std::string, double>& numbers,
                       const std::map<std::string, std::string>& strings = {});

}  // namespace sluice
