// Snapshot files and their XDMF index; see snapshot_writer.hpp. With checkpoint.cpp, the only
// files that know about HDF5.
#include "snapshot_writer.hpp"

#include "hdf5_support.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <numeric>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>

namespace sluice {
namespace {

using namespace hdf5;

namespace fs = std::filesystem;

constexpr const char* kConnectivity = "connectivity";
constexpr const char* kPosition = "position";

std::string snapshot_name(std::int64_t step) {
  char name[32];
  std::snprintf(name, sizeof name, "snap_%08lld.h5", static_cast<long long>(step));
  return name;
}

// The step of a file named snap_<digits>.h5, or nothing for any other file.
std::optional<std::int64_t> step_of(const std::string& name) {
  const std::string prefix = "snap_";
  const std::string suffix = ".h5";
  if (name.size() <= prefix.size() + suffix.size() || !name.starts_with(prefix) ||
      !name.ends_with(suffix)) {
    return std::nullopt;
  }
  const char* first = name.data() + prefix.size();
  const char* last = name.data() + name.size() - suffix.size();
  std::int64_t step = 0;
  const auto [end, ec] = std::from_chars(first, last, step);
  if (ec != std::errc() || end != last || *first == '-') return std::nullopt;
  return step;
}

void write_dataset(hid_t loc, const std::string& name, hid_t file_type, hid_t mem_type,
                   const std::vector<hsize_t>& dims, const void* data, std::size_t count,
                   const std::string& where) {
  const std::string what = where + ": cannot write dataset " + name;
  const Hid space = checked(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
                            H5Sclose, what);
  const Hid set = checked(
      H5Dcreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      H5Dclose, what);
  // HDF5 rejects a null buffer even for an empty selection, and there is nothing to write.
  if (count > 0) checked(H5Dwrite(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), what);
}

void write_units(hid_t file, const std::string& dataset, const std::string& units,
                 const std::string& where) {
  if (units.empty()) return;
  const std::string what = where + ": cannot write the units of " + dataset;
  const Hid set = checked(H5Dopen2(file, dataset.c_str(), H5P_DEFAULT), H5Dclose, what);
  const Hid type = checked(H5Tcopy(H5T_C_S1), H5Tclose, what);
  checked(H5Tset_size(type.get(), units.size() + 1), what);
  write_attribute(set.get(), "units", type.get(), type.get(), units.c_str(), what);
}

// The "units" attribute of a dataset, or "" where it has none (or not a short fixed string).
std::string read_units(hid_t set) {
  if (H5Aexists(set, "units") <= 0) return "";
  const Hid attr(H5Aopen(set, "units", H5P_DEFAULT), H5Aclose);
  if (attr.get() < 0) return "";
  const Hid stored(H5Aget_type(attr.get()), H5Tclose);
  if (stored.get() < 0 || H5Tget_class(stored.get()) != H5T_STRING ||
      H5Tis_variable_str(stored.get()) != 0) {
    return "";
  }
  const std::size_t size = H5Tget_size(stored.get());
  if (size == 0 || size > 256) return "";
  std::vector<char> text(size + 1, '\0');
  const Hid type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), size + 1);
  if (H5Aread(attr.get(), type.get(), text.data()) < 0) return "";
  return text.data();
}

SnapshotWriter::Record write_snapshot_file(const fs::path& path, const FieldSet& fields,
                                           double time, std::int64_t step) {
  const std::string where = "snapshot " + path.string();
  const hsize_t n = fields.n_points;
  SnapshotWriter::Record record;
  record.time = time;
  record.n_points = fields.n_points;

  Hid file = checked(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
                     where + ": cannot create");
  const std::int32_t dimension = fields.dimension;
  const std::int64_t n_points = static_cast<std::int64_t>(fields.n_points);
  write_attribute(file.get(), "time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &time, where);
  write_attribute(file.get(), "step", H5T_STD_I64LE, H5T_NATIVE_INT64, &step, where);
  write_attribute(file.get(), "dimension", H5T_STD_I32LE, H5T_NATIVE_INT32, &dimension, where);
  write_attribute(file.get(), "n_points", H5T_STD_I64LE, H5T_NATIVE_INT64, &n_points, where);

  std::vector<std::int32_t> connectivity(fields.n_points);
  std::iota(connectivity.begin(), connectivity.end(), 0);
  write_dataset(file.get(), kConnectivity, H5T_STD_I32LE, H5T_NATIVE_INT32, {n},
                connectivity.data(), connectivity.size(), where);

  const auto units_of = [&](const std::string& name) {
    const auto found = fields.units.find(name);
    return found == fields.units.end() ? std::string() : found->second;
  };
  std::vector<double> padded;
  for (const auto& [name, values] : fields.real) {
    const int c = fields.components.at(name);
    if (c == 1) {
      write_dataset(file.get(), name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n}, values.data(),
                    values.size(), where);
      write_units(file.get(), name, units_of(name), where);
      record.fields.push_back({name, 1, false, units_of(name)});
      continue;
    }
    const double* data = values.data();
    if (c == 2) {
      padded.assign(3 * fields.n_points, 0.0);
      for (std::size_t i = 0; i < fields.n_points; ++i) {
        padded[3 * i] = values[2 * i];
        padded[3 * i + 1] = values[2 * i + 1];
      }
      data = padded.data();
    }
    write_dataset(file.get(), name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n, 3}, data,
                  3 * fields.n_points, where);
    write_units(file.get(), name, units_of(name), where);
    record.fields.push_back({name, 3, false, units_of(name)});
  }
  for (const auto& [name, values] : fields.integer) {
    write_dataset(file.get(), name, H5T_STD_I32LE, H5T_NATIVE_INT32, {n}, values.data(),
                  values.size(), where);
    write_units(file.get(), name, units_of(name), where);
    record.fields.push_back({name, 1, true, units_of(name)});
  }
  checked(file.close(), where + ": cannot finish writing");

  std::sort(record.fields.begin(), record.fields.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  return record;
}

template <class T>
T read_attribute(hid_t loc, const char* name, hid_t mem_type) {
  const Hid attr = checked(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose, name);
  T value{};
  checked(H5Aread(attr.get(), mem_type, &value), name);
  return value;
}

// Rebuilds the index record of a snapshot this writer wrote earlier, from the file itself, or
// throws if the file is not such a snapshot.
SnapshotWriter::Record read_record(const fs::path& path, std::int64_t step) {
  const std::string where = path.string();
  const Hid file = checked(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, where);
  if (read_attribute<std::int64_t>(file.get(), "step", H5T_NATIVE_INT64) != step) {
    throw std::runtime_error(where + ": step attribute does not match the name");
  }
  SnapshotWriter::Record record;
  record.file = path.filename().string();
  record.time = read_attribute<double>(file.get(), "time", H5T_NATIVE_DOUBLE);
  record.n_points = static_cast<std::size_t>(
      read_attribute<std::int64_t>(file.get(), "n_points", H5T_NATIVE_INT64));
  const hsize_t n = record.n_points;

  H5G_info_t info{};
  checked(H5Gget_info(file.get(), &info), where);
  bool has_connectivity = false;
  bool has_position = false;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t length =
        H5Lget_name_by_idx(file.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (length < 0) throw std::runtime_error(where + ": unreadable member");
    std::vector<char> buffer(static_cast<std::size_t>(length) + 1);
    H5Lget_name_by_idx(file.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, buffer.data(), buffer.size(),
                       H5P_DEFAULT);
    const std::string name(buffer.data());

    const Hid set = checked(H5Dopen2(file.get(), name.c_str(), H5P_DEFAULT), H5Dclose, where);
    const Hid type = checked(H5Dget_type(set.get()), H5Tclose, where);
    const Hid space = checked(H5Dget_space(set.get()), H5Sclose, where);
    hsize_t dims[2] = {0, 0};
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank < 1 || rank > 2) throw std::runtime_error(where + ": unexpected rank of " + name);
    H5Sget_simple_extent_dims(space.get(), dims, nullptr);
    const H5T_class_t type_class = H5Tget_class(type.get());
    const std::size_t size = H5Tget_size(type.get());
    const bool is_real = type_class == H5T_FLOAT && size == 8;
    const bool is_integer = type_class == H5T_INTEGER && size == 4;
    if (dims[0] != n || !(is_real || (is_integer && rank == 1)) || (rank == 2 && dims[1] != 3)) {
      throw std::runtime_error(where + ": unexpected type or shape of " + name);
    }
    if (name == kConnectivity) {
      has_connectivity = is_integer;
      continue;
    }
    has_position = has_position || (name == kPosition && rank == 2);
    record.fields.push_back({name, rank == 2 ? 3 : 1, is_integer, read_units(set.get())});
  }
  if (!has_connectivity || !has_position) {
    throw std::runtime_error(where + ": no connectivity or position");
  }
  return record;
}

std::string xml_escape(const std::string& text) {
  std::string out;
  for (const char ch : text) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += ch;
    }
  }
  return out;
}

// Shortest text that reads back as the same double, so ParaView shows the exact output times.
std::string exact_number(double x) {
  char text[32];
  const auto [end, ec] = std::to_chars(text, text + sizeof text, x);
  return std::string(text, end);
}

void write_data_item(std::ostream& out, const std::string& indent, const std::string& file,
                     const std::string& name, std::size_t n, int components, bool integer) {
  out << indent << "<DataItem Dimensions=\"" << n
      << (components > 1 ? " " + std::to_string(components) : "") << "\" NumberType=\""
      << (integer ? "Int" : "Float") << "\" Precision=\"" << (integer ? 4 : 8)
      << "\" Format=\"HDF\">snapshots/" << xml_escape(file) << ":/" << xml_escape(name)
      << "</DataItem>\n";
}

constexpr const char* kBoundaryFile = "boundary.h5";

// The boundary grid: segments as 2-node polylines, kind and polyline per segment.
void write_boundary_grid(std::ostream& out, const std::string& indent, std::size_t n_vertices,
                         std::size_t n_segments) {
  out << indent << "<Grid Name=\"boundary\" GridType=\"Uniform\">\n"
      << indent << "  <Topology TopologyType=\"Polyline\" NumberOfElements=\"" << n_segments
      << "\" NodesPerElement=\"2\">\n";
  write_data_item(out, indent + "    ", kBoundaryFile, "segments", n_segments, 2, true);
  out << indent << "  </Topology>\n"
      << indent << "  <Geometry GeometryType=\"XYZ\">\n";
  write_data_item(out, indent + "    ", kBoundaryFile, kPosition, n_vertices, 3, false);
  out << indent << "  </Geometry>\n";
  for (const char* name : {"kind", "polyline"}) {
    out << indent << "  <Attribute Name=\"" << name << "\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
        << indent << "    <Information Name=\"units\" Value=\"1\"/>\n";
    write_data_item(out, indent + "    ", kBoundaryFile, name, n_segments, 1, true);
    out << indent << "  </Attribute>\n";
  }
  out << indent << "</Grid>\n";
}

std::string index_text(const std::map<std::int64_t, SnapshotWriter::Record>& records,
                       const std::optional<std::pair<std::size_t, std::size_t>>& boundary) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
      << "<Xdmf Version=\"3.0\">\n"
      << "  <Domain>\n"
      << "    <Grid Name=\"snapshots\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  // Each time a spatial collection of the particles and the boundary: the XDMF3 readers of
  // ParaView 5.11 read only the first grid of a domain, so a boundary grid beside the time series
  // was not shown (measured with pvpython); inside each step all three readers show both.
  for (const auto& [step, record] : records) {
    const std::string& file = record.file;
    const std::size_t n = record.n_points;
    out << "      <Grid Name=\"step\" GridType=\"Collection\" CollectionType=\"Spatial\">\n"
        << "        <Time Value=\"" << exact_number(record.time) << "\"/>\n"
        << "      <Grid Name=\"particles\" GridType=\"Uniform\">\n"
        << "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
        << "\" NodesPerElement=\"1\">\n";
    write_data_item(out, "          ", file, kConnectivity, n, 1, true);
    out << "        </Topology>\n"
        << "        <Geometry GeometryType=\"XYZ\">\n";
    write_data_item(out, "          ", file, kPosition, n, 3, false);
    out << "        </Geometry>\n";
    for (const auto& field : record.fields) {
      if (field.name == kPosition) continue;
      out << "        <Attribute Name=\"" << xml_escape(field.name) << "\" AttributeType=\""
          << (field.components > 1 ? "Vector" : "Scalar") << "\" Center=\"Node\">\n";
      if (!field.units.empty()) {
        out << "          <Information Name=\"units\" Value=\"" << xml_escape(field.units)
            << "\"/>\n";
      }
      write_data_item(out, "          ", file, field.name, n, field.components, field.integer);
      out << "        </Attribute>\n";
    }
    out << "      </Grid>\n";
    if (boundary) write_boundary_grid(out, "      ", boundary->first, boundary->second);
    out << "      </Grid>\n";
  }
  out << "    </Grid>\n";
  out << "  </Domain>\n"
      << "</Xdmf>\n";
  return out.str();
}

}  // namespace

SnapshotWriter::SnapshotWriter(fs::path out_dir) : out_dir_(std::move(out_dir)) {
  const fs::path dir = out_dir_ / "snapshots";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw std::runtime_error("snapshot: cannot create directory " + dir.string() +
                             (ec ? ": " + ec.message() : ""));
  }
  const QuietHdf5 quiet;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const auto step = step_of(entry.path().filename().string());
    if (!step || !entry.is_regular_file()) continue;
    // A file this writer cannot read back as one of its snapshots (a foreign file, or one that
    // another program damaged) stays out of the index, where it would break the whole series.
    try {
      records_[*step] = read_record(entry.path(), *step);
    } catch (const std::runtime_error&) {
    }
  }
  if (ec) throw std::runtime_error("snapshot: cannot list " + dir.string() + ": " + ec.message());
}

void SnapshotWriter::write(const FieldSet& fields, double time, std::int64_t step) {
  check_field_set(fields);
  if (step < 0) throw std::invalid_argument("snapshot: step " + std::to_string(step) + " < 0");
  if (!std::isfinite(time)) {
    throw std::invalid_argument("snapshot: time " + exact_number(time) + " is not finite");
  }
  const auto position = fields.components.find(kPosition);
  if (position == fields.components.end() || position->second != fields.dimension) {
    throw std::invalid_argument("snapshot: the fields have no vector field 'position'");
  }
  if (fields.real.contains(kConnectivity) || fields.integer.contains(kConnectivity)) {
    throw std::invalid_argument("snapshot: the field name 'connectivity' is reserved");
  }
  if (fields.n_points > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
    throw std::invalid_argument("snapshot: " + std::to_string(fields.n_points) +
                                " points exceed the int32 connectivity");
  }

  const fs::path dir = out_dir_ / "snapshots";
  const std::string name = snapshot_name(step);
  const fs::path file = dir / name;
  const fs::path tmp = dir / (name + ".tmp");
  const QuietHdf5 quiet;
  try {
    Record record = write_snapshot_file(tmp, fields, time, step);
    record.file = name;
    commit(tmp, file, "snapshot");
    records_.erase(records_.lower_bound(step), records_.end());
    records_[step] = std::move(record);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  write_index();
}

void SnapshotWriter::write_index() const {
  const fs::path index = out_dir_ / "snapshots.xmf";
  const fs::path index_tmp = out_dir_ / "snapshots.xmf.tmp";
  try {
    {
      errno = 0;
      std::ofstream out(index_tmp, std::ios::binary | std::ios::trunc);
      out << index_text(records_, boundary_);
      out.close();
      const int err = errno;  // the failed write's, e.g. ENOSPC on a full disk
      if (!out) {
        throw std::runtime_error("snapshot: cannot write " + index_tmp.string() +
                                 (err ? std::string(": ") + std::strerror(err) : std::string()));
      }
    }
    commit(index_tmp, index, "snapshot");
  } catch (...) {
    std::error_code ec;
    fs::remove(index_tmp, ec);
    throw;
  }
}

void SnapshotWriter::write_boundary(const Boundary& b) {
  if (b.dimension != 2 && b.dimension != 3) {
    throw std::invalid_argument("snapshot boundary: dimension " + std::to_string(b.dimension));
  }
  const std::size_t n_vertices = b.vertex.size() / static_cast<std::size_t>(b.dimension);
  const std::size_t n_segments = b.segment_vertices.size() / 2;
  if (b.vertex.size() != n_vertices * static_cast<std::size_t>(b.dimension) ||
      b.segment_vertices.size() != 2 * n_segments || b.kind.size() != n_segments ||
      b.polyline.size() != n_segments) {
    throw std::invalid_argument("snapshot boundary: inconsistent sizes");
  }
  for (const auto v : b.segment_vertices) {
    if (v < 0 || static_cast<std::size_t>(v) >= n_vertices) {
      throw std::invalid_argument("snapshot boundary: segment vertex " + std::to_string(v) +
                                  " outside [0, " + std::to_string(n_vertices) + ")");
    }
  }
  const fs::path file = out_dir_ / "snapshots" / kBoundaryFile;
  const fs::path tmp = out_dir_ / "snapshots" / (std::string(kBoundaryFile) + ".tmp");
  const std::string where = "snapshot " + file.string();
  const QuietHdf5 quiet;
  try {
    Hid h5 = checked(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
                     where + ": cannot create");
    std::vector<double> padded(3 * n_vertices, 0.0);
    for (std::size_t v = 0; v < n_vertices; ++v) {
      for (int d = 0; d < b.dimension; ++d) {
        padded[3 * v + static_cast<std::size_t>(d)] =
            b.vertex[static_cast<std::size_t>(b.dimension) * v + static_cast<std::size_t>(d)];
      }
    }
    const hsize_t nv = n_vertices, ns = n_segments;
    write_dataset(h5.get(), kPosition, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {nv, 3}, padded.data(),
                  padded.size(), where);
    write_units(h5.get(), kPosition, "m", where);
    write_dataset(h5.get(), "segments", H5T_STD_I32LE, H5T_NATIVE_INT32, {ns, 2},
                  b.segment_vertices.data(), b.segment_vertices.size(), where);
    write_dataset(h5.get(), "kind", H5T_STD_I32LE, H5T_NATIVE_INT32, {ns}, b.kind.data(),
                  b.kind.size(), where);
    write_dataset(h5.get(), "polyline", H5T_STD_I32LE, H5T_NATIVE_INT32, {ns}, b.polyline.data(),
                  b.polyline.size(), where);
    for (const char* name : {"segments", "kind", "polyline"})
      write_units(h5.get(), name, "1", where);
    checked(h5.close(), where + ": cannot finish writing");
    commit(tmp, file, "snapshot");
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  boundary_ = std::pair{n_vertices, n_segments};
  write_index();
}

}  // namespace sluice
