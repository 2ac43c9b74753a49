// The sluice command line:
//   sluice run SCENE --out DIR [--set key=value ...] [--restart] [--force] [--dry-run]  a flow run
//       (--dry-run: the initial particles and the boundary as snapshot 0, the resource estimate
//       on stdout and in OUT/resource_estimate.txt, then exit 0)
//   sluice operators SCENE --out DIR [--set key=value ...] [--force]         USAW operator check
//   sluice keys [--format md|json]   every scene key: type, default, range, unit, meaning
//   sluice version   (or sluice --version)
// Exit status: 0 done; 2 bad input (scene, --set, --out, checkpoint), one message naming the
// file, key and value; 3 a run that failed (PPE divergence, NaN, a particle leaving the domain,
// an output that cannot be written), keeping its output; 4 interrupted (SIGINT / SIGTERM) with a
// checkpoint to --restart from. Never a signal, never 1 (CLI11's own usage errors aside): the
// handler below catches everything and never throws itself.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <new>

#include "flow_run_2d.hpp"
#include "input_error.hpp"
#include "operator_check.hpp"
#include "resource_estimate.hpp"
#include "run_summary.hpp"
#include "scene.hpp"
#include "scene_keys.hpp"
#include "sluice/version.hpp"

namespace {

// Reports an error and writes the summary when the output folder can take one; never throws.
// Returns the exit status: 2 for bad input, 3 for a run that failed.
int fail(const char* what, bool input, bool out_usable, const std::filesystem::path& out_dir,
         const std::string& scene_path, const sluice::RunCost& cost) noexcept {
  try {
    std::cerr << "sluice: error: " << what << "\n";
    if (out_usable) {
      sluice::write_run_summary(out_dir / "summary.json", input ? "invalid_input" : "failed",
                                scene_path, cost, {}, {{"error", what}});
    }
  } catch (const std::exception& e) {
    try {
      std::cerr << "sluice: error: and no summary.json: " << e.what() << "\n";
    } catch (...) {
    }
  } catch (...) {
  }
  return input ? 2 : 3;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Sluice: incompressible SPH with unified semi-analytical walls"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("sluice ") + sluice::kVersion + " (" + SLUICE_CXX_COMPILER + ", " +
                                        SLUICE_BUILD_TYPE + ")");

  auto* version = app.add_subcommand("version", "print the version and build");
  auto* keys = app.add_subcommand(
      "keys", "print every scene key with its type, default, range, unit and meaning");
  std::string keys_format = "md";
  keys->add_option("--format", keys_format, "md (a Markdown table) or json")
      ->check(CLI::IsMember({"md", "json"}));
  auto* operators = app.add_subcommand(
      "operators", "evaluate the USAW operators on a manufactured field (verification)");
  auto* run = app.add_subcommand("run", "run a flow scene to its end time");
  std::string scene_path;
  std::filesystem::path out_dir;
  std::vector<std::string> overrides;
  bool restart = false;
  bool force = false;
  for (auto* sub : {operators, run}) {
    sub->add_option("scene", scene_path, "scene file (TOML)")->required()->check(CLI::ExistingFile);
    sub->add_option("--out", out_dir, "output folder")->required();
    sub->add_option("--set", overrides, "override a scene key: key.path=value");
    sub->add_flag("--force", force, "run a scene whose resource estimate is over the budget");
  }
  bool dry_run = false;
  run->add_flag("--restart", restart, "continue from OUT/checkpoint.h5");
  run->add_flag("--dry-run", dry_run,
                "write the initial particles and the boundary as snapshot 0 and the resource "
                "estimate, then stop")
      ->excludes(run->get_option("--restart"));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int status = app.exit(e);  // prints the help or the usage error
    return status == 0 ? 0 : 2;      // a usage error is bad input
  }

  if (version->parsed()) {
    std::cout << "sluice " << sluice::kVersion << " (" << SLUICE_CXX_COMPILER << ", "
              << SLUICE_BUILD_TYPE << ")\n";
    return 0;
  }
  if (keys->parsed()) {
    std::cout << (keys_format == "json" ? sluice::scene_keys_json()
                                        : sluice::scene_keys_markdown());
    return 0;
  }
  const sluice::RunCost cost;
  bool out_usable = false;
  try {
    sluice::prepare_output_folder(out_dir);
    out_usable = true;
    const auto scene = sluice::read_scene(scene_path, overrides);
    sluice::check_resources(scene, force, std::cerr);
    if (operators->parsed()) {
      return sluice::run_operator_check(scene, out_dir);
    }
    if (!scene.flow) throw sluice::InputError(scene_path + ": key 'time' is missing (needed by `sluice run`)");
    if (dry_run) {
      const std::string estimate = sluice::describe(sluice::estimate_resources(scene));
      std::cout << estimate << "\n";
      std::ofstream(out_dir / "resource_estimate.txt") << estimate << "\n";
    }
    return sluice::run_flow_2d(
        scene, {out_dir, restart, static_cast<bool>(isatty(STDERR_FILENO)), dry_run});
  } catch (const std::exception& e) {
    return fail(e.what(), dynamic_cast<const sluice::InputError*>(&e) != nullptr, out_usable,
                out_dir, scene_path, cost);
  } catch (...) {
    return fail("unknown exception", false, out_usable, out_dir, scene_path, cost);
  }
}
