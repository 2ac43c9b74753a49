// The sluice command line: `sluice operators SCENE --out DIR [--set key=value ...]` and
// `sluice version`. Bad input ends with one message naming the file, key and value, and exit 2.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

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
  std::string scene_path;
  std::filesystem::path out_dir;
  std::vector<std::string> overrides;
  operators->add_option("scene", scene_path, "scene file (TOML)")->required()->check(CLI::ExistingFile);
  operators->add_option("--out", out_dir, "output folder")->required();
  operators->add_option("--set", overrides, "override a scene key: key.path=value");

  CLI11_PARSE(app, argc, argv);

  if (version->parsed()) {
    std::cout << "sluice " << sluice::kVersion << " (" << SLUICE_CXX_COMPILER << ", "
              << SLUICE_BUILD_TYPE << ")\n";
    return 0;
  }
  const sluice::RunCost cost;
  try {
    const auto scene = sluice::read_scene(scene_path, overrides);
    sluice::run_operator_check(scene, out_dir);
    return 0;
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
