// HDF5 plumbing shared by the output module (snapshot_writer.cpp, checkpoint.cpp), the only
// files that include it: owned identifiers, HDF5 errors turned into exceptions with HDF5's own
// message, and the sync-then-rename that keeps a file whole even if a run dies while writing it.
#pragma once

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace sluice::hdf5 {

namespace fs = std::filesystem;

// Owns one HDF5 identifier and releases it with the matching H5?close.
class Hid {
 public:
  Hid(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Hid(Hid&& other) noexcept : id_(other.id_), close_(other.close_) { other.id_ = -1; }
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  ~Hid() {
    if (id_ >= 0) close_(id_);
  }
  hid_t get() const { return id_; }
  // Closing the file flushes it, so its failure is a failed write and must be seen.
  herr_t close() {
    const herr_t status = id_ >= 0 ? close_(id_) : 0;
    id_ = -1;
    return status;
  }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

// HDF5 prints its error stack to stderr by default; here every failure becomes an exception
// carrying HDF5's innermost message instead.
class QuietHdf5 {
 public:
  QuietHdf5() {
    // HDF5's exit handler closes what is still open; a file whose close failed (a full disk:
    // EFBIG, ENOSPC) is still in its table and the handler segfaults on it, after damaged reads
    // it loops. Every file sluice opens is closed (or failed) by its owner, so none is needed.
    // It must be said before HDF5 initialises, i.e. before the first call: this is that call in
    // sluice's output modules.
    static const bool no_exit_handler = [] { return H5dont_atexit() >= 0; }();
    (void)no_exit_handler;
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  QuietHdf5(const QuietHdf5&) = delete;
  QuietHdf5& operator=(const QuietHdf5&) = delete;
  ~QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

// The most specific message on HDF5's error stack, e.g. "truncated file: eof = ...". Must be
// called right after the failing call: the next HDF5 call clears the stack.
inline std::string hdf5_detail() {
  std::string detail;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned n, const H5E_error2_t* error, void* out) -> herr_t {
        if (n == 0 && error->desc != nullptr) *static_cast<std::string*>(out) = error->desc;
        return 0;
      },
      &detail);
  return detail.empty() ? "" : " (HDF5: " + detail + ")";
}

inline Hid checked(hid_t id, herr_t (*close)(hid_t), const std::string& what) {
  if (id < 0) throw std::runtime_error(what + hdf5_detail());
  return Hid(id, close);
}

inline void checked(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error(what + hdf5_detail());
}

// Synced before the rename, so that even after a crash the target is the old file or the whole
// new one; rename within a directory is atomic on POSIX file systems.
inline void commit(const fs::path& tmp, const fs::path& target, const std::string& where) {
  const int fd = ::open(tmp.c_str(), O_RDONLY);
  if (fd < 0 || ::fsync(fd) != 0) {
    const std::string reason = std::strerror(errno);
    if (fd >= 0) ::close(fd);
    throw std::runtime_error(where + ": cannot sync " + tmp.string() + ": " + reason);
  }
  ::close(fd);
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    throw std::runtime_error(where + ": cannot rename " + tmp.string() + " to " + target.string() +
                             ": " + ec.message());
  }
  // Best effort: the rename has happened; syncing the directory only makes it survive a crash.
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const int dir_fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
}

// A scalar attribute of the given type on loc.
inline void write_attribute(hid_t loc, const char* name, hid_t file_type, hid_t mem_type,
                     const void* value, const std::string& where) {
  const std::string what = where + ": cannot write attribute " + name;
  const Hid space = checked(H5Screate(H5S_SCALAR), H5Sclose, what);
  const Hid attr = checked(H5Acreate2(loc, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                           H5Aclose, what);
  checked(H5Awrite(attr.get(), mem_type, value), what);
}

}  // namespace sluice::hdf5
