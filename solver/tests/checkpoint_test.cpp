// Checkpoints: every value survives the round trip bit for bit (random bit patterns, denormals,
// signed zeros, integer extremes), a rewrite replaces the file atomically, and every kind of bad
// file gives an error that names the file and the item.
#include "checkpoint.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace sluice {
namespace {

namespace fs = std::filesystem;

class Checkpoint : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("sluice_checkpoint_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
};

// Doubles drawn as random bit patterns cover every exponent, sign and mantissa; NaNs are left
// out because a NaN never compares equal, and the special values are added by hand.
std::vector<double> random_doubles(std::size_t count, std::mt19937_64& rng) {
  std::vector<double> values;
  while (values.size() < count) {
    const double x = std::bit_cast<double>(rng());
    if (!std::isnan(x)) values.push_back(x);
  }
  const double specials[] = {0.0,
                             -0.0,
                             std::numeric_limits<double>::denorm_min(),
                             -std::numeric_limits<double>::denorm_min(),
                             std::numeric_limits<double>::min() / 3.0,
                             std::bit_cast<double>(std::uint64_t{0x000fffffffffffff}),
                             std::numeric_limits<double>::max(),
                             std::numeric_limits<double>::lowest(),
                             std::numeric_limits<double>::infinity(),
                             0.1};
  for (std::size_t i = 0; i < std::size(specials) && i < count; ++i) values[i] = specials[i];
  return values;
}

FieldSet random_state(std::size_t n_points, int dimension, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  FieldSet s;
  s.n_points = n_points;
  s.dimension = dimension;
  s.add_vector_field("position", random_doubles(n_points * dimension, rng));
  s.add_vector_field("velocity", random_doubles(n_points * dimension, rng));
  s.add_scalar_field("pressure", random_doubles(n_points, rng));
  s.add_scalar_field("volume", random_doubles(n_points, rng));
  std::vector<std::int32_t> kind(n_points);
  for (std::size_t i = 0; i < n_points; ++i) kind[i] = static_cast<std::int32_t>(rng());
  if (n_points >= 2) {
    kind[0] = std::numeric_limits<std::int32_t>::min();
    kind[1] = std::numeric_limits<std::int32_t>::max();
  }
  s.add_integer_field("kind", kind);
  s.add_integer_field("id", std::vector<std::int32_t>(n_points, 7));
  s.scalars["time"] = 0.1 + 0.2;
  s.scalars["dt"] = std::numeric_limits<double>::denorm_min();
  s.scalars["negative_zero"] = -0.0;
  s.counters["step"] = 123456789012345;
  s.counters["min"] = std::numeric_limits<std::int64_t>::min();
  s.counters["max"] = std::numeric_limits<std::int64_t>::max();
  return s;
}

void expect_bit_identical(const FieldSet& a, const FieldSet& b) {
  EXPECT_EQ(a.n_points, b.n_points);
  EXPECT_EQ(a.dimension, b.dimension);
  EXPECT_EQ(a.components, b.components);
  EXPECT_EQ(a.integer, b.integer);
  EXPECT_EQ(a.counters, b.counters);
  ASSERT_EQ(a.real.size(), b.real.size());
  for (const auto& [name, values] : a.real) {
    ASSERT_TRUE(b.real.contains(name)) << name;
    const auto& read = b.real.at(name);
    ASSERT_EQ(values.size(), read.size()) << name;
    if (!values.empty()) {  // memcmp takes no null pointer, even for 0 bytes
      EXPECT_EQ(std::memcmp(values.data(), read.data(), values.size() * sizeof(double)), 0) << name;
    }
    for (std::size_t i = 0; i < values.size(); ++i) EXPECT_EQ(values[i], read[i]) << name << i;
  }
  ASSERT_EQ(a.scalars.size(), b.scalars.size());
  for (const auto& [name, value] : a.scalars) {
    ASSERT_TRUE(b.scalars.contains(name)) << name;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(value), std::bit_cast<std::uint64_t>(b.scalars.at(name)))
        << name;
  }
}

std::string read_error(const fs::path& file) {
  try {
    read_checkpoint(file);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST_F(Checkpoint, RoundTripIsBitExactIn2D) {
  const FieldSet state = random_state(1000, 2, 1);
  const fs::path file = dir_ / "state.h5";
  write_checkpoint(file, state);
  expect_bit_identical(state, read_checkpoint(file));
}

TEST_F(Checkpoint, RoundTripIsBitExactIn3D) {
  const FieldSet state = random_state(333, 3, 2);
  const fs::path file = dir_ / "state.h5";
  write_checkpoint(file, state);
  const FieldSet read = read_checkpoint(file);
  EXPECT_EQ(read.components.at("velocity"), 3);
  expect_bit_identical(state, read);
}

TEST_F(Checkpoint, RoundTripOfAnEmptyState) {
  FieldSet state;
  state.n_points = 0;
  state.add_vector_field("position", {});
  state.add_integer_field("kind", {});
  const fs::path file = dir_ / "empty.h5";
  write_checkpoint(file, state);
  expect_bit_identical(state, read_checkpoint(file));
}

TEST_F(Checkpoint, RewriteReplacesTheFileAndLeavesNoTemporary) {
  const fs::path file = dir_ / "state.h5";
  write_checkpoint(file, random_state(10, 2, 3));
  const FieldSet second = random_state(20, 2, 4);
  write_checkpoint(file, second);
  expect_bit_identical(second, read_checkpoint(file));
  EXPECT_FALSE(fs::exists(dir_ / "state.h5.tmp"));
}

// The new file is built beside the old one; a failure on the way leaves the old one whole.
TEST_F(Checkpoint, FailedWriteKeepsThePreviousCheckpoint) {
  const fs::path file = dir_ / "state.h5";
  const FieldSet first = random_state(10, 2, 5);
  write_checkpoint(file, first);
  fs::create_directory(dir_ / "state.h5.tmp");  // H5Fcreate on the temporary path now fails
  try {
    write_checkpoint(file, random_state(20, 2, 6));
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
  expect_bit_identical(first, read_checkpoint(file));
}

TEST_F(Checkpoint, InconsistentStateIsRejectedBeforeWriting) {
  FieldSet state = random_state(10, 2, 7);
  state.real["pressure"].pop_back();
  const fs::path file = dir_ / "state.h5";
  EXPECT_THROW(write_checkpoint(file, state), std::invalid_argument);
  EXPECT_FALSE(fs::exists(file));
  EXPECT_FALSE(fs::exists(dir_ / "state.h5.tmp"));
}

TEST_F(Checkpoint, MissingFileNamesTheFile) {
  const fs::path file = dir_ / "nowhere.h5";
  const std::string error = read_error(file);
  EXPECT_NE(error.find(file.string()), std::string::npos) << error;
  EXPECT_NE(error.find("no such file"), std::string::npos) << error;
}

TEST_F(Checkpoint, TextFileIsNotHdf5) {
  const fs::path file = dir_ / "notes.h5";
  std::ofstream(file) << "not a checkpoint\n";
  const std::string error = read_error(file);
  EXPECT_NE(error.find(file.string()), std::string::npos) << error;
  EXPECT_NE(error.find("not an HDF5 file"), std::string::npos) << error;
}

TEST_F(Checkpoint, TruncatedFileIsReported) {
  const fs::path file = dir_ / "state.h5";
  write_checkpoint(file, random_state(1000, 2, 8));
  const auto size = fs::file_size(file);
  for (const auto keep : {size / 2, size - 1, std::uintmax_t{4}}) {
    const fs::path cut = dir_ / ("cut_" + std::to_string(keep) + ".h5");
    fs::copy_file(file, cut);
    fs::resize_file(cut, keep);
    const std::string error = read_error(cut);
    EXPECT_NE(error.find(cut.string()), std::string::npos) << error;
    EXPECT_TRUE(error.find("truncated") != std::string::npos ||
                error.find("not an HDF5 file") != std::string::npos)
        << error;
  }
}

// Builds a file by hand with the HDF5 C API, to feed the reader what the writer never writes.
class HandMade {
 public:
  HandMade(const fs::path& file, std::uint64_t n_points, std::int32_t dimension,
           std::uint64_t checksum = 0)
      : path_(file), file_(create_with_user_block(file)) {
    const std::string format = "sluice checkpoint";
    const hid_t text = H5Tcopy(H5T_C_S1);
    H5Tset_size(text, format.size() + 1);
    attribute("format", text, format.c_str());
    H5Tclose(text);
    const std::int32_t version = 3;
    attribute("format_version", H5T_NATIVE_INT32, &version);
    attribute("n_points", H5T_NATIVE_UINT64, &n_points);
    attribute("dimension", H5T_NATIVE_INT32, &dimension);
    attribute("checksum", H5T_NATIVE_UINT64, &checksum);
    for (const char* group : {"real", "integer", "scalars", "counters"}) {
      H5Gclose(H5Gcreate2(file_, group, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    }
  }
  ~HandMade() {
    H5Fclose(file_);
    seal_checkpoint(path_);
  }

  void dataset(const std::string& path, hid_t type, std::vector<hsize_t> dims) {
    const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
    H5Dclose(H5Dcreate2(file_, path.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    H5Sclose(space);
  }
  void remove(const char* name) { H5Ldelete(file_, name, H5P_DEFAULT); }

 private:
  void attribute(const char* name, hid_t type, const void* value) {
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t attr = H5Acreate2(file_, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(attr, type, value);
    H5Aclose(attr);
    H5Sclose(space);
  }

  static hid_t create_with_user_block(const fs::path& file) {
    const hid_t create = H5Pcreate(H5P_FILE_CREATE);
    H5Pset_userblock(create, kSealBytes);
    const hid_t id = H5Fcreate(file.c_str(), H5F_ACC_TRUNC, create, H5P_DEFAULT);
    H5Pclose(create);
    return id;
  }

  fs::path path_;
  hid_t file_;
};

TEST_F(Checkpoint, HandMadeValidFileReads) {
  const fs::path file = dir_ / "hand.h5";
  FieldSet expected;  // what the file holds: HDF5 fills a dataset never written with zeros
  expected.n_points = 4;
  expected.add_vector_field("velocity", std::vector<double>(8, 0.0));
  {
    HandMade h(file, 4, 2, checkpoint_checksum(expected));
    h.dataset("real/velocity", H5T_IEEE_F64LE, {4, 2});
  }
  const FieldSet s = read_checkpoint(file);
  EXPECT_EQ(s.n_points, 4u);
  EXPECT_EQ(s.components.at("velocity"), 2);
  EXPECT_EQ(s.real.at("velocity").size(), 8u);
}

TEST_F(Checkpoint, IllFormedItemsAreNamed) {
  struct Case {
    const char* label;
    void (*build)(HandMade&);
    const char* expected;
  };
  const Case cases[] = {
      {"short real field",
       [](HandMade& h) {
         h.dataset("real/velocity", H5T_IEEE_F64LE, {3, 2});
       },
       "real/velocity: shape [3, 2]"},
      {"wrong component count",
       [](HandMade& h) {
         h.dataset("real/velocity", H5T_IEEE_F64LE, {4, 5});
       },
       "real/velocity: shape [4, 5]"},
      {"single precision",
       [](HandMade& h) {
         h.dataset("real/pressure", H5T_IEEE_F32LE, {4, 1});
       },
       "real/pressure: is not stored as 64-bit floating point"},
      {"long integer field", [](HandMade& h) { h.dataset("integer/kind", H5T_STD_I32LE, {5}); },
       "integer/kind: shape [5]"},
      {"64-bit integer field", [](HandMade& h) { h.dataset("integer/kind", H5T_STD_I64LE, {4}); },
       "integer/kind: is not stored as a 32-bit signed integer"},
      {"array scalar", [](HandMade& h) { h.dataset("scalars/time", H5T_IEEE_F64LE, {2}); },
       "scalars/time: shape [2]"},
      {"missing group", [](HandMade& h) { h.remove("counters"); }, "group counters: missing"},
      {"missing real group", [](HandMade& h) { h.remove("real"); }, "group real: missing"},
  };
  for (const Case& c : cases) {
    const fs::path file = dir_ / "bad.h5";
    {
      HandMade h(file, 4, 2);
      c.build(h);
    }
    const std::string error = read_error(file);
    EXPECT_NE(error.find(file.string()), std::string::npos) << c.label << ": " << error;
    EXPECT_NE(error.find(c.expected), std::string::npos) << c.label << ": " << error;
  }
}

TEST_F(Checkpoint, MissingOrWrongHeaderIsNamed) {
  const fs::path file = dir_ / "plain.h5";
  H5Fclose(H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  EXPECT_NE(read_error(file).find("has no checkpoint seal"), std::string::npos) << read_error(file);
  {
    const hid_t create = H5Pcreate(H5P_FILE_CREATE);
    H5Pset_userblock(create, kSealBytes);
    H5Fclose(H5Fcreate(file.c_str(), H5F_ACC_TRUNC, create, H5P_DEFAULT));
    H5Pclose(create);
    seal_checkpoint(file);
  }
  EXPECT_NE(read_error(file).find("attribute format: missing"), std::string::npos)
      << read_error(file);
  { HandMade h(file, 4, 7); }
  EXPECT_NE(read_error(file).find("attribute dimension: 7 is neither 2 nor 3"), std::string::npos)
      << read_error(file);
}

// A flipped byte anywhere in the file is reported, by the seal, before HDF5 parses it (a damaged
// object header made HDF5 read past its buffers), and never resumes with a different state.
TEST_F(Checkpoint, AFlippedByteIsReportedOrHarmless) {
  const fs::path file = dir_ / "state.h5";
  const FieldSet written = random_state(40, 2, 11);
  write_checkpoint(file, written);
  std::ifstream in(file, std::ios::binary);
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
  int n_reported = 0, n_harmless = 0;
  const fs::path damaged = dir_ / "damaged.h5";
  for (std::size_t at = 0; at < bytes.size(); at += 5) {
    std::vector<char> copy = bytes;
    copy[at] = static_cast<char>(copy[at] ^ 0x5a);
    std::ofstream(damaged, std::ios::binary | std::ios::trunc)
        .write(copy.data(), static_cast<std::streamsize>(copy.size()));
    try {
      const FieldSet read = read_checkpoint(damaged);
      expect_bit_identical(written, read);
      if (::testing::Test::HasFailure()) FAIL() << "byte " << at << " changed the state silently";
      // Only the user block's bytes after the seal are neither sealed nor read by anyone.
      EXPECT_TRUE(at >= 41 && at < kSealBytes) << "byte " << at << " flipped unnoticed";
      ++n_harmless;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(damaged.string()), std::string::npos) << e.what();
      ++n_reported;
    }
  }
  EXPECT_GT(n_reported, 1000);
}

TEST_F(Checkpoint, ChangedValueIsCaughtByTheChecksum) {
  FieldSet state = random_state(10, 2, 5);
  const std::uint64_t before = checkpoint_checksum(state);
  state.real.at("pressure")[3] = std::nextafter(state.real.at("pressure")[3], 1e300);
  EXPECT_NE(checkpoint_checksum(state), before);
  state = random_state(10, 2, 5);
  state.counters.at("step") += 1;
  EXPECT_NE(checkpoint_checksum(state), before);
}

}  // namespace
}  // namespace sluice
