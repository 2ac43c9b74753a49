// Run summary writer; see run_summary.hpp. The only file that knows about JSON.
#include "run_summary.hpp"

#include <fcntl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "input_error.hpp"
#include "sluice/version.hpp"

namespace sluice {

double RunCost::wall_seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
}

double RunCost::cpu_seconds() const {
  return static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
}

void prepare_output_folder(const std::filesystem::path& out_dir) {
  namespace fs = std::filesystem;
  const auto fail = [&](const std::string& why) {
    throw InputError("--out " + out_dir.string() + ": " + why);
  };
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) fail("cannot create the folder: " + ec.message());
  if (!fs::is_directory(out_dir, ec)) fail("is not a folder");
  if (::access(out_dir.c_str(), W_OK | X_OK) != 0)
    fail(std::string("cannot write there: ") + std::strerror(errno));
  const fs::path summary = out_dir / "summary.json";
  if (fs::exists(fs::symlink_status(summary, ec)) &&
      !fs::is_regular_file(fs::symlink_status(summary, ec))) {
    fail(summary.string() + " exists and is not a regular file");
  }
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
  // A path or message that is not UTF-8 (a scene named in Latin-1, a --set key of raw bytes) is
  // written with U+FFFD in place of the bad bytes: nlohmann would otherwise throw mid-write.
  const std::string text = j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  // Written to PATH.tmp, synced and renamed over path: a reader sees the old summary or the new
  // one, never a torn or empty file (a full disk, a kill mid-write).
  const std::filesystem::path tmp = path.string() + ".tmp";
  const auto fail = [&](const std::string& what) {
    const std::string reason = std::strerror(errno);
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("cannot write " + path.string() + ": " + what + ": " + reason);
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("cannot create " + tmp.string());
  for (std::size_t done = 0; done < text.size();) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ::close(fd);
      fail("write");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    ::close(fd);
    fail("fsync");
  }
  if (::close(fd) != 0) fail("close");
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("rename");
}

}  // namespace sluice
