// A scene: everything a run needs, as io/scene reads it from a TOML file (scene.hpp), with every
// default filled in: the numerics, the boundaries and fluid regions, periodicity, and what to run
// (an operator check or a flow).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "boundary_spec.hpp"
#include "flow_spec.hpp"
#include "fluid_region_spec.hpp"
#include "manufactured_field.hpp"
#include "periodicity.hpp"

namespace sluice {

struct Numerics {
  double dr = 0.0;
  double h_over_dr = 2.0;
  double h() const { return dr * h_over_dr; }
};

struct OperatorCheckSpec {
  ManufacturedField2D field;
};

struct Scene {
  std::string source;  // the file it was read from
  std::string title;
  int dimension = 2;
  Numerics numerics;
  LatticeOptions lattice;
  std::vector<PolylineSpec> boundaries;
  std::vector<FluidRegionSpec> fluids;
  Periodicity<2> periodicity;
  std::optional<OperatorCheckSpec> operator_check;
  std::optional<FlowSpec> flow;  // present when the scene has a [time] table
  std::string resolved_toml;     // the scene with every default filled in
  // What a checkpoint must have been written by: a hash (FNV-1a 64) of each top-level item of
  // the resolved scene, so that a restart names the tables that differ. Left out, because a
  // continued run may change them: title, time.end (to run on), [output] and [[probe]].
  std::map<std::string, std::uint64_t> fingerprint;
};

}  // namespace sluice
