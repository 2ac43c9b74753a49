// The run summary: whole JSON or the previous file, never a torn or empty one; bytes that are
// not UTF-8 do not stop it; a bad --out is an InputError naming it.
#include "run_summary.hpp"
#include "test_dirs.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "input_error.hpp"

namespace sluice {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const auto dir = fresh_test_dir("sluice_summary_", name);
  fs::create_directories(dir);
  return dir;
}

TEST(RunSummary, TextThatIsNotUtf8IsReplacedNotFatal) {
  const auto dir = fresh_dir("utf8");
  write_run_summary(dir / "summary.json", "ok", "sc\xe9ne.toml", RunCost{}, {{"x", 1.0}},
                    {{"error", "key '\xff'"}});
  std::ifstream in(dir / "summary.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["scene"], "sc\xef\xbf\xbdne.toml");  // U+FFFD
  EXPECT_FALSE(fs::exists(dir / "summary.json.tmp"));
}

TEST(RunSummary, AFailedWriteKeepsThePreviousSummaryAndNamesThePath) {
  const auto dir = fresh_dir("keep");
  write_run_summary(dir / "summary.json", "ok", "a.toml", RunCost{}, {});
  fs::create_directories(dir / "summary.json.tmp" / "blocker");  // the temporary cannot be created
  try {
    write_run_summary(dir / "summary.json", "failed", "a.toml", RunCost{}, {});
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "summary.json").string()), std::string::npos)
        << e.what();
  }
  std::ifstream in(dir / "summary.json");
  EXPECT_EQ(nlohmann::json::parse(in)["status"], "ok");
}

TEST(RunSummary, ABadOutputFolderIsAnInputErrorNamingIt) {
  const auto dir = fresh_dir("out");
  std::ofstream(dir / "file") << "x";
  EXPECT_THROW(prepare_output_folder(dir / "file"), InputError);
  EXPECT_THROW(prepare_output_folder(dir / "file" / "below"), InputError);
  fs::create_directories(dir / "run" / "summary.json");
  try {
    prepare_output_folder(dir / "run");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("summary.json exists and is not a regular file"),
              std::string::npos);
  }
  prepare_output_folder(dir / "new" / "nested");
  EXPECT_TRUE(fs::is_directory(dir / "new" / "nested"));
}

}  // namespace
}  // namespace sluice
