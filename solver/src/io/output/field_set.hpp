// Particle data handed to the output modules (snapshots, checkpoints): named per-particle fields
// plus run scalars and counters, in plain containers so that the solver needs no I/O library to
// fill it and the same bundle serves 2-D and 3-D runs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace sluice {

struct FieldSet {
  std::size_t n_points = 0;
  int dimension = 2;
  // Point-major values, size n_points * components: x0, y0, x1, y1, ... for a 2-D vector.
  std::map<std::string, std::vector<double>> real;
  // 1 (scalar) or dimension (vector), one entry per real field.
  std::map<std::string, int> components;
  // Size n_points each.
  std::map<std::string, std::vector<std::int32_t>> integer;
  std::map<std::string, double> scalars;         // time, dt, ...
  std::map<std::string, std::int64_t> counters;  // step, ...
  // The SI unit of a field, by name ("m/s", "Pa", "1" for a number without one); snapshots write
  // it as the dataset's "units" attribute and in the XDMF index. Optional per field.
  std::map<std::string, std::string> units;

  // Each adds or replaces a field and throws std::invalid_argument, naming the field, when the
  // size does not match n_points (and dimension, for a vector).
  void add_scalar_field(const std::string& name, std::span<const double> values);
  void add_vector_field(const std::string& name, std::span<const double> packed);
  void add_integer_field(const std::string& name, std::span<const std::int32_t> values);
};

// Names become dataset names in the output files, where '/' would open a sub-group.
inline void check_field_name(const std::string& name) {
  if (name.empty() || name == "." || name.find('/') != std::string::npos) {
    throw std::invalid_argument("field name '" + name +
                                "' must be non-empty, not '.', and free of '/'");
  }
}

// Throws std::invalid_argument naming the first inconsistent item: a dimension other than 2 or 3,
// a real field without a component count (or the reverse), a count other than 1 or dimension, a
// size other than n_points * components, a name used for both a real and an integer field.
inline void check_field_set(const FieldSet& fields) {
  if (fields.dimension != 2 && fields.dimension != 3) {
    throw std::invalid_argument("field set: dimension " + std::to_string(fields.dimension) +
                                " is neither 2 nor 3");
  }
  for (const auto& [name, values] : fields.real) {
    check_field_name(name);
    const auto c = fields.components.find(name);
    if (c == fields.components.end()) {
      throw std::invalid_argument("field '" + name + "' has no entry in components");
    }
    if (c->second != 1 && c->second != fields.dimension) {
      throw std::invalid_argument("field '" + name + "' has " + std::to_string(c->second) +
                                  " components; expected 1 or " + std::to_string(fields.dimension));
    }
    const std::size_t expected = fields.n_points * static_cast<std::size_t>(c->second);
    if (values.size() != expected) {
      throw std::invalid_argument("field '" + name + "' has " + std::to_string(values.size()) +
                                  " values; expected " + std::to_string(expected) + " (" +
                                  std::to_string(fields.n_points) + " points x " +
                                  std::to_string(c->second) + " components)");
    }
    if (fields.integer.contains(name)) {
      throw std::invalid_argument("field '" + name + "' is both a real and an integer field");
    }
  }
  for (const auto& [name, count] : fields.components) {
    if (!fields.real.contains(name)) {
      throw std::invalid_argument("components names field '" + name + "', which has no values");
    }
  }
  for (const auto& [name, values] : fields.integer) {
    check_field_name(name);
    if (values.size() != fields.n_points) {
      throw std::invalid_argument("integer field '" + name + "' has " +
                                  std::to_string(values.size()) + " values; expected " +
                                  std::to_string(fields.n_points));
    }
  }
  for (const auto& [name, value] : fields.scalars) check_field_name(name);
  for (const auto& [name, value] : fields.counters) check_field_name(name);
}

inline void FieldSet::add_scalar_field(const std::string& name, std::span<const double> values) {
  check_field_name(name);
  if (values.size() != n_points) {
    throw std::invalid_argument("scalar field '" + name + "' has " + std::to_string(values.size()) +
                                " values; expected n_points = " + std::to_string(n_points));
  }
  if (integer.contains(name)) {
    throw std::invalid_argument("scalar field '" + name + "' is already an integer field");
  }
  real[name].assign(values.begin(), values.end());
  components[name] = 1;
}

inline void FieldSet::add_vector_field(const std::string& name, std::span<const double> packed) {
  check_field_name(name);
  if (dimension != 2 && dimension != 3) {
    throw std::invalid_argument("vector field '" + name + "': dimension " +
                                std::to_string(dimension) + " is neither 2 nor 3");
  }
  const std::size_t expected = n_points * static_cast<std::size_t>(dimension);
  if (packed.size() != expected) {
    throw std::invalid_argument("vector field '" + name + "' has " + std::to_string(packed.size()) +
                                " values; expected " + std::to_string(expected) + " (" +
                                std::to_string(n_points) + " points x " +
                                std::to_string(dimension) + " components)");
  }
  if (integer.contains(name)) {
    throw std::invalid_argument("vector field '" + name + "' is already an integer field");
  }
  real[name].assign(packed.begin(), packed.end());
  components[name] = dimension;
}

inline void FieldSet::add_integer_field(const std::string& name,
                                        std::span<const std::int32_t> values) {
  check_field_name(name);
  if (values.size() != n_points) {
    throw std::invalid_argument("integer field '" + name + "' has " +
                                std::to_string(values.size()) +
                                " values; expected n_points = " + std::to_string(n_points));
  }
  if (real.contains(name)) {
    throw std::invalid_argument("integer field '" + name + "' is already a real field");
  }
  integer[name].assign(values.begin(), values.end());
}

}  // namespace sluice
