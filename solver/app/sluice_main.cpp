// The sluice command line:
//   sluice run SCENE --out DIR [--set key=value ...] [--restart]   a flow run
//   sluice operators SCENE --out DIR [--set key=value ...]         USAW operator check
//   sluice version
// Bad input ends with one message naming the file, key and value, and exit 2; a run that fails
// (PPE divergence, NaN, a particle leaving the domain) exits 3 keeping its output.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

#include "flow_run_2d.hpp"
#include "input_error.hpp"
#include "operator_check.hpp"
#include "run_summary.hpp"
#include "scene.hpp"
#include "sluice/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Sluice: incompressible SPH with unified semi-analytical walls"};
  app.require_subcommand(1);

  auto* version = app.add_subcommand("version", "print the version and build");
  auto* operators = app.add_subcommand(
      "operators", "evaluate the USAW operators on a manufactured field (verification)");
  auto* run = app.add_subcommand("run", "run a flow scene to its end time");
  std::string scene_path;
  std::filesystem::path out_dir;
  std::vector<std::string> overrides;
  bool restart = false;
  for (auto* sub : {operators, run}) {
    sub->add_option("scene", scene_path, "scene file (TOML)")->required()->check(CLI::ExistingFile);
    sub->add_option("--out", out_dir, "output folder")->required();
    sub->add_option("--set", overrides, "override a scene key: key.path=value");
  }
  run->add_flag("--restart", restart, "continue from OUT/checkpoint.h5");

  CLI11_PARSE(app, argc, argv);

  if (version->parsed()) {
    std::cout << "sluice " << sluice::kVersion << " (" << SLUICE_CXX_COMPILER << ", "
              << SLUICE_BUILD_TYPE << ")\n";
    return 0;
  }
  const sluice::RunCost cost;
  try {
    const auto scene = sluice::read_scene(scene_path, overrides);
    if (operators->parsed()) {
      sluice::run_operator_check(scene, out_dir);
      return 0;
    }
    if (!scene.flow) throw sluice::InputError(scene_path + ": key 'time' is missing (needed by `sluice run`)");
    return sluice::run_flow_2d(scene, {out_dir, restart, static_cast<bool>(isatty(STDERR_FILENO))});
  } catch (const std::exception& e) {
    const bool input = dynamic_cast<const sluice::InputError*>(&e) != nullptr;
    std::cerr << "sluice: error: " << e.what() << "\n";
    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    if (!ec) {
      sluice::write_run_summary(out_dir / "summary.json", input ? "invalid_input" : "failed",
                                scene_path, cost, {}, {{"error", e.what()}});
    }
    return input ? 2 : 1;
  }
}
