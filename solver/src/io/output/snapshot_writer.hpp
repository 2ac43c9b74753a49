// Field snapshots for ParaView: one HDF5 file per output step plus an XDMF index of all of them,
// so that the run opens as one time series (open snapshots.xmf with the Xdmf3 reader).
//
// Layout under out_dir:
//   snapshots/snap_SSSSSSSS.h5  (step S padded to 8 digits) root attributes time (f64), step
//                               (i64), dimension (i32), n_points (i64); one dataset per field:
//                               scalar f64 [n], vector f64 [n, 3], integer i32 [n]; and
//                               connectivity i32 [n] = 0, 1, ..., n - 1. Each dataset of a
//                               field with a unit carries it as the string attribute "units".
//   snapshots/boundary.h5       the boundary segments (write_boundary): position f64 [n_v, 3],
//                               segments i32 [n_s, 2] (vertex indices), and per segment kind i32
//                               (1 wall, 2 velocity opening, 3 pressure opening) and polyline i32
//                               (its [[boundary]] index).
//   snapshots.xmf               XDMF 3: a Temporal collection of Uniform grids, each a Polyvertex
//                               topology on "connectivity", Geometry XYZ from "position" and one
//                               node-centred Attribute per other field, referencing
//                               snapshots/snap_SSSSSSSS.h5:/NAME, with an Information element
//                               Name="units" Value="UNIT" where the field has a unit; and, once
//                               write_boundary was called, a Uniform grid "boundary" beside the
//                               collection: a Polyline topology of 2-node segments, so ParaView
//                               draws walls and openings as lines (colour by "kind").
// Vectors, "position" included, are stored with 3 components in 2-D too, the third being zero:
// XDMF's Vector attribute has 3 components; ParaView's Xdmf3 reader loads an [n, 2] Vector as a
// plain 2-component array, not as the active vectors that glyphs use, and older releases of its
// legacy Xdmf reader assume 3 components. The connectivity is written out because the Xdmf3
// reader makes no cells from a Polyvertex topology without one, and points without cells draw
// nothing. (Both behaviours seen in ParaView 5.11, where all three of its XDMF readers open
// these files as a time series.) The name "connectivity" is therefore reserved.
//
// Each file is written under a temporary name and renamed into place, so a run killed mid-write
// leaves every snapshot already written, and the index listing them, valid.
//
// A writer opened on an out_dir that already holds snapshots, as a resumed run does, lists them
// in its index. Writing step S drops from the index the snapshots after S: they belong to the
// interrupted run, and the resumed run writes its own.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "field_set.hpp"

namespace sluice {

class SnapshotWriter {
 public:
  // What the index knows of one field of a snapshot.
  struct Field {
    std::string name;
    int components = 1;  // as stored: 1, or 3 for a vector
    bool integer = false;
    std::string units;  // empty where none was given
  };
  // What the index knows of one snapshot.
  struct Record {
    double time = 0.0;
    std::string file;  // name within out_dir/snapshots
    std::size_t n_points = 0;
    std::vector<Field> fields;
  };

  // Creates out_dir/snapshots if needed and lists the snapshots already there. Throws
  // std::runtime_error naming the directory when it cannot be created.
  explicit SnapshotWriter(std::filesystem::path out_dir);

  // Writes the snapshot of step (>= 0), then rewrites the index. fields must hold a vector field
  // "position" and no field named "connectivity"; std::invalid_argument otherwise, or when fields
  // is inconsistent (see check_field_set). std::runtime_error, naming the path, on I/O errors.
  // The scalars and counters of fields are not written: snapshots are for viewing, checkpoints
  // for restarting.
  void write(const FieldSet& fields, double time, std::int64_t step);

  // The boundary as segments between vertices, in `dimension` dimensions.
  struct Boundary {
    int dimension = 2;
    std::vector<double> vertex;                  // point-major, dimension components each
    std::vector<std::int32_t> segment_vertices;  // two per segment
    std::vector<std::int32_t> kind;              // per segment: 1 wall, 2 velocity, 3 pressure
    std::vector<std::int32_t> polyline;          // per segment
  };

  // Writes snapshots/boundary.h5 and rewrites the index with the boundary grid. Throws
  // std::invalid_argument on inconsistent sizes, std::runtime_error naming the path on I/O errors.
  void write_boundary(const Boundary& boundary);

  // The snapshots listed in snapshots.xmf, by step.
  const std::map<std::int64_t, Record>& records() const { return records_; }

 private:
  void write_index() const;

  std::filesystem::path out_dir_;
  std::map<std::int64_t, Record> records_;
  std::optional<std::pair<std::size_t, std::size_t>> boundary_;  // vertices, segments
};

}  // namespace sluice
