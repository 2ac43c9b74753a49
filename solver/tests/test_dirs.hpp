// Scratch folders of the unit tests: one per test name and process. A fixed path was shared by
// every process running the tests at once (ctest -j, the mutation check, two worktrees on one
// machine), and one run removed another's checkpoint in the middle of a restart test.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

namespace sluice {

// temp/<prefix><name>_<pid>, without removing or creating it.
inline std::filesystem::path test_dir(const std::string& prefix, const std::string& name) {
  return std::filesystem::temp_directory_path() / (prefix + name + "_" + std::to_string(::getpid()));
}

// The same, emptied (removed if it exists).
inline std::filesystem::path fresh_test_dir(const std::string& prefix, const std::string& name) {
  const auto dir = test_dir(prefix, name);
  std::filesystem::remove_all(dir);
  return dir;
}

}  // namespace sluice
