// Restart checkpoints: the whole solver state, as a FieldSet, in one HDF5 file. Every value is
// stored in its own binary format (IEEE binary64, int32, int64), never converted or printed, so a
// run resumed from a checkpoint repeats the uninterrupted run bit for bit.
//
// File layout (format_version 2): a 512-byte HDF5 user block holding the seal ("sluice checkpoint
// seal 1", then the FNV-1a 64 and the length of the bytes after the block), checked before HDF5
// reads anything (it does not survive damaged metadata), then
//   /               attributes format = "sluice checkpoint", format_version (i32),
//                   n_points (u64), dimension (i32), checksum (u64, checkpoint_checksum)
//   /real/NAME      f64 [n_points, components]; the second extent is the component count
//   /integer/NAME   i32 [n_points]
//   /scalars/NAME   f64, 0-D dataset
//   /counters/NAME  i64, 0-D dataset
#pragma once

#include <cstdint>
#include <filesystem>

#include "field_set.hpp"

namespace sluice {

// Writes FILE.tmp beside file and renames it over file once it is complete and synced, so a
// write that is interrupted leaves the previous checkpoint intact. Throws std::invalid_argument
// for an inconsistent state (see check_field_set) before touching any file, and
// std::runtime_error naming the file when it cannot be written.
void write_checkpoint(const std::filesystem::path& file, const FieldSet& state);

// Throws std::runtime_error naming the file and the missing or ill-formed item: no such file,
// not an HDF5 file, a truncated or corrupt file, a missing attribute or group, a dataset of the
// wrong type, rank or size, more than 2^31 - 1 points, contents that do not match the checksum,
// no seal or bytes that do not match it (any changed byte: HDF5 never sees a damaged file).
FieldSet read_checkpoint(const std::filesystem::path& file);

// Writes the seal of an HDF5 file created with a kSealBytes user block (write_checkpoint does it;
// tests that build files by hand call it). Throws std::runtime_error naming the file.
inline constexpr std::size_t kSealBytes = 512;
void seal_checkpoint(const std::filesystem::path& file);

// FNV-1a 64 over n_points, dimension and every field's name and raw bytes in name order: a
// changed byte in any stored value changes it.
std::uint64_t checkpoint_checksum(const FieldSet& state);

}  // namespace sluice
