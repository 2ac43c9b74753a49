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

// Creates the output folder (and its parents) and checks that a run can write there: a folder,
// writable, and summary.json, if present, a regular file. Throws InputError naming --out, the
// folder and the reason, so that a bad --out is exit 2 before anything is computed.
void prepare_output_folder(const std::filesystem::path& out_dir);

// Peak resident memory of this process, in MiB.
double peak_memory_mib();

// Writes {"status", "version", "compiler", "build_type", "scene", "wall_time_s", "cpu_time_s",
// "peak_memory_mib", plus the given numbers and strings} to path, atomically (PATH.tmp, synced,
// renamed). Bytes that are not UTF-8 are replaced by U+FFFD. Throws std::runtime_error naming the
// path and the reason when it cannot be written; the previous summary then stays as it was.
void write_run_summary(const std::filesystem::path& path, const std::string& status,
                       const std::string& scene_file, const RunCost& cost,
                       const std::map<std::string, double>& numbers,
                       const std::map<std::string, std::string>& strings = {});

}  // namespace sluice
