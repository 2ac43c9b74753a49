// Run summary writer; see run_summary.hpp. The only file that knows about JSON.
#include "run_summary.hpp"

#include <sys/resource.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "sluice/version.hpp"

namespace sluice {

double RunCost::wall_seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
}

double RunCost::cpu_seconds() const {
  return static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
}

double peak_memory_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

void write_run_summary(const std::filesystem::path& path, const std::string& status,
                       const std::string& scene_file, const RunCost& cost,
                       const std::map<std::string, double>& numbers,
                       const std::map<std::string, std::string>& strings) {
  nlohmann::ordered_json j;
  j["status"] = status;
  j["version"] = kVersion;
  j["compiler"] = SLUICE_CXX_COMPILER;
  j["build_type"] = SLUICE_BUILD_TYPE;
  j["scene"] = scene_file;
  j["wall_time_s"] = cost.wall_seconds();
  j["cpu_time_s"] = cost.cpu_seconds();
  j["peak_memory_mib"] = peak_memory_mib();
  for (const auto& [k, v] : numbers) j[k] = v;
  for (const auto& [k, v] : strings) j[k] = v;
  std::ofstream out(path);
  out << j.dump(2) << "\n";
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace sluice
