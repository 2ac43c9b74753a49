// Snapshots: the FieldSet helpers reject wrong sizes; each step gives one HDF5 file holding the
// field values (2-D vectors padded with a zero z column) and an XDMF index listing every step
// with its time; a resumed writer keeps the earlier steps and drops the abandoned later ones.
#include "snapshot_writer.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "field_set.hpp"

namespace sluice {
namespace {

namespace fs = std::filesystem;

std::string thrown_by(auto&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SnapshotFieldSet, HelpersAcceptMatchingSizes) {
  FieldSet s;
  s.n_points = 3;
  s.add_scalar_field("pressure", std::vector<double>{1, 2, 3});
  s.add_vector_field("velocity", std::vector<double>{1, 2, 3, 4, 5, 6});
  s.add_integer_field("kind", std::vector<std::int32_t>{0, 1, 2});
  EXPECT_EQ(s.components.at("pressure"), 1);
  EXPECT_EQ(s.components.at("velocity"), 2);
  EXPECT_EQ(s.real.at("velocity")[5], 6.0);
  EXPECT_EQ(s.integer.at("kind")[2], 2);
  EXPECT_NO_THROW(check_field_set(s));
}

TEST(SnapshotFieldSet, HelpersRejectWrongSizesNamingTheField) {
  FieldSet s;
  s.n_points = 3;
  EXPECT_NE(thrown_by([&] {
              s.add_scalar_field("pressure", std::vector<double>{1, 2});
            }).find("'pressure'"),
            std::string::npos);
  EXPECT_NE(thrown_by([&] {
              s.add_vector_field("velocity", std::vector<double>{1, 2, 3});
            }).find("'velocity'"),
            std::string::npos);
  EXPECT_NE(
      thrown_by([&] { s.add_integer_field("kind", std::vector<std::int32_t>(4)); }).find("'kind'"),
      std::string::npos);
  s.dimension = 3;
  EXPECT_NE(
      thrown_by([&] { s.add_vector_field("velocity", std::vector<double>(6)); }).find("expected 9"),
      std::string::npos);
  s.dimension = 4;
  EXPECT_THROW(s.add_vector_field("velocity", std::vector<double>(12)), std::invalid_argument);
  EXPECT_TRUE(s.real.empty());
  EXPECT_TRUE(s.integer.empty());
}

TEST(SnapshotFieldSet, NamesAreCheckedAndNotShared) {
  FieldSet s;
  s.n_points = 1;
  EXPECT_THROW(s.add_scalar_field("", std::vector<double>{1}), std::invalid_argument);
  EXPECT_THROW(s.add_scalar_field("a/b", std::vector<double>{1}), std::invalid_argument);
  s.add_integer_field("kind", std::vector<std::int32_t>{1});
  EXPECT_THROW(s.add_scalar_field("kind", std::vector<double>{1}), std::invalid_argument);
  s.add_scalar_field("pressure", std::vector<double>{1});
  EXPECT_THROW(s.add_integer_field("pressure", std::vector<std::int32_t>{1}),
               std::invalid_argument);
}

TEST(SnapshotFieldSet, CheckFindsEditsThatBypassTheHelpers) {
  FieldSet s;
  s.n_points = 2;
  s.add_vector_field("position", std::vector<double>{0, 0, 1, 1});
  s.real["position"].push_back(2.0);
  EXPECT_NE(thrown_by([&] { check_field_set(s); }).find("'position'"), std::string::npos);
  s.real["position"].pop_back();
  s.components["position"] = 3;
  EXPECT_NE(thrown_by([&] { check_field_set(s); }).find("3 components"), std::string::npos);
  s.components.erase("position");
  EXPECT_NE(thrown_by([&] { check_field_set(s); }).find("no entry in components"),
            std::string::npos);
}

class SnapshotWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("sluice_snapshot_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
};

// A 2-D set: points on a line, velocity (i, -i), pressure 0.5 i, kind i % 3.
FieldSet fields_2d(std::size_t n, double shift = 0.0) {
  FieldSet s;
  s.n_points = n;
  s.dimension = 2;
  std::vector<double> position, velocity, pressure;
  std::vector<std::int32_t> kind;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = static_cast<double>(i);
    position.insert(position.end(), {0.1 * x + shift, 1.0 - 0.1 * x});
    velocity.insert(velocity.end(), {x, -x});
    pressure.push_back(0.5 * x);
    kind.push_back(static_cast<std::int32_t>(i % 3));
  }
  s.add_vector_field("position", position);
  s.add_vector_field("velocity", velocity);
  s.add_scalar_field("pressure", pressure);
  s.add_integer_field("kind", kind);
  return s;
}

std::string text_of(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t count = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++count;
  return count;
}

// Reads one dataset with the HDF5 C API, as an outside tool would.
template <class T>
std::vector<T> read_dataset(const fs::path& file, const char* name, hid_t mem_type,
                            std::vector<hsize_t>& dims) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0) << file;
  const hid_t set = H5Dopen2(f, name, H5P_DEFAULT);
  EXPECT_GE(set, 0) << name;
  const hid_t space = H5Dget_space(set);
  dims.assign(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)), 0);
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  std::vector<T> values(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  EXPECT_GE(H5Dread(set, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0) << name;
  H5Sclose(space);
  H5Dclose(set);
  H5Fclose(f);
  return values;
}

template <class T>
T read_root_attribute(const fs::path& file, const char* name, hid_t mem_type) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t attr = H5Aopen(f, name, H5P_DEFAULT);
  T value{};
  EXPECT_GE(H5Aread(attr, mem_type, &value), 0) << name;
  H5Aclose(attr);
  H5Fclose(f);
  return value;
}

TEST_F(SnapshotWriterTest, TwoStepsGiveTwoFilesAndATemporalIndex) {
  SnapshotWriter writer(dir_);
  writer.write(fields_2d(5), 0.0, 0);
  writer.write(fields_2d(5, 0.25), 1.25, 40);

  EXPECT_TRUE(fs::is_regular_file(dir_ / "snapshots" / "snap_00000000.h5"));
  EXPECT_TRUE(fs::is_regular_file(dir_ / "snapshots" / "snap_00000040.h5"));
  EXPECT_FALSE(fs::exists(dir_ / "snapshots.xmf.tmp"));
  const std::string xmf = text_of(dir_ / "snapshots.xmf");
  EXPECT_EQ(xmf.rfind("<?xml", 0), 0u);
  EXPECT_NE(xmf.find("CollectionType=\"Temporal\""), std::string::npos);
  // the temporal collection of one spatial collection per step, each holding the particles
  EXPECT_EQ(count_of(xmf, "<Grid "), 5u);
  EXPECT_EQ(count_of(xmf, "CollectionType=\"Spatial\""), 2u);
  EXPECT_EQ(count_of(xmf, "GridType=\"Uniform\""), 2u);
  EXPECT_EQ(count_of(xmf, "</Grid>"), 5u);
  EXPECT_NE(xmf.find("<Time Value=\"0\"/>"), std::string::npos);
  EXPECT_NE(xmf.find("<Time Value=\"1.25\"/>"), std::string::npos);
  EXPECT_LT(xmf.find("<Time Value=\"0\"/>"), xmf.find("<Time Value=\"1.25\"/>"));
  EXPECT_EQ(count_of(xmf, "snapshots/snap_00000000.h5:/"), 5u);  // topology, geometry, 3 fields
  EXPECT_EQ(count_of(xmf, "snapshots/snap_00000040.h5:/"), 5u);
  EXPECT_EQ(count_of(xmf, "TopologyType=\"Polyvertex\" NumberOfElements=\"5\""), 2u);
  EXPECT_EQ(count_of(xmf, "GeometryType=\"XYZ\""), 2u);
  EXPECT_NE(xmf.find("<Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">"),
            std::string::npos);
  EXPECT_NE(xmf.find("<Attribute Name=\"pressure\" AttributeType=\"Scalar\" Center=\"Node\">"),
            std::string::npos);
  EXPECT_NE(xmf.find("Dimensions=\"5\" NumberType=\"Int\" Precision=\"4\" Format=\"HDF\">"
                     "snapshots/snap_00000040.h5:/kind<"),
            std::string::npos);
  EXPECT_NE(xmf.find("Dimensions=\"5 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">"
                     "snapshots/snap_00000040.h5:/velocity<"),
            std::string::npos);
  EXPECT_EQ(xmf.find("Name=\"position\""), std::string::npos);  // geometry, not an attribute
  EXPECT_EQ(count_of(xmf, "<Attribute "), count_of(xmf, "</Attribute>"));
  EXPECT_EQ(writer.records().size(), 2u);
}

TEST_F(SnapshotWriterTest, SnapshotHoldsTheFieldValues) {
  const FieldSet fields = fields_2d(4);
  SnapshotWriter(dir_).write(fields, 0.125, 7);
  const fs::path file = dir_ / "snapshots" / "snap_00000007.h5";

  EXPECT_EQ(read_root_attribute<double>(file, "time", H5T_NATIVE_DOUBLE), 0.125);
  EXPECT_EQ(read_root_attribute<std::int64_t>(file, "step", H5T_NATIVE_INT64), 7);
  EXPECT_EQ(read_root_attribute<std::int32_t>(file, "dimension", H5T_NATIVE_INT32), 2);
  EXPECT_EQ(read_root_attribute<std::int64_t>(file, "n_points", H5T_NATIVE_INT64), 4);

  std::vector<hsize_t> dims;
  for (const char* name : {"position", "velocity"}) {
    const auto values = read_dataset<double>(file, name, H5T_NATIVE_DOUBLE, dims);
    ASSERT_EQ(dims, (std::vector<hsize_t>{4, 3})) << name;
    const auto& original = fields.real.at(name);
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_EQ(values[3 * i], original[2 * i]) << name << i;
      EXPECT_EQ(values[3 * i + 1], original[2 * i + 1]) << name << i;
      EXPECT_EQ(values[3 * i + 2], 0.0) << name << i;
    }
  }
  EXPECT_EQ(read_dataset<double>(file, "pressure", H5T_NATIVE_DOUBLE, dims),
            fields.real.at("pressure"));
  EXPECT_EQ(dims, (std::vector<hsize_t>{4}));
  EXPECT_EQ(read_dataset<std::int32_t>(file, "kind", H5T_NATIVE_INT32, dims),
            fields.integer.at("kind"));
  EXPECT_EQ(read_dataset<std::int32_t>(file, "connectivity", H5T_NATIVE_INT32, dims),
            (std::vector<std::int32_t>{0, 1, 2, 3}));
}

TEST_F(SnapshotWriterTest, ThreeDimensionalVectorsAreStoredAsGiven) {
  FieldSet s;
  s.n_points = 2;
  s.dimension = 3;
  const std::vector<double> position = {1, 2, 3, 4, 5, 6};
  s.add_vector_field("position", position);
  SnapshotWriter(dir_).write(s, 2.0, 3);
  std::vector<hsize_t> dims;
  EXPECT_EQ(read_dataset<double>(dir_ / "snapshots" / "snap_00000003.h5", "position",
                                 H5T_NATIVE_DOUBLE, dims),
            position);
  EXPECT_EQ(dims, (std::vector<hsize_t>{2, 3}));
}

TEST_F(SnapshotWriterTest, RejectsMissingPositionAndReservedNames) {
  SnapshotWriter writer(dir_);
  FieldSet no_position;
  no_position.n_points = 1;
  no_position.add_scalar_field("pressure", std::vector<double>{1});
  EXPECT_NE(thrown_by([&] { writer.write(no_position, 0.0, 0); }).find("'position'"),
            std::string::npos);

  FieldSet scalar_position;
  scalar_position.n_points = 1;
  scalar_position.add_scalar_field("position", std::vector<double>{1});
  EXPECT_THROW(writer.write(scalar_position, 0.0, 0), std::invalid_argument);

  FieldSet reserved = fields_2d(2);
  reserved.add_integer_field("connectivity", std::vector<std::int32_t>{0, 1});
  EXPECT_THROW(writer.write(reserved, 0.0, 0), std::invalid_argument);
  EXPECT_THROW(writer.write(fields_2d(2), 0.0, -1), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir_ / "snapshots.xmf"));
}

// A resumed run opens a new writer on the same directory: the index keeps the steps before the
// restart and loses those of the interrupted run after it.
TEST_F(SnapshotWriterTest, ResumedWriterKeepsEarlierSnapshots) {
  {
    SnapshotWriter first(dir_);
    first.write(fields_2d(3), 0.0, 0);
    first.write(fields_2d(3), 0.5, 10);
    first.write(fields_2d(3), 1.0, 20);
  }
  std::ofstream(dir_ / "snapshots" / "snap_00000030.h5") << "not HDF5";  // ignored
  SnapshotWriter resumed(dir_);
  ASSERT_EQ(resumed.records().size(), 3u);
  EXPECT_EQ(resumed.records().at(10).time, 0.5);
  EXPECT_EQ(resumed.records().at(10).fields.size(), 4u);  // kind, position, pressure, velocity

  resumed.write(fields_2d(3), 0.75, 15);
  const std::string xmf = text_of(dir_ / "snapshots.xmf");
  EXPECT_EQ(count_of(xmf, "GridType=\"Uniform\""), 3u);
  EXPECT_NE(xmf.find("snap_00000000.h5"), std::string::npos);
  EXPECT_NE(xmf.find("snap_00000010.h5"), std::string::npos);
  EXPECT_NE(xmf.find("snap_00000015.h5"), std::string::npos);
  EXPECT_EQ(xmf.find("snap_00000020.h5"), std::string::npos);
  EXPECT_EQ(xmf.find("snap_00000030.h5"), std::string::npos);
  EXPECT_NE(xmf.find("<Attribute Name=\"kind\""), std::string::npos);
}

TEST_F(SnapshotWriterTest, UnusableDirectoryIsNamed) {
  fs::create_directories(dir_);
  std::ofstream(dir_ / "file") << "in the way";
  try {
    SnapshotWriter writer(dir_ / "file");
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find((dir_ / "file").string()), std::string::npos) << e.what();
  }
}

TEST_F(SnapshotWriterTest, FieldNamesAreEscapedInTheIndex) {
  FieldSet s = fields_2d(2);
  s.add_scalar_field("a<b&c\"", std::vector<double>{1, 2});
  SnapshotWriter(dir_).write(s, 0.0, 0);
  const std::string xmf = text_of(dir_ / "snapshots.xmf");
  EXPECT_NE(xmf.find("Name=\"a&lt;b&amp;c&quot;\""), std::string::npos);
  EXPECT_EQ(xmf.find("a<b"), std::string::npos);
}

std::string units_attribute(const fs::path& file, const char* dataset) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t set = H5Dopen2(f, dataset, H5P_DEFAULT);
  const hid_t attr = H5Aopen(set, "units", H5P_DEFAULT);
  std::string value;
  if (attr >= 0) {
    const hid_t type = H5Aget_type(attr);
    std::vector<char> text(H5Tget_size(type) + 1, '\0');
    H5Aread(attr, type, text.data());
    value = text.data();
    H5Tclose(type);
    H5Aclose(attr);
  }
  H5Dclose(set);
  H5Fclose(f);
  return value;
}

TEST_F(SnapshotWriterTest, UnitsAreDatasetAttributesAndIndexInformation) {
  FieldSet fields = fields_2d(3);
  fields.units = {{"position", "m"}, {"velocity", "m/s"}, {"pressure", "Pa"}};
  SnapshotWriter(dir_).write(fields, 0.5, 2);
  const fs::path file = dir_ / "snapshots" / "snap_00000002.h5";
  EXPECT_EQ(units_attribute(file, "position"), "m");
  EXPECT_EQ(units_attribute(file, "velocity"), "m/s");
  EXPECT_EQ(units_attribute(file, "pressure"), "Pa");
  EXPECT_EQ(units_attribute(file, "kind"), "");  // none given
  const std::string xmf = text_of(dir_ / "snapshots.xmf");
  EXPECT_NE(xmf.find("<Attribute Name=\"pressure\" AttributeType=\"Scalar\" Center=\"Node\">\n"
                     "          <Information Name=\"units\" Value=\"Pa\"/>"),
            std::string::npos);
  EXPECT_EQ(count_of(xmf, "<Information Name=\"units\""), 2u);  // velocity, pressure
  // a resumed writer reads the units back from the file and keeps them in the index
  SnapshotWriter resumed(dir_);
  resumed.write(fields_2d(3), 1.0, 4);
  EXPECT_EQ(count_of(text_of(dir_ / "snapshots.xmf"), "Value=\"m/s\""), 1u);
}

TEST_F(SnapshotWriterTest, BoundaryIsAPolylineGridInEveryStep) {
  SnapshotWriter writer(dir_);
  SnapshotWriter::Boundary b;
  b.vertex = {0.0, 0.0, 1.0, 0.0, 1.0, 1.0};
  b.segment_vertices = {0, 1, 1, 2};
  b.kind = {1, 3};
  b.polyline = {0, 1};
  writer.write_boundary(b);
  writer.write(fields_2d(2), 0.0, 0);
  const fs::path file = dir_ / "snapshots" / "boundary.h5";
  std::vector<hsize_t> dims;
  const auto position = read_dataset<double>(file, "position", H5T_NATIVE_DOUBLE, dims);
  EXPECT_EQ(dims, (std::vector<hsize_t>{3, 3}));
  EXPECT_EQ(position, (std::vector<double>{0, 0, 0, 1, 0, 0, 1, 1, 0}));
  EXPECT_EQ(read_dataset<std::int32_t>(file, "segments", H5T_NATIVE_INT32, dims),
            b.segment_vertices);
  EXPECT_EQ(dims, (std::vector<hsize_t>{2, 2}));
  EXPECT_EQ(read_dataset<std::int32_t>(file, "kind", H5T_NATIVE_INT32, dims), b.kind);
  EXPECT_EQ(units_attribute(file, "position"), "m");
  const std::string xmf = text_of(dir_ / "snapshots.xmf");
  EXPECT_NE(xmf.find("<Grid Name=\"boundary\" GridType=\"Uniform\">"), std::string::npos);
  EXPECT_NE(xmf.find("TopologyType=\"Polyline\" NumberOfElements=\"2\" NodesPerElement=\"2\""),
            std::string::npos);
  EXPECT_NE(xmf.find("Dimensions=\"2 2\" NumberType=\"Int\" Precision=\"4\" Format=\"HDF\">"
                     "snapshots/boundary.h5:/segments<"),
            std::string::npos);
  EXPECT_NE(xmf.find("<Attribute Name=\"kind\" AttributeType=\"Scalar\" Center=\"Cell\">"),
            std::string::npos);
  // inside each step's spatial collection, after its particles (ParaView's XDMF3 readers read
  // only a domain's first grid: beside the time series the boundary was not shown)
  EXPECT_LT(xmf.find("CollectionType=\"Spatial\""), xmf.find("Name=\"particles\""));
  EXPECT_LT(xmf.find("Name=\"particles\""), xmf.find("Name=\"boundary\""));
  writer.write(fields_2d(2), 0.5, 10);
  EXPECT_EQ(count_of(text_of(dir_ / "snapshots.xmf"), "<Grid Name=\"boundary\""), 2u);
  b.kind.pop_back();
  EXPECT_THROW(writer.write_boundary(b), std::invalid_argument);
}

}  // namespace
}  // namespace sluice
