// Checkpoint validation on restart: a checkpoint of this scene passes; one of another scene, or
// with any value damaged, is refused naming what differs (it overflowed the heap, segfaulted,
// aborted or resumed silently before).
#include "restart_check_2d.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>

#include "checkpoint.hpp"
#include "flow_run_2d.hpp"
#include "input_error.hpp"
#include "scene.hpp"
#include "test_scenes.hpp"

namespace sluice {
namespace {

namespace fs = std::filesystem;

// The periodic Poiseuille channel of test_scenes.hpp, run to t = 0.2 (later overrides win).
std::vector<std::string> short_channel(std::vector<std::string> overrides = {}) {
  overrides.insert(overrides.begin(), {"time.end=0.2", "output.interval=0.1"});
  return overrides;
}

class RestartCheck : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // one folder per process: CTest runs the tests of this suite in parallel processes
    dir_ = fs::temp_directory_path() / ("sluice_test_restart_check_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    ASSERT_EQ(run_flow_2d(parse_scene(kChannel, "channel.toml", short_channel()), {dir_}), 0);
  }

  // The message check_restart_state_2d gives for the checkpoint as changed by damage, against
  // the scene with overrides; "" when it passes.
  static std::string error_of(const std::function<void(FieldSet&)>& damage,
                              const std::vector<std::string>& overrides = {}) {
    FieldSet state = read_checkpoint(dir_ / "checkpoint.h5");
    damage(state);
    const Scene scene = parse_scene(kChannel, "channel.toml", short_channel(overrides));
    const auto mesh = build_boundary_mesh_2d(scene.boundaries, scene.numerics.dr, scene.source,
                                             scene.periodicity);
    try {
      check_restart_state_2d(state, scene, mesh, "cp.h5");
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }

  static int first_of_kind(const FieldSet& state, int kind) {
    const auto& k = state.integer.at("kind");
    return static_cast<int>(std::find(k.begin(), k.end(), kind) - k.begin());
  }

  static fs::path dir_;
};

fs::path RestartCheck::dir_;

#define EXPECT_CONTAINS(text, part) \
  EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

TEST_F(RestartCheck, ACheckpointOfThisSceneResumesAndMayRunOn) {
  EXPECT_EQ(error_of([](FieldSet&) {}), "");
  EXPECT_EQ(
      error_of([](FieldSet&) {}, {"time.end=1.0", "output.interval=0.05", "title=\"longer\""}), "");
}

TEST_F(RestartCheck, ACheckpointOfAnotherSceneIsRefusedNamingTheTables) {
  EXPECT_CONTAINS(error_of([](FieldSet&) {}, {"numerics.dr=0.05"}),
                  "written by another scene: 'numerics' differ");
  EXPECT_CONTAINS(error_of([](FieldSet&) {},
                           {"periodic.x=[0.0, 0.6]", "boundary.0.points=[[0.0, 0.0], [0.6, 0.0]]",
                            "boundary.1.points=[[0.6, 1.0], [0.0, 1.0]]"}),
                  "'boundary, periodic' differ");
  EXPECT_CONTAINS(error_of([](FieldSet&) {}, {"boundary.1.points=[[0.5, 1.1], [0.0, 1.1]]"}),
                  "'boundary' differ");
  EXPECT_CONTAINS(error_of([](FieldSet&) {}, {"fluid_properties.nu=0.2", "time.cfl=0.1"}),
                  "'fluid_properties, time' differ");
  EXPECT_CONTAINS(error_of([](FieldSet& s) { s.counters.erase(fingerprint_counter("numerics")); }),
                  "no fingerprint of 'numerics'");
}

TEST_F(RestartCheck, DamagedValuesAreRefusedNamingTheItem) {
  EXPECT_CONTAINS(error_of([](FieldSet& s) { s.integer.at("kind")[3] = 99; }),
                  "particle 3: kind = 99 is neither free (0) nor vertex (1)");
  EXPECT_CONTAINS(
      error_of([](FieldSet& s) { s.integer.at("vertex_id")[first_of_kind(s, 1)] = 1000000; }),
      "vertex_id 1000000 is outside [0, ");
  EXPECT_CONTAINS(
      error_of([](FieldSet& s) { s.integer.at("vertex_id")[first_of_kind(s, 1)] = -7; }),
      "vertex_id -7 is outside");
  EXPECT_CONTAINS(error_of([](FieldSet& s) { s.integer.at("vertex_id")[first_of_kind(s, 0)] = 0; }),
                  "is free but has vertex_id 0");
  EXPECT_CONTAINS(error_of([](FieldSet& s) {
                    const int a = first_of_kind(s, 1);
                    auto& id = s.integer.at("vertex_id");
                    for (std::size_t b = a + 1; b < id.size(); ++b) {
                      if (s.integer.at("kind")[b] == 1) {
                        id[b] = id[a];
                        break;
                      }
                    }
                  }),
                  "is also that of particle");
  EXPECT_CONTAINS(error_of([](FieldSet& s) { s.scalars.at("time") = std::nan(""); }),
                  "scalar 'time' = nan is not finite");
  EXPECT_CONTAINS(error_of([](FieldSet& s) { s.scalars.at("time") = 5.0; }),
                  "time 5 is past time.end = 0.2");
  EXPECT_CONTAINS(error_of([](FieldSet& s) { s.scalars.at("time") = -1.0; }),
                  "time -1 is negative");
  EXPECT_CONTAINS(error_of([](FieldSet& s) { s.counters.at("step") = -3; }),
                  "counter 'step' = -3 is negative");
  EXPECT_CONTAINS(error_of([](FieldSet& s) {
                    s.real.at("pressure")[5] = std::numeric_limits<double>::infinity();
                  }),
                  "particle 5: pressure inf is not finite");
  EXPECT_CONTAINS(error_of([](FieldSet& s) { s.real.at("velocity")[1] = std::nan(""); }),
                  "particle 0: velocity");
  EXPECT_CONTAINS(
      error_of([](FieldSet& s) { s.real.at("position")[2 * first_of_kind(s, 0) + 1] = 1e300; }),
      "lies outside the scene's box");
  EXPECT_CONTAINS(
      error_of([](FieldSet& s) { s.real.at("position")[2 * first_of_kind(s, 1)] += 0.01; }),
      "is not at its vertex");
  EXPECT_CONTAINS(error_of([](FieldSet& s) { s.real.at("volume")[first_of_kind(s, 0)] = 0.0; }),
                  "of a free particle must be positive");
  EXPECT_CONTAINS(error_of([](FieldSet& s) { s.integer.at("free_surface")[2] = 7; }),
                  "free_surface = 7");
  EXPECT_CONTAINS(
      error_of([](FieldSet& s) { s.real.erase("velocity"), s.components.erase("velocity"); }),
      "no field 'velocity'");
  EXPECT_CONTAINS(error_of([](FieldSet& s) { s.scalars.erase("next_output"); }),
                  "no scalar 'next_output'");
  EXPECT_CONTAINS(error_of([](FieldSet& s) {
                    // A vertex particle dropped: its vertex has none.
                    const int a = first_of_kind(s, 1);
                    s.integer.at("kind")[a] = 0;
                    s.integer.at("vertex_id")[a] = -1;
                  }),
                  "has no vertex particle");
  EXPECT_CONTAINS(error_of([](FieldSet& s) { s.integer.at("id")[4] = s.integer.at("id")[2]; }),
                  "is used twice");
  EXPECT_CONTAINS(error_of([](FieldSet& s) { s.integer.at("id")[1] = -5; }),
                  "particle id -5 is outside [0, next_id = ");
  EXPECT_CONTAINS(error_of([](FieldSet& s) { s.counters.at("next_id") = 3; }),
                  "is outside [0, next_id = 3)");
  EXPECT_CONTAINS(error_of([](FieldSet& s) { s.counters.erase("next_id"); }),
                  "no counter 'next_id'");
  EXPECT_CONTAINS(error_of([](FieldSet& s) { s.integer.erase("id"); }), "no integer field 'id'");
}

// End to end: a run resumed from a damaged file or another scene's checkpoint stops with an
// InputError (exit 2) before it computes anything.
TEST_F(RestartCheck, ARunRefusesADamagedOrForeignCheckpoint) {
  const fs::path dir = fs::temp_directory_path() / ("sluice_test_restart_damaged_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ifstream in(dir_ / "checkpoint.h5", std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // A flip in the stored velocities (found by their bytes) must break the seal.
  const FieldSet written = read_checkpoint(dir_ / "checkpoint.h5");
  const auto& velocity = written.real.at("velocity");
  const char* v = reinterpret_cast<const char*>(velocity.data());
  const auto at = std::search(bytes.begin(), bytes.end(), v, v + velocity.size() * sizeof(double));
  ASSERT_NE(at, bytes.end());
  at[8 * 7] = static_cast<char>(at[8 * 7] ^ 0x01);  // the lowest mantissa bit of velocity[7]
  std::ofstream(dir / "checkpoint.h5", std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  try {
    run_flow_2d(parse_scene(kChannel, "channel.toml", short_channel({"time.end=0.4"})), {dir, true});
    ADD_FAILURE() << "resumed from a damaged checkpoint";
  } catch (const InputError& e) {
    EXPECT_CONTAINS(e.what(), "its bytes do not match its seal");
  }
  fs::copy_file(dir_ / "checkpoint.h5", dir / "checkpoint.h5",
                fs::copy_options::overwrite_existing);
  EXPECT_THROW(
      run_flow_2d(parse_scene(kChannel, "channel.toml", short_channel({"time.end=0.4", "numerics.dr=0.05"})),
                  {dir, true}),
      InputError);
  EXPECT_EQ(run_flow_2d(parse_scene(kChannel, "channel.toml", short_channel({"time.end=0.3"})), {dir, true}), 0);
}

}  // namespace
}  // namespace sluice
