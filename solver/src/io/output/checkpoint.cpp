// Checkpoint writer and reader; see checkpoint.hpp. With snapshot_writer.cpp, the only files
// that know about HDF5.
#include "checkpoint.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "fnv1a.hpp"
#include "hdf5_support.hpp"

namespace sluice {
namespace {

using namespace hdf5;

namespace fs = std::filesystem;

constexpr const char* kFormat = "sluice checkpoint";
// 3: particle ids ("id", counter "next_id"); format 2 had none and is refused with a message
// (ids assigned afresh would differ from the uninterrupted run's).
constexpr std::int32_t kFormatVersion = 3;
// A file claiming more points is refused before its datasets are read (particle indices are int).
constexpr std::uint64_t kMaxPoints = 2147483647;
constexpr std::size_t kMaxStringBytes = 4096;

void write_string_attribute(hid_t loc, const char* name, const std::string& value,
                            const std::string& where) {
  const Hid type = checked(H5Tcopy(H5T_C_S1), H5Tclose, where);
  checked(H5Tset_size(type.get(), value.size() + 1), where);
  write_attribute(loc, name, type.get(), type.get(), value.c_str(), where);
}

// An empty dims writes a 0-D (single value) dataset.
void write_dataset(hid_t loc, const std::string& name, hid_t file_type, hid_t mem_type,
                   const std::vector<hsize_t>& dims, const void* data, std::size_t count,
                   const std::string& what) {
  const Hid space =
      checked(dims.empty() ? H5Screate(H5S_SCALAR)
                           : H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
              H5Sclose, what);
  const Hid set = checked(
      H5Dcreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      H5Dclose, what);
  // HDF5 rejects a null buffer even for an empty selection, and there is nothing to write.
  if (count > 0) checked(H5Dwrite(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), what);
}

Hid create_group(hid_t file, const char* name, const std::string& where) {
  return checked(H5Gcreate2(file, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                 where + ": cannot create group " + name);
}

void write_file(const fs::path& path, const FieldSet& state, const std::string& where) {
  const Hid create =
      checked(H5Pcreate(H5P_FILE_CREATE), H5Pclose, where + ": cannot create " + path.string());
  checked(H5Pset_userblock(create.get(), kSealBytes), where + ": cannot create " + path.string());
  Hid file = checked(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, create.get(), H5P_DEFAULT), H5Fclose,
                     where + ": cannot create " + path.string());
  {
    const std::uint64_t n_points = state.n_points;
    const std::int32_t dimension = state.dimension;
    write_string_attribute(file.get(), "format", kFormat, where);
    write_attribute(file.get(), "format_version", H5T_STD_I32LE, H5T_NATIVE_INT32, &kFormatVersion,
                    where);
    write_attribute(file.get(), "n_points", H5T_STD_U64LE, H5T_NATIVE_UINT64, &n_points, where);
    write_attribute(file.get(), "dimension", H5T_STD_I32LE, H5T_NATIVE_INT32, &dimension, where);
    const std::uint64_t checksum = checkpoint_checksum(state);
    write_attribute(file.get(), "checksum", H5T_STD_U64LE, H5T_NATIVE_UINT64, &checksum, where);

    const Hid real = create_group(file.get(), "real", where);
    for (const auto& [name, values] : state.real) {
      const hsize_t c = static_cast<hsize_t>(state.components.at(name));
      write_dataset(real.get(), name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n_points, c},
                    values.data(), values.size(), where + ": cannot write real/" + name);
    }
    const Hid integer = create_group(file.get(), "integer", where);
    for (const auto& [name, values] : state.integer) {
      write_dataset(integer.get(), name, H5T_STD_I32LE, H5T_NATIVE_INT32, {n_points}, values.data(),
                    values.size(), where + ": cannot write integer/" + name);
    }
    const Hid scalars = create_group(file.get(), "scalars", where);
    for (const auto& [name, value] : state.scalars) {
      write_dataset(scalars.get(), name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {}, &value, 1,
                    where + ": cannot write scalars/" + name);
    }
    const Hid counters = create_group(file.get(), "counters", where);
    for (const auto& [name, value] : state.counters) {
      write_dataset(counters.get(), name, H5T_STD_I64LE, H5T_NATIVE_INT64, {}, &value, 1,
                    where + ": cannot write counters/" + name);
    }
  }
  checked(file.close(), where + ": cannot finish writing " + path.string());
  seal_checkpoint(path);
}

// The seal's layout in the user block: kSealMagic, then the FNV-1a 64 and the length of the bytes
// after the user block, little-endian u64 each.
constexpr char kSealMagic[] = "sluice checkpoint seal 1";

std::vector<char> read_bytes(const fs::path& file, const std::string& where) {
  std::ifstream in(file, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.eof() && in.fail()) throw std::runtime_error(where + ": cannot read");
  return bytes;
}

// HDF5 looks for its signature at 0, 512, 1024, ... (after a user block); checked first so that
// a file of another kind gets its own message rather than "cannot open".
bool has_hdf5_signature(const fs::path& file) {
  constexpr std::array<char, 8> kSignature = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
  std::ifstream in(file, std::ios::binary);
  std::error_code ec;
  const auto size = fs::file_size(file, ec);
  if (!in || ec) return false;
  for (std::uintmax_t offset = 0; offset + kSignature.size() <= size;
       offset = offset == 0 ? 512 : 2 * offset) {
    std::array<char, 8> head{};
    in.seekg(static_cast<std::streamoff>(offset));
    if (!in.read(head.data(), head.size())) return false;
    if (head == kSignature) return true;
  }
  return false;
}

// Reading one checkpoint: every failure names the file and the item.
class Reader {
 public:
  explicit Reader(const fs::path& file) : where_("checkpoint " + file.string()) {}

  [[noreturn]] void fail(const std::string& item, const std::string& problem) const {
    throw std::runtime_error(where_ + ": " + item + ": " + problem);
  }

  Hid open_file(const fs::path& file) const {
    return checked(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
                   where_ + ": cannot open: truncated or corrupt HDF5 file");
  }

  Hid open_group(hid_t file, const char* name) const {
    if (H5Lexists(file, name, H5P_DEFAULT) <= 0) fail(std::string("group ") + name, "missing");
    const hid_t group = H5Gopen2(file, name, H5P_DEFAULT);
    if (group < 0) fail(std::string("group ") + name, "is not a group" + hdf5_detail());
    return Hid(group, H5Gclose);
  }

  std::vector<std::string> members(hid_t group, const std::string& item) const {
    H5G_info_t info{};
    if (H5Gget_info(group, &info) < 0) fail(item, "cannot list members" + hdf5_detail());
    std::vector<std::string> names;
    for (hsize_t i = 0; i < info.nlinks; ++i) {
      const ssize_t length =
          H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
      if (length < 0) fail(item, "cannot list members" + hdf5_detail());
      std::vector<char> name(static_cast<std::size_t>(length) + 1);
      H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size(),
                         H5P_DEFAULT);
      names.emplace_back(name.data());
    }
    return names;
  }

  // Opens a single-valued attribute of the given type class.
  Hid open_attribute(hid_t loc, const char* name, H5T_class_t type_class) const {
    const std::string item = std::string("attribute ") + name;
    if (H5Aexists(loc, name) <= 0) fail(item, "missing");
    Hid attr = checked(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose, where_ + ": " + item);
    const Hid type = checked(H5Aget_type(attr.get()), H5Tclose, where_ + ": " + item);
    const Hid space = checked(H5Aget_space(attr.get()), H5Sclose, where_ + ": " + item);
    if (H5Tget_class(type.get()) != type_class) fail(item, "has the wrong type");
    if (H5Sget_simple_extent_npoints(space.get()) != 1) fail(item, "is not a single value");
    return attr;
  }

  template <class T>
  T read_attribute(hid_t loc, const char* name, hid_t mem_type, H5T_class_t type_class) const {
    const Hid attr = open_attribute(loc, name, type_class);
    T value{};
    if (H5Aread(attr.get(), mem_type, &value) < 0) {
      fail(std::string("attribute ") + name, "cannot be read" + hdf5_detail());
    }
    return value;
  }

  std::string read_string_attribute(hid_t loc, const char* name) const {
    const std::string item = std::string("attribute ") + name;
    const Hid attr = open_attribute(loc, name, H5T_STRING);
    const Hid stored = checked(H5Aget_type(attr.get()), H5Tclose, where_ + ": " + item);
    if (H5Tis_variable_str(stored.get()) != 0) fail(item, "is not a fixed-length string");
    const std::size_t size = H5Tget_size(stored.get());
    // A damaged size would allocate that much (a flipped byte asked for 386 GB).
    if (size == 0 || size > kMaxStringBytes)
      fail(item, "has a string size of " + std::to_string(size) + " bytes");
    const Hid type = checked(H5Tcopy(H5T_C_S1), H5Tclose, where_ + ": " + item);
    checked(H5Tset_size(type.get(), size + 1), where_ + ": " + item);
    std::vector<char> text(size + 1, '\0');
    if (H5Aread(attr.get(), type.get(), text.data()) < 0) {
      fail(item, "cannot be read" + hdf5_detail());
    }
    return text.data();
  }

  // Opens a dataset, checks its stored type against the expected class and size, and returns
  // it with its extents (empty for a 0-D dataset).
  Hid open_dataset(hid_t group, const std::string& name, const std::string& item,
                   H5T_class_t type_class, std::size_t type_size,
                   std::vector<hsize_t>& dims) const {
    const hid_t id = H5Dopen2(group, name.c_str(), H5P_DEFAULT);
    if (id < 0) fail(item, "is not a dataset" + hdf5_detail());
    Hid set(id, H5Dclose);
    const Hid type = checked(H5Dget_type(set.get()), H5Tclose, where_ + ": " + item);
    if (H5Tget_class(type.get()) != type_class || H5Tget_size(type.get()) != type_size ||
        (type_class == H5T_INTEGER && H5Tget_sign(type.get()) != H5T_SGN_2)) {
      fail(item, type_class == H5T_FLOAT ? "is not stored as 64-bit floating point"
                                         : "is not stored as a " + std::to_string(8 * type_size) +
                                               "-bit signed integer");
    }
    const Hid space = checked(H5Dget_space(set.get()), H5Sclose, where_ + ": " + item);
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank < 0) fail(item, "has an unreadable shape" + hdf5_detail());
    dims.assign(static_cast<std::size_t>(rank), 0);
    if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
    return set;
  }

  template <class T>
  void read_values(hid_t set, hid_t mem_type, std::vector<T>& values,
                   const std::string& item) const {
    if (values.empty()) return;
    if (H5Dread(set, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
      fail(item, "cannot be read" + hdf5_detail());
    }
  }

 private:
  std::string where_;
};

std::string shape_of(const std::vector<hsize_t>& dims) {
  std::string s = "[";
  for (std::size_t i = 0; i < dims.size(); ++i) s += (i ? ", " : "") + std::to_string(dims[i]);
  return s + "]";
}

}  // namespace

void seal_checkpoint(const fs::path& file) {
  const std::string where = "checkpoint " + file.string();
  std::vector<char> bytes = read_bytes(file, where);
  if (bytes.size() < kSealBytes) throw std::runtime_error(where + ": shorter than its user block");
  const std::uint64_t length = bytes.size() - kSealBytes;
  const std::uint64_t hash = fnv1a_64(bytes.data() + kSealBytes, length);
  std::array<char, sizeof kSealMagic + 2 * sizeof(std::uint64_t)> seal{};
  std::memcpy(seal.data(), kSealMagic, sizeof kSealMagic);
  std::memcpy(seal.data() + sizeof kSealMagic, &hash, sizeof hash);
  std::memcpy(seal.data() + sizeof kSealMagic + sizeof hash, &length, sizeof length);
  std::fstream out(file, std::ios::binary | std::ios::in | std::ios::out);
  out.write(seal.data(), static_cast<std::streamsize>(seal.size()));
  out.close();
  if (!out) throw std::runtime_error(where + ": cannot write its seal");
}

std::uint64_t checkpoint_checksum(const FieldSet& state) {
  std::uint64_t h = kFnv1aOffset;
  const auto text = [&](const std::string& s) { h = fnv1a_64(s.c_str(), s.size() + 1, h); };
  const std::uint64_t n = state.n_points;
  const std::int32_t dimension = state.dimension;
  h = fnv1a_64(&n, sizeof n, h);
  h = fnv1a_64(&dimension, sizeof dimension, h);
  for (const auto& [name, values] : state.real) {
    text("real/" + name);
    const std::int32_t c = state.components.count(name) ? state.components.at(name) : 0;
    h = fnv1a_64(&c, sizeof c, h);
    h = fnv1a_64(values.data(), values.size() * sizeof(double), h);
  }
  for (const auto& [name, values] : state.integer) {
    text("integer/" + name);
    h = fnv1a_64(values.data(), values.size() * sizeof(std::int32_t), h);
  }
  for (const auto& [name, value] : state.scalars) {
    text("scalars/" + name);
    h = fnv1a_64(&value, sizeof value, h);
  }
  for (const auto& [name, value] : state.counters) {
    text("counters/" + name);
    h = fnv1a_64(&value, sizeof value, h);
  }
  return h;
}

void write_checkpoint(const fs::path& file, const FieldSet& state) {
  check_field_set(state);
  const std::string where = "checkpoint " + file.string();
  const fs::path tmp = file.string() + ".tmp";
  const QuietHdf5 quiet;
  try {
    write_file(tmp, state, where);
    commit(tmp, file, where);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

FieldSet read_checkpoint(const fs::path& file) {
  const std::string where = "checkpoint " + file.string();
  std::error_code ec;
  if (!fs::exists(file, ec)) throw std::runtime_error(where + ": no such file");
  if (!fs::is_regular_file(file, ec)) throw std::runtime_error(where + ": not a regular file");
  if (!has_hdf5_signature(file)) throw std::runtime_error(where + ": not an HDF5 file");
  // The seal first: HDF5 trusts its own metadata, and a damaged header made it read past its
  // buffers (ASan) or allocate hundreds of GB. A file whose bytes match their seal is the file
  // this writer wrote.
  {
    const std::vector<char> bytes = read_bytes(file, where);
    if (bytes.size() < kSealBytes ||
        std::memcmp(bytes.data(), kSealMagic, sizeof kSealMagic) != 0) {
      throw std::runtime_error(
          where +
          ": has no checkpoint seal (written by another program, or its first block is damaged)");
    }
    std::uint64_t hash = 0, length = 0;
    std::memcpy(&hash, bytes.data() + sizeof kSealMagic, sizeof hash);
    std::memcpy(&length, bytes.data() + sizeof kSealMagic + sizeof hash, sizeof length);
    const std::size_t n = bytes.size() - kSealBytes;
    if (length != n || fnv1a_64(bytes.data() + kSealBytes, n) != hash) {
      throw std::runtime_error(where + ": truncated or damaged: its bytes do not match its seal (" +
                               std::to_string(n) + " bytes after the seal, " +
                               std::to_string(length) + " sealed)");
    }
  }

  const QuietHdf5 quiet;
  const Reader reader(file);
  const Hid h5 = reader.open_file(file);
  const hid_t root = h5.get();

  const std::string format = reader.read_string_attribute(root, "format");
  if (format != kFormat)
    reader.fail("attribute format", "'" + format + "' is not '" + kFormat + "'");
  const auto version =
      reader.read_attribute<std::int32_t>(root, "format_version", H5T_NATIVE_INT32, H5T_INTEGER);
  if (version != kFormatVersion) {
    reader.fail("attribute format_version",
                std::to_string(version) + " is not supported (this build reads " +
                    std::to_string(kFormatVersion) +
                    (version < kFormatVersion
                         ? "; format 2 and older carry no particle ids: rerun from the start)"
                         : ")"));
  }

  FieldSet state;
  state.n_points =
      reader.read_attribute<std::uint64_t>(root, "n_points", H5T_NATIVE_UINT64, H5T_INTEGER);
  state.dimension =
      reader.read_attribute<std::int32_t>(root, "dimension", H5T_NATIVE_INT32, H5T_INTEGER);
  if (state.dimension != 2 && state.dimension != 3) {
    reader.fail("attribute dimension", std::to_string(state.dimension) + " is neither 2 nor 3");
  }
  if (state.n_points > kMaxPoints) {
    reader.fail("attribute n_points",
                std::to_string(state.n_points) + " is more than " + std::to_string(kMaxPoints));
  }
  const auto stored_checksum =
      reader.read_attribute<std::uint64_t>(root, "checksum", H5T_NATIVE_UINT64, H5T_INTEGER);
  const hsize_t n = state.n_points;
  std::vector<hsize_t> dims;

  const Hid real = reader.open_group(root, "real");
  for (const std::string& name : reader.members(real.get(), "group real")) {
    const std::string item = "real/" + name;
    const Hid set = reader.open_dataset(real.get(), name, item, H5T_FLOAT, 8, dims);
    if (dims.size() != 2 || dims[0] != n ||
        (dims[1] != 1 && dims[1] != static_cast<hsize_t>(state.dimension))) {
      reader.fail(item, "shape " + shape_of(dims) + "; expected [" + std::to_string(n) +
                            ", 1] or [" + std::to_string(n) + ", " +
                            std::to_string(state.dimension) + "]");
    }
    std::vector<double> values(n * dims[1]);
    reader.read_values(set.get(), H5T_NATIVE_DOUBLE, values, item);
    state.real[name] = std::move(values);
    state.components[name] = static_cast<int>(dims[1]);
  }

  const Hid integer = reader.open_group(root, "integer");
  for (const std::string& name : reader.members(integer.get(), "group integer")) {
    const std::string item = "integer/" + name;
    const Hid set = reader.open_dataset(integer.get(), name, item, H5T_INTEGER, 4, dims);
    if (dims.size() != 1 || dims[0] != n) {
      reader.fail(item, "shape " + shape_of(dims) + "; expected [" + std::to_string(n) + "]");
    }
    std::vector<std::int32_t> values(n);
    reader.read_values(set.get(), H5T_NATIVE_INT32, values, item);
    state.integer[name] = std::move(values);
  }

  const Hid scalars = reader.open_group(root, "scalars");
  for (const std::string& name : reader.members(scalars.get(), "group scalars")) {
    const std::string item = "scalars/" + name;
    const Hid set = reader.open_dataset(scalars.get(), name, item, H5T_FLOAT, 8, dims);
    if (!dims.empty()) reader.fail(item, "shape " + shape_of(dims) + "; expected a single value");
    std::vector<double> value(1);
    reader.read_values(set.get(), H5T_NATIVE_DOUBLE, value, item);
    state.scalars[name] = value[0];
  }

  const Hid counters = reader.open_group(root, "counters");
  for (const std::string& name : reader.members(counters.get(), "group counters")) {
    const std::string item = "counters/" + name;
    const Hid set = reader.open_dataset(counters.get(), name, item, H5T_INTEGER, 8, dims);
    if (!dims.empty()) reader.fail(item, "shape " + shape_of(dims) + "; expected a single value");
    std::vector<std::int64_t> value(1);
    reader.read_values(set.get(), H5T_NATIVE_INT64, value, item);
    state.counters[name] = value[0];
  }
  if (const std::uint64_t actual = checkpoint_checksum(state); actual != stored_checksum) {
    reader.fail("attribute checksum", std::to_string(stored_checksum) +
                                          " does not match the contents (" +
                                          std::to_string(actual) + "): the file is damaged");
  }
  return state;
}

}  // namespace sluice
