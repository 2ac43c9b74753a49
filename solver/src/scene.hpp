// A scene: everything a run needs, read from a TOML file (strict: an unknown key, a value of the
// wrong type or out of range is an error naming the file and the key path). Every default that
// was filled in is recorded, so the resolved scene written beside a run reproduces it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "boundary_mesh_2d.hpp"
#include "lattice_fill_2d.hpp"
#include "manufactured_field.hpp"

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
  std::optional<OperatorCheckSpec> operator_check;
  std::string resolved_toml;  // the scene with every default filled in
};

// overrides: "key.path=value" (value in TOML syntax; a bare word is taken as a string).
Scene read_scene(const std::string& path, const std::vector<std::string>& overrides = {});

// Same, from text (source names it in messages).
Scene parse_scene(const std::string& text, const std::string& source,
                  const std::vector<std::string>& overrides = {});

}  // namespace sluice
