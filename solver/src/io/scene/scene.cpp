// Strict TOML scene reading with toml++; see scene.hpp. The only file that knows about TOML.
#include "scene.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include "fnv1a.hpp"
#include "format.hpp"
#include "input_error.hpp"
#include "scene_keys.hpp"

namespace sluice {
namespace {

// Bytes that would garble a message (control characters, bytes outside ASCII, which need not be
// UTF-8) as \xNN.
std::string printable(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7f) {
      out += c;
    } else {
      static const char* hex = "0123456789abcdef";
      out += std::string("\\x") + hex[u >> 4] + hex[u & 15];
    }
  }
  return out;
}

// A scene file larger than this is not a scene (run /dev/zero, a snapshot passed by mistake).
constexpr std::uintmax_t kMaxSceneBytes = 16u << 20;

// Keys nested deeper than this ([a.b.c...] headers, dotted keys) are refused before toml++ parses
// them: it recurses once per level and overflows the stack at some ten thousand.
constexpr int kMaxKeyDepth = 32;

// The longest chain of dotted key segments (bare or quoted) outside strings and comments, and the
// line it is on. A number such as 0.5 counts as a chain of two, harmlessly.
std::pair<int, int> deepest_key_chain(const std::string& text) {
  int line = 1, chain = 0, deepest = 0, deepest_line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line, chain = 0;
    } else if (c == '#') {
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
    } else if (c == '"' || c == '\'') {
      // Skips the string (basic with escapes, literal, or either triple-quoted), counting lines.
      const bool triple = text.compare(i, 3, std::string(3, c)) == 0;
      const std::string close = triple ? std::string(3, c) : std::string(1, c);
      std::size_t j = i + close.size();
      while (j < text.size() && text.compare(j, close.size(), close) != 0) {
        if (c == '"' && text[j] == '\\') ++j;
        if (j < text.size() && text[j] == '\n') ++line;
        ++j;
      }
      i = std::min(text.size(), j + close.size()) - 1;
    } else if (c == '.') {
      if (++chain > deepest) deepest = chain, deepest_line = line;
    } else if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == ' ' ||
                 c == '\t')) {
      chain = 0;
    }
  }
  return {deepest + 1, deepest_line};
}

// Reads one table, remembering which keys were asked for, so that finish() can reject the rest.
// Defaults are written into the table, which then holds the resolved scene.
class TableReader {
 public:
  TableReader(toml::table& table, std::string path, const std::string& file)
      : table_(table), path_(std::move(path)), file_(file) {}

  std::string key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw InputError(file_ + ": key '" + key_path(key) + "' " + what);
  }

  // Notes that the key was asked for; a key the table of scene_keys.cpp lacks is a bug of the
  // reader (it would be undocumented), not bad input.
  void ask(const std::string& key) {
    const std::string pattern = scene_key_pattern(key_path(key));
    if (!find_scene_key(pattern)) {
      throw std::logic_error("scene reader: key '" + pattern +
                             "' is not in the key table (solver/src/io/scene/scene_keys.cpp)");
    }
    used_.insert(key);
  }

  bool has(const std::string& key) {
    ask(key);
    return table_.contains(key);
  }

  bool is_array(const std::string& key) const { return table_.get_as<toml::array>(key) != nullptr; }

  double number(const std::string& key, std::optional<double> fallback = std::nullopt) {
    ask(key);
    const toml::node* node = table_.get(key);
    if (!node) {
      if (!fallback) fail(key, "is missing");
      table_.insert_or_assign(key, *fallback);
      return *fallback;
    }
    if (auto v = node->value_exact<double>()) return *v;
    if (auto v = node->value_exact<int64_t>()) return static_cast<double>(*v);
    fail(key, "must be a number, got " + describe(*node));
  }

  double finite(const std::string& key, std::optional<double> fallback = std::nullopt) {
    const double x = number(key, fallback);
    if (!std::isfinite(x)) fail(key, "= " + format_number(x) + " must be finite");
    return x;
  }

  double positive(const std::string& key, std::optional<double> fallback = std::nullopt) {
    const double x = number(key, fallback);
    if (!(x > 0.0) || !std::isfinite(x)) fail(key, "= " + format_number(x) + " must be a positive number");
    return x;
  }

  int64_t integer(const std::string& key, std::optional<int64_t> fallback = std::nullopt) {
    ask(key);
    const toml::node* node = table_.get(key);
    if (!node) {
      if (!fallback) fail(key, "is missing");
      table_.insert_or_assign(key, *fallback);
      return *fallback;
    }
    if (auto v = node->value_exact<int64_t>()) return *v;
    fail(key, "must be an integer, got " + describe(*node));
  }

  // An integer in [lo, hi], checked before any narrowing (4294967298 is not 2).
  int64_t integer_in(const std::string& key, std::optional<int64_t> fallback, int64_t lo,
                     int64_t hi) {
    const int64_t x = integer(key, fallback);
    if (x < lo || x > hi) {
      fail(key, "= " + std::to_string(x) + " must lie in [" + std::to_string(lo) + ", " +
                    std::to_string(hi) + "]");
    }
    return x;
  }

  bool boolean(const std::string& key, bool fallback) {
    ask(key);
    const toml::node* node = table_.get(key);
    if (!node) {
      table_.insert_or_assign(key, fallback);
      return fallback;
    }
    if (auto v = node->value_exact<bool>()) return *v;
    fail(key, "must be true or false, got " + describe(*node));
  }

  std::string string(const std::string& key, std::optional<std::string> fallback = std::nullopt) {
    ask(key);
    const toml::node* node = table_.get(key);
    if (!node) {
      if (!fallback) fail(key, "is missing");
      table_.insert_or_assign(key, *fallback);
      return *fallback;
    }
    if (auto v = node->value_exact<std::string>()) return *v;
    fail(key, "must be a string, got " + describe(*node));
  }

  Vec2 point(const std::string& key, std::optional<Vec2> fallback = std::nullopt) {
    ask(key);
    const toml::node* node = table_.get(key);
    if (!node) {
      if (!fallback) fail(key, "is missing");
      table_.insert_or_assign(key, toml::array{fallback->x(), fallback->y()});
      return *fallback;
    }
    return to_point(*node, key);
  }

  std::vector<Vec2> points(const std::string& key) {
    ask(key);
    const toml::array* array = table_.get_as<toml::array>(key);
    if (!array) fail(key, table_.contains(key) ? "must be an array of [x, y] points" : "is missing");
    std::vector<Vec2> out;
    for (std::size_t i = 0; i < array->size(); ++i) {
      out.push_back(to_point(*array->get(i), key + "[" + std::to_string(i) + "]"));
    }
    return out;
  }

  // An array of finite numbers (integers accepted).
  std::vector<double> numbers(const std::string& key) {
    ask(key);
    const toml::array* array = table_.get_as<toml::array>(key);
    if (!array) fail(key, table_.contains(key) ? "must be an array of numbers" : "is missing");
    std::vector<double> out;
    for (std::size_t i = 0; i < array->size(); ++i) {
      const toml::node& node = *array->get(i);
      std::optional<double> v = node.value_exact<double>();
      if (!v) {
        if (auto n = node.value_exact<int64_t>()) v = static_cast<double>(*n);
      }
      if (!v)
        fail(key, "must be an array of numbers, got " + describe(node) + " at [" +
                      std::to_string(i) + "]");
      if (!std::isfinite(*v))
        fail(key + "[" + std::to_string(i) + "]", "= " + format_number(*v) + " must be finite");
      out.push_back(*v);
    }
    return out;
  }

  double non_negative(const std::string& key, double fallback) {
    const double x = number(key, fallback);
    if (!(x >= 0.0) || !std::isfinite(x)) fail(key, "= " + format_number(x) + " must be a number >= 0");
    return x;
  }

  std::vector<std::string> strings(const std::string& key, const std::vector<std::string>& fallback) {
    ask(key);
    const toml::node* node = table_.get(key);
    if (!node) {
      toml::array a;
      for (const auto& f : fallback) a.push_back(f);
      table_.insert_or_assign(key, a);
      return fallback;
    }
    const toml::array* a = node->as_array();
    if (!a) fail(key, "must be an array of strings, got " + describe(*node));
    std::vector<std::string> out;
    for (std::size_t i = 0; i < a->size(); ++i) {
      auto v = a->get(i)->value_exact<std::string>();
      if (!v) fail(key, "must be an array of strings, got " + describe(*node));
      out.push_back(*v);
    }
    return out;
  }

  // The subtable, created empty when absent so its defaults are recorded in the resolved scene.
  toml::table& subtable_or_empty(const std::string& key) {
    if (!table_.contains(key)) table_.insert_or_assign(key, toml::table{});
    toml::table* t = subtable(key);
    return *t;
  }

  toml::table* subtable(const std::string& key) {
    ask(key);
    toml::node* node = table_.get(key);
    if (!node) return nullptr;
    if (!node->is_table()) fail(key, "must be a table, got " + describe(*node));
    return node->as_table();
  }

  toml::array* table_array(const std::string& key) {
    ask(key);
    toml::node* node = table_.get(key);
    if (!node) return nullptr;
    if (!node->is_array_of_tables()) fail(key, "must be an array of tables ([[" + key + "]])");
    return node->as_array();
  }

  // Rejects a key that another variant of the table would read (finish() would call it unknown).
  void forbid(const std::string& key, const std::string& why) const {
    if (const toml::node* node = table_.get(key)) fail(key, "= " + value_text(*node) + " " + why);
  }

  // Rejects keys nobody asked for.
  void finish() const {
    for (auto&& [key, node] : table_) {
      const std::string k(key.str());
      if (!used_.count(k)) {
        std::string known;
        for (const auto& u : used_) known += (known.empty() ? "" : ", ") + u;
        throw InputError(file_ + ": unknown key '" + key_path(k) + "'" +
                         (known.empty() ? "" : " (known here: " + known + ")"));
      }
    }
  }

 private:
  // Numbers as everywhere in messages (0.3, not toml++'s 0.29999999999999999).
  static std::string value_text(const toml::node& node) {
    if (auto v = node.value_exact<double>()) return format_number(*v);
    std::ostringstream out;
    node.visit([&](auto&& v) { out << v; });
    return out.str();
  }

  static std::string describe(const toml::node& node) {
    std::ostringstream out;
    out << node.type() << " ";
    if (node.is_table()) {
      out << "{...}";
    } else if (node.is_array()) {
      out << "[...]";
    } else {
      node.visit([&](auto&& v) { out << v; });
    }
    return out.str();
  }

  Vec2 to_point(const toml::node& node, const std::string& key) const {
    const toml::array* a = node.as_array();
    if (!a || a->size() != 2) fail(key, "must be a point [x, y], got " + describe(node));
    Vec2 p;
    for (int d = 0; d < 2; ++d) {
      const toml::node& c = *a->get(static_cast<std::size_t>(d));
      if (auto v = c.value_exact<double>()) {
        p[d] = *v;
      } else if (auto i = c.value_exact<int64_t>()) {
        p[d] = static_cast<double>(*i);
      } else {
        fail(key, "must be a point of two numbers, got " + describe(node));
      }
    }
    if (!p.allFinite()) fail(key, "must be finite, got " + describe(node));
    return p;
  }

  toml::table& table_;
  std::string path_;
  const std::string& file_;
  std::set<std::string> used_;
};

std::vector<Vec2> box_polygon(const Vec2& lo, const Vec2& hi) {
  return {lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}};  // counter-clockwise
}

// The keys of a pressure opening: condition, and the value that condition needs. A key of another
// condition is an error naming it and its value, not silently ignored.
void read_pressure_condition(TableReader& r, OpeningSpec& opening) {
  using Condition = OpeningSpec::PressureCondition;
  const std::string condition = r.string("condition", "constant");
  const auto finite = [&](const std::string& key, std::optional<double> fallback) {
    const double x = r.number(key, fallback);
    if (!std::isfinite(x)) r.fail(key, "= " + format_number(x) + " must be finite");
    return x;
  };
  const auto needs = [&](const std::string& key, const std::string& what) {
    if (!r.has(key)) r.fail(key, "is missing: condition = \"" + condition + "\" needs " + what);
  };
  if (condition == "constant") {
    opening.condition = Condition::constant;
    opening.pressure = finite("pressure", 0.0);
  } else if (condition == "hydrostatic") {
    opening.condition = Condition::hydrostatic;
    needs("level", "the free-surface elevation along -g, m");
    opening.level = finite("level", std::nullopt);
  } else if (condition == "bernoulli") {
    opening.condition = Condition::bernoulli;
  } else if (condition == "characteristic") {
    opening.condition = Condition::characteristic;
    opening.downstream_depth = r.non_negative("downstream_depth", 0.0);
  } else if (condition == "radiative") {
    opening.condition = Condition::radiative;
    needs("celerity", "the celerity C of eq. (23), m/s");
    opening.celerity = r.positive("celerity");
    opening.pressure = finite("pressure", 0.0);  // p_s at t = 0 (relative to the level's field with one)
    if (r.has("level")) {
      opening.radiative_about_level = true;
      opening.level = finite("level", std::nullopt);
    }
  } else {
    r.fail("condition", "= \"" + condition +
                            "\" is not a pressure condition (known: constant, hydrostatic, "
                            "bernoulli, radiative, characteristic)");
  }
  const auto only_for = [&](const std::string& key, const std::string& owners) {
    r.forbid(key,
             "is a key of condition = " + owners + ", not of condition = \"" + condition + "\"");
  };
  if (condition == "hydrostatic" || condition == "bernoulli" || condition == "characteristic") {
    only_for("pressure", "\"constant\" or \"radiative\"");
  }
  if (condition != "hydrostatic" && condition != "radiative") only_for("level", "\"hydrostatic\" or \"radiative\"");
  if (condition != "radiative") only_for("celerity", "\"radiative\"");
  if (condition != "characteristic") only_for("downstream_depth", "\"characteristic\"");
}

PolylineSpec read_boundary(toml::table& t, const std::string& path, const std::string& file) {
  TableReader r(t, path, file);
  PolylineSpec line;
  line.name = r.string("name");
  // An opening's name heads mass_ledger.csv columns: no comma, quote or control character.
  if (line.name.empty() || line.name.find_first_of(",\"") != std::string::npos ||
      std::any_of(line.name.begin(), line.name.end(),
                  [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; })) {
    r.fail("name", "= \"" + printable(line.name) +
                       "\" must be non-empty, without commas, quotes or control characters");
  }
  const std::string kind = r.string("kind", "wall");
  if (kind == "wall") {
    line.kind = BoundaryKind::wall;
  } else if (kind == "velocity") {
    // eqs (19)-(22): the normal velocity into the fluid, uniform or parabolic over the opening.
    line.kind = BoundaryKind::velocity;
    const std::string profile = r.string("profile", "uniform");
    if (profile == "uniform") {
      line.opening.profile = OpeningSpec::Profile::uniform;
    } else if (profile == "parabolic") {
      line.opening.profile = OpeningSpec::Profile::parabolic;
    } else if (profile == "solitary") {
      line.opening.profile = OpeningSpec::Profile::solitary;
    } else if (profile == "log_law") {
      line.opening.profile = OpeningSpec::Profile::log_law;
    } else {
      r.fail("profile", "= \"" + profile + "\" is not a velocity profile (known: uniform, parabolic, solitary, log_law)");
    }
    if (line.opening.profile == OpeningSpec::Profile::solitary) {
      // eq. (33): the wave sets the velocity; amplitude and depth instead of a speed
      line.opening.amplitude = r.positive("amplitude");
      line.opening.depth = r.positive("depth");
      if (!(line.opening.amplitude < line.opening.depth)) {
        r.fail("amplitude", "= " + format_number(line.opening.amplitude) +
                                " must be less than depth = " + format_number(line.opening.depth) +
                                " (a solitary wave breaks near 0.78 depth)");
      }
      if (r.has("speed")) r.fail("speed", "is not a key of profile = \"solitary\" (its speed is eq. 33's)");
    } else if (r.is_array("speed")) {
      // [[t0, U0], [t1, U1], ...]: a time table
      line.opening.speed_table = r.points("speed");
      const auto& table = line.opening.speed_table;
      if (table.empty()) r.fail("speed", "is an empty time table: give [[t, speed], ...] or a number");
      for (std::size_t i = 1; i < table.size(); ++i) {
        if (!(table[i].x() > table[i - 1].x())) {
          r.fail("speed", "time table: t = " + format_number(table[i].x()) + " at entry " + std::to_string(i) +
                          " does not follow t = " + format_number(table[i - 1].x()) + " (times must increase)");
        }
      }
      line.opening.speed = table.front().y();
    } else {
      line.opening.speed = r.number("speed");
    }
    if (!std::isfinite(line.opening.speed)) r.fail("speed", "must be finite");
    if (line.opening.profile == OpeningSpec::Profile::log_law) {
      // eqs (38)-(39): the depth d of the log layer and its depth mean U (speed), U > 0
      line.opening.depth = r.positive("depth");
      if (!(line.opening.mean_speed() > 0.0)) {
        r.fail("speed", "= " + format_number(line.opening.mean_speed()) +
                            ": profile = \"log_law\" needs a positive depth-mean speed (eq. 39; of a time table, its last value)");
      }
      if (r.has("amplitude")) r.fail("amplitude", "is a key of profile = \"solitary\" only");
    } else if (line.opening.profile != OpeningSpec::Profile::solitary) {
      if (r.has("amplitude")) r.fail("amplitude", "is a key of profile = \"solitary\" only");
      if (r.has("depth")) r.fail("depth", "is a key of profile = \"solitary\" or \"log_law\" only");
    }
  } else if (kind == "pressure") {
    // eqs (25)-(26) with the condition of section 5.4 (see OpeningSpec).
    line.kind = BoundaryKind::pressure;
    read_pressure_condition(r, line.opening);
  } else {
    r.fail("kind", "= \"" + kind + "\" is not a boundary kind (known: wall, velocity, pressure)");
  }
  // Temperature conditions (ThermalBoundarySpec); scene_from_table checks that [temperature] is on.
  if (r.has("temperature")) {
    if (line.kind == BoundaryKind::pressure) {
      r.fail("temperature", "is not a key of a pressure opening (its temperature has zero gradient)");
    }
    line.thermal.temperature = r.finite("temperature");
  }
  if (r.has("heat_flux")) {
    if (line.kind != BoundaryKind::wall) r.fail("heat_flux", "is a key of a wall only");
    if (line.thermal.temperature) {
      r.fail("heat_flux", "and 'temperature' are both given: a wall has one temperature condition");
    }
    line.thermal.heat_flux = r.finite("heat_flux");
  }
  line.refine = r.boolean("refine", true);
  const std::string shape = r.string("shape", "polyline");
  if (shape == "box") {
    const Vec2 lo = r.point("min"), hi = r.point("max");
    if (!(hi.x() > lo.x() && hi.y() > lo.y())) r.fail("max", "must exceed min in x and y");
    line.points = box_polygon(lo, hi);
    line.closed = true;
  } else if (shape == "polyline") {
    line.points = r.points("points");
    line.closed = r.boolean("closed", false);
  } else {
    r.fail("shape", "= \"" + shape + "\" is not a shape (known: polyline, box)");
  }
  if (line.kind == BoundaryKind::wall) {
    // A sliding wall of fixed shape (a lid, a plate): the velocity must lie along every edge, so
    // that the wall keeps its place (a normal component would move the shape, which is not done).
    line.wall_velocity = r.point("velocity", Vec2::Zero());
    const Vec2 u = line.wall_velocity;  // finite: the reader refuses a non-finite point
    const std::size_t n = line.points.size();
    const std::size_t n_edges = line.closed ? n : n - 1;
    for (std::size_t k = 0; k < n_edges && u != Vec2::Zero(); ++k) {
      const Vec2 e = line.points[(k + 1) % n] - line.points[k];
      if (e.norm() == 0.0) continue;  // the mesh reports a repeated point
      const double normal = std::abs(cross(e, u)) / e.norm();
      if (normal > 1e-9 * u.norm()) {
        r.fail("velocity",
               "= " + format_point<2>(u) + " has a component " + format_number(normal) +
                   " m/s normal to edge " + std::to_string(k) + " from " +
                   format_point<2>(line.points[k]) + " to " +
                   format_point<2>(line.points[(k + 1) % n]) +
                   ": a wall may only slide along itself (every edge parallel to its velocity)");
      }
    }
  } else if (r.has("velocity")) {
    r.fail("velocity", "is a key of kind = \"wall\" only (an opening prescribes its speed)");
  }
  r.finish();
  return line;
}

FluidRegionSpec read_fluid(toml::table& t, const std::string& path, const std::string& file) {
  TableReader r(t, path, file);
  FluidRegionSpec region;
  region.name = r.string("name");
  const bool has_box = r.has("box"), has_polygon = r.has("polygon");
  if (has_box == has_polygon) r.fail("box", "or 'polygon': give exactly one of the two");
  if (has_box) {
    toml::table* box = r.subtable("box");
    if (!box) r.fail("box", "must be a table {min = [x, y], max = [x, y]}");
    TableReader b(*box, path + ".box", file);
    const Vec2 lo = b.point("min"), hi = b.point("max");
    if (!(hi.x() > lo.x() && hi.y() > lo.y())) b.fail("max", "must exceed min in x and y");
    b.finish();
    region.polygon = box_polygon(lo, hi);
  } else {
    region.polygon = r.points("polygon");
    if (region.polygon.size() < 3)
      r.fail("polygon", "needs at least 3 points, got " + std::to_string(region.polygon.size()));
  }
  r.finish();
  return region;
}

OperatorCheckSpec read_operator_check(toml::table& t, const std::string& file) {
  TableReader r(t, "operator_check", file);
  OperatorCheckSpec spec;
  const std::string name = r.string("field");
  try {
    spec.field.kind = manufactured_field_kind(name);
  } catch (const std::invalid_argument& e) {
    r.fail("field", "= \"" + name + "\": " + e.what());
  }
  switch (spec.field.kind) {
    case ManufacturedField2D::Kind::linear:
      spec.field.gradient_coefficients = r.point("gradient");
      spec.field.constant = r.finite("constant", 0.0);
      break;
    case ManufacturedField2D::Kind::quadratic: {
      const char* keys[] = {"cxx", "cxy", "cyy", "cx", "cy", "c0"};
      for (int i = 0; i < 6; ++i) spec.field.quadratic_coefficients[i] = r.finite(keys[i], 0.0);
      break;
    }
    case ManufacturedField2D::Kind::sin_cos:
      spec.field.wavenumber = r.point("wavenumber");
      spec.field.phase = r.point("phase", Vec2::Zero());
      break;
  }
  r.finish();
  return spec;
}

template <class Enum, class Parse>
Enum parse_enum(TableReader& r, const std::string& key, const std::string& fallback, Parse&& parse) {
  const std::string name = r.string(key, fallback);
  try {
    return parse(name);
  } catch (const std::invalid_argument& e) {
    r.fail(key, "= \"" + name + "\": " + e.what());
  }
}

// The value of key among named choices; any other name is an error listing the known ones.
template <class Enum>
Enum one_of(TableReader& r, const std::string& key, const std::string& fallback,
            std::initializer_list<std::pair<const char*, Enum>> choices) {
  const std::string name = r.string(key, fallback);
  std::string known;
  for (const auto& [choice, value] : choices) {
    if (name == choice) return value;
    known += (known.empty() ? "" : ", ") + std::string(choice);
  }
  r.fail(key, "= \"" + name + "\" (known: " + known + ")");
}

FlowSpec read_flow(toml::table& root, TableReader& top, const std::string& file) {
  FlowSpec flow;
  {
    toml::table* t = top.subtable("fluid_properties");
    if (!t) top.fail("fluid_properties", "is missing (rho, nu, gravity)");
    TableReader r(*t, "fluid_properties", file);
    flow.fluid.rho = r.positive("rho", 1000.0);
    flow.fluid.nu = r.positive("nu");
    flow.fluid.gravity = r.point("gravity", Vec2(0.0, -9.81));
    r.finish();
  }
  if (toml::table* t = top.subtable("temperature")) {
    // TemperatureSpec: its presence switches temperature on
    TableReader r(*t, "temperature", file);
    TemperatureSpec temperature;
    temperature.diffusivity = r.positive("diffusivity");
    temperature.initial = r.finite("initial", 0.0);
    temperature.reference = r.finite("reference", temperature.initial);
    temperature.expansion = r.finite("expansion", 0.0);
    temperature.mean_gradient = r.point("mean_gradient", Vec2::Zero());
    if (!temperature.mean_gradient.allFinite()) r.fail("mean_gradient", "must be finite");
    r.finish();
    flow.temperature = temperature;
  }
  if (toml::table* t = top.subtable("turbulence")) {
    // TurbulenceSpec: its presence with model = "k-epsilon" switches k-epsilon on
    TableReader r(*t, "turbulence", file);
    const std::string model = r.string("model");
    if (model != "k-epsilon") r.fail("model", "= \"" + model + "\" (known: k-epsilon)");
    TurbulenceSpec c;
    c.c_mu = r.positive("c_mu", c.c_mu);
    c.c_eps1 = r.positive("c_eps1", c.c_eps1);
    c.c_eps2 = r.positive("c_eps2", c.c_eps2);
    c.sigma_k = r.positive("sigma_k", c.sigma_k);
    c.sigma_eps = r.positive("sigma_eps", c.sigma_eps);
    c.kappa = r.positive("kappa", c.kappa);
    c.c_r = r.finite("c_r", c.c_r);
    c.k_min = r.positive("k_min", c.k_min);
    c.epsilon_min = r.positive("epsilon_min", c.epsilon_min);
    c.initial_k = r.positive("initial_k", std::max(c.initial_k, c.k_min));
    c.initial_epsilon = r.positive("initial_epsilon", std::max(c.initial_epsilon, c.epsilon_min));
    if (r.has("log_law_u_star")) {
      c.log_law_u_star = r.positive("log_law_u_star");
      c.log_law_depth = r.positive("log_law_depth");
    } else if (r.has("log_law_depth")) {
      r.fail("log_law_depth", "needs log_law_u_star (the start of eq. 38)");
    }
    r.finish();
    flow.turbulence = c;
  }
  {
    TableReader r(*top.subtable("time"), "time", file);
    flow.time.end_time = r.positive("end");
    flow.time.cfl = r.positive("cfl", 0.2);
    flow.time.viscous = r.positive("viscous", 0.125);
    flow.time.force = r.positive("force", 0.25);
    if (r.has("dt_max")) flow.time.dt_max = r.positive("dt_max");
    flow.time.viscous_step = one_of<ViscousStep>(r, "viscous_step", "explicit",
                                                 {{"explicit", ViscousStep::explicit_step},
                                                  {"implicit", ViscousStep::implicit_step}});
    if (flow.time.viscous_step == ViscousStep::implicit_step && flow.turbulence) {
      r.fail("viscous_step", "= \"implicit\" is not available with [turbulence] (the k-epsilon "
                             "viscous term stays explicit)");
    }
    if (flow.time.cfl > 1.0) r.fail("cfl", "= " + format_number(flow.time.cfl) + " must be <= 1");
    r.finish();
  }
  {
    TableReader r(top.subtable_or_empty("pressure"), "pressure", file);
    auto& s = flow.pressure.solver;
    s.kind = parse_enum<LinearSolverKind>(r, "solver", "bicgstab", linear_solver_kind);
    s.preconditioner = parse_enum<PreconditionerKind>(r, "preconditioner", "auto", preconditioner_kind);
    s.tolerance = r.positive("tolerance", 1e-8);
    if (s.tolerance >= 1.0) r.fail("tolerance", "= " + format_number(s.tolerance) + " must be < 1");
    s.max_iterations = static_cast<int>(r.integer_in("max_iterations", 5000, 1, 1000000000));
    s.amg_setup_reuse = static_cast<int>(r.integer_in("amg_setup_reuse", s.amg_setup_reuse, 1, 1000000));
    s.amg_refresh_ratio = r.positive("amg_refresh_ratio", s.amg_refresh_ratio);
    s.amg_min_rows = static_cast<int>(r.integer_in("amg_min_rows", s.amg_min_rows, 1, 2000000000));
    if (s.amg_refresh_ratio < 1.0) r.fail("amg_refresh_ratio", "= " + format_number(s.amg_refresh_ratio) + " must be >= 1");
    flow.pressure.gradient = one_of<PressureGradient>(r, "gradient", "G-renormalised",
                                                      {{"G+", PressureGradient::plus},
                                                       {"G-", PressureGradient::minus},
                                                       {"G-renormalised", PressureGradient::renormalised}});
    flow.pressure.consistent_laplacian = r.boolean("consistent_laplacian", true);
    flow.pressure.inflow_neumann = r.boolean("inflow_neumann", true);
    flow.pressure.dry_vertex_concentration = r.non_negative("dry_vertex_concentration", 0.75);
    if (flow.pressure.dry_vertex_concentration >= 1.0) {
      r.fail("dry_vertex_concentration", "= " + format_number(flow.pressure.dry_vertex_concentration) + " must be < 1");
    }
    flow.pressure.free_surface_threshold = r.positive("free_surface_threshold", 1.5);
    if (flow.pressure.free_surface_threshold >= 2.0) {
      r.fail("free_surface_threshold", "= " + format_number(flow.pressure.free_surface_threshold) +
                                           " must be below 2, the position divergence inside the "
                                           "fluid (else every particle is at the surface)");
    }
    flow.pressure.warm_start = r.boolean("warm_start", true);
    r.finish();
  }
  {
    TableReader r(top.subtable_or_empty("shifting"), "shifting", file);
    flow.shifting.coefficient = r.non_negative("coefficient", 2.0);
    flow.shifting.surface = one_of<ShiftingSurface>(r, "surface", "tangential",
                                                    {{"tangential", ShiftingSurface::tangential},
                                                     {"frozen", ShiftingSurface::frozen},
                                                     {"neighbours_full", ShiftingSurface::neighbours_full}});
    r.finish();
  }
  {
    TableReader r(top.subtable_or_empty("velocity_filter"), "velocity_filter", file);
    flow.velocity_filter.coefficient = r.non_negative("coefficient", 0.0);
    // eps <= 1 / max_a sum_b V_b w_ab never adds energy (velocity_filter.hpp); 0.5 keeps that with
    // a margin for compacted particles (the sum reaches about 1 there).
    if (flow.velocity_filter.coefficient > 0.5) {
      r.fail("coefficient", "= " + format_number(flow.velocity_filter.coefficient) +
                                " must be <= 0.5 (above it the filter can add kinetic energy)");
    }
    flow.velocity_filter.region = one_of<VelocityFilterRegion>(
        r, "region", "surface_layer",
        {{"surface_layer", VelocityFilterRegion::surface_layer}, {"everywhere", VelocityFilterRegion::everywhere}});
    r.finish();
  }
  {
    TableReader r(top.subtable_or_empty("output"), "output", file);
    flow.output.interval = r.positive("interval", flow.time.end_time / 10.0);
    flow.output.checkpoint_interval = r.non_negative("checkpoint_interval", 0.0);
    flow.output.checkpoint_wall_time = r.non_negative("checkpoint_wall_time", 60.0);
    flow.output.probe_every_step = r.boolean("probe_every_step", false);
    flow.output.fields = r.strings("fields", flow.output.fields);
    for (const auto& f : flow.output.fields) {
      if (f != "velocity" && f != "pressure" && f != "gamma" && f != "kind" && f != "free_surface" && f != "volume") {
        r.fail("fields", "contains \"" + f + "\" (known: velocity, pressure, gamma, kind, free_surface, volume)");
      }
    }
    flow.output.sort_interval = static_cast<int>(r.integer_in("sort_interval", 20, 1, 1000000000));
    r.finish();
  }
  {
    TableReader r(top.subtable_or_empty("initial"), "initial", file);
    flow.initial.velocity = r.point("velocity", Vec2::Zero());
    if (r.has("hydrostatic_level")) flow.initial.hydrostatic_level = r.finite("hydrostatic_level");
    r.finish();
  }
  {
    TableReader r(top.subtable_or_empty("physical_bounds"), "physical_bounds", file);
    if (r.has("speed")) flow.bounds.speed = r.positive("speed");
    if (r.has("elevation")) {
      flow.bounds.elevation = r.number("elevation");
      if (!std::isfinite(*flow.bounds.elevation)) r.fail("elevation", "= " + format_number(*flow.bounds.elevation) + " must be finite");
      if (flow.fluid.gravity.norm() == 0.0) r.fail("elevation", "needs gravity: the elevation is measured along -g");
    }
    r.finish();
  }
  if (toml::array* probes = top.table_array("probe")) {
    for (std::size_t i = 0; i < probes->size(); ++i) {
      TableReader r(*probes->get(i)->as_table(), "probe." + std::to_string(i), file);
      ProbeSpec probe;
      probe.name = r.string("name");
      // The name becomes probes/<name>.csv: a plain file name inside --out, one per probe.
      const bool plain =
          !probe.name.empty() && probe.name.front() != '.' &&
          std::all_of(probe.name.begin(), probe.name.end(), [](char c) {
            return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
          });
      if (!plain)
        r.fail("name",
               "= \"" + printable(probe.name) +
                   "\" must be a file name: letters, digits, '_', '-', '.', not starting with '.'");
      for (const auto& other : flow.probes) {
        if (other.name == probe.name)
          r.fail("name", "= \"" + probe.name +
                             "\" is the name of another probe (each writes probes/<name>.csv)");
      }
      const std::string kind = r.string("kind", "point");
      if (kind == "elevation") {
        // the free surface's elevation: no field to choose
        r.forbid("field", "is not read by kind = \"elevation\" (it measures the free surface)");
      } else {
        probe.field = r.string("field", "pressure");
        if (probe.field != "pressure" && probe.field != "velocity") {
          r.fail("field", "= \"" + probe.field + "\" (known: pressure, velocity)");
        }
      }
      if (kind == "elevation") {
        probe.kind = ProbeSpec::Kind::elevation;
        probe.x = r.numbers("x");
        if (probe.x.empty()) r.fail("x", "must list at least one gauge position");
        if (probe.x.size() > 100000)
          r.fail("x", "lists " + std::to_string(probe.x.size()) + " gauges (at most 100000)");
      } else if (kind == "point") {
        probe.kind = ProbeSpec::Kind::point;
        probe.from = r.point("at");
      } else if (kind == "line" || kind == "section") {
        probe.kind = kind == "line" ? ProbeSpec::Kind::line : ProbeSpec::Kind::section;
        probe.from = r.point("from");
        probe.to = r.point("to");
        if ((probe.to - probe.from).norm() <= 0.0) r.fail("to", "must differ from 'from'");
        probe.n_points = static_cast<int>(r.integer_in("n_points", 21, 2, 100000));
      } else {
        r.fail("kind", "= \"" + kind + "\" (known: point, line, section, elevation)");
      }
      r.finish();
      flow.probes.push_back(probe);
    }
  }
  (void)root;
  return flow;
}

// Walks "a.b.2.c" through tables and arrays and sets the last key to the parsed value. The path
// is bare TOML keys (letters, digits, '_', '-') and decimal array indices; the value is one TOML
// value on one line.
void apply_override(toml::table& root, const std::string& assignment, const std::string& file) {
  const auto fail = [&](const std::string& why) {
    throw InputError(file + ": --set '" + printable(assignment) + "': " + why);
  };
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) fail("must read key.path=value");
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  if (std::any_of(text.begin(), text.end(),
                  [](char c) { return c == '\n' || c == '\r' || c == '\0'; })) {
    fail("the value must be on one line");
  }
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const auto dot = path.find('.', start);
    parts.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  for (const auto& part : parts) {
    const bool bare = !part.empty() && std::all_of(part.begin(), part.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
    });
    if (!bare) fail("key '" + printable(part) + "' is not a bare key (letters, digits, '_', '-')");
  }
  if (static_cast<int>(parts.size()) > kMaxKeyDepth)
    fail("the key path is deeper than " + std::to_string(kMaxKeyDepth));
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + text);
  } catch (const toml::parse_error&) {
    parsed.insert_or_assign("v", text);  // a bare word: take it as a string
  }
  if (parsed.size() != 1 || !parsed.contains("v")) fail("the value must be one TOML value");
  toml::node* node = &root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    toml::node* next = nullptr;
    if (auto* t = node->as_table()) {
      if (!t->contains(parts[i])) t->insert_or_assign(parts[i], toml::table{});
      next = t->get(parts[i]);
    } else if (auto* a = node->as_array()) {
      const std::string& index = parts[i];
      if (!std::all_of(index.begin(), index.end(), [](char c) { return c >= '0' && c <= '9'; })) {
        std::string array = parts[0];
        for (std::size_t k = 1; k < i; ++k) array += "." + parts[k];
        fail("'" + printable(index) + "' is not an index of the array '" + array + "' (0, 1, ...)");
      }
      if (index.size() > 9 || std::stoul(index) >= a->size()) {
        fail("index " + index + " is out of range (the array has " + std::to_string(a->size()) +
             " entries)");
      }
      next = a->get(std::stoul(index));
    }
    if (!next) fail("'" + parts[i] + "' does not name a table");
    node = next;
  }
  auto* table = node->as_table();
  if (!table) fail("'" + printable(path) + "' does not name a key of a table");
  table->insert_or_assign(parts.back(), *parsed.get("v"));
}

// Positions must resolve dr: a coordinate beyond kMaxCoordinateOverDr dr leaves too few bits for
// the lattice step (at 1e17 m, x + dr == x and the fill never ends). A fluid region must enclose
// at least half a lattice cell (a zero-area polygon would fill its edges).
constexpr double kMaxCoordinateOverDr = 1e8;

void check_scale(const Scene& scene, const std::string& file) {
  const double dr = scene.numerics.dr;
  const auto check = [&](const std::string& key, const Vec2& p) {
    const double largest = p.cwiseAbs().maxCoeff();
    if (!(largest / dr <= kMaxCoordinateOverDr)) {
      throw InputError(file + ": key '" + key + "' has the point " + format_point<2>(p) + ", " +
                       format_number(largest / dr) + " dr from the origin with numerics.dr = " +
                       format_number(dr) + " (at most " + format_number(kMaxCoordinateOverDr) +
                       " dr: positions must resolve dr)");
    }
  };
  for (std::size_t i = 0; i < scene.boundaries.size(); ++i) {
    for (const auto& p : scene.boundaries[i].points) check("boundary." + std::to_string(i), p);
  }
  for (std::size_t i = 0; i < scene.fluids.size(); ++i) {
    const auto& poly = scene.fluids[i].polygon;
    double twice_area = 0.0;
    for (std::size_t k = 0; k < poly.size(); ++k) {
      check("fluid." + std::to_string(i), poly[k]);
      const Vec2& a = poly[k];
      const Vec2& b = poly[(k + 1) % poly.size()];
      twice_area += a.x() * b.y() - b.x() * a.y();
    }
    if (!(0.5 * std::abs(twice_area) >= 0.5 * dr * dr)) {
      throw InputError(
          file + ": key 'fluid." + std::to_string(i) + "' ('" + scene.fluids[i].name +
          "') encloses " + format_number(0.5 * std::abs(twice_area)) +
          " m^2, less than half a lattice cell (dr^2 / 2 = " + format_number(0.5 * dr * dr) + ")");
    }
  }
  if (scene.periodicity.periodic[0]) {
    check("periodic.x",
          Vec2(scene.periodicity.lo.x(), scene.periodicity.lo.x() + scene.periodicity.length.x()));
  }
  // Fluid regions and probes must reach into the boundaries' box: a region beyond it filled
  // nothing and was dropped without a word, a probe beyond it reported NaN at every time.
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& line : scene.boundaries) {
    for (const auto& p : line.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  }
  if (scene.periodicity.periodic[0]) {
    lo.x() = scene.periodicity.lo.x();
    hi.x() = scene.periodicity.lo.x() + scene.periodicity.length.x();
  }
  const std::string box = "[" + format_number(lo.x()) + ", " + format_number(hi.x()) + "] x [" +
                          format_number(lo.y()) + ", " + format_number(hi.y()) + "]";
  const auto inside = [&](const Vec2& p) {
    return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
  };
  for (std::size_t i = 0; i < scene.fluids.size(); ++i) {
    Vec2 region_lo = Vec2::Constant(std::numeric_limits<double>::infinity()),
         region_hi = -region_lo;
    for (const auto& p : scene.fluids[i].polygon)
      region_lo = region_lo.cwiseMin(p), region_hi = region_hi.cwiseMax(p);
    if ((region_lo.array() >= hi.array()).any() || (region_hi.array() <= lo.array()).any()) {
      throw InputError(file + ": key 'fluid." + std::to_string(i) + "' ('" + scene.fluids[i].name +
                       "') lies outside the boundaries' box " + box + ": it would fill nothing");
    }
  }
  if (scene.flow) {
    for (std::size_t i = 0; i < scene.flow->probes.size(); ++i) {
      const auto& probe = scene.flow->probes[i];
      if (probe.kind == ProbeSpec::Kind::elevation) {
        for (std::size_t j = 0; j < probe.x.size(); ++j) {
          if (probe.x[j] < lo.x() || probe.x[j] > hi.x()) {
            throw InputError(file + ": key 'probe." + std::to_string(i) + ".x[" +
                             std::to_string(j) + "]' = " + format_number(probe.x[j]) +
                             " lies outside the boundaries' box " + box +
                             ": the gauge would report NaN");
          }
        }
        continue;
      }
      const bool point = probe.kind == ProbeSpec::Kind::point;
      for (const auto& [key, p] :
           {std::pair<std::string, Vec2>{point ? "at" : "from", probe.from}, {"to", probe.to}}) {
        if (point && key == "to") continue;
        if (!inside(p)) {
          throw InputError(file + ": key 'probe." + std::to_string(i) + "." + key +
                           "' = " + format_point<2>(p) + " lies outside the boundaries' box " +
                           box + ": the probe would report NaN");
        }
      }
    }
  }
  if (scene.flow) {
    for (std::size_t i = 0; i < scene.flow->probes.size(); ++i) {
      check("probe." + std::to_string(i), scene.flow->probes[i].from);
      check("probe." + std::to_string(i), scene.flow->probes[i].to);
      for (const double x : scene.flow->probes[i].x)
        check("probe." + std::to_string(i), Vec2(x, 0.0));
    }
  }
}

Scene scene_from_table(toml::table& root, const std::string& file) {
  Scene scene;
  scene.source = file;
  TableReader r(root, "", file);
  scene.title = r.string("title", "");
  const int64_t dimension = r.integer("dimension", 2);
  if (dimension != 2)
    r.fail("dimension", "= " + std::to_string(dimension) + ": only 2 is implemented so far");
  scene.dimension = 2;

  toml::table* numerics = r.subtable("numerics");
  if (!numerics) r.fail("numerics", "is missing (needs at least dr)");
  {
    TableReader n(*numerics, "numerics", file);
    scene.numerics.dr = n.positive("dr");
    scene.numerics.h_over_dr = n.positive("h_over_dr", 2.0);
    if (scene.numerics.h_over_dr < 1.0 || scene.numerics.h_over_dr > 8.0) {
      n.fail("h_over_dr", "= " + format_number(scene.numerics.h_over_dr) + " must lie in [1, 8]");
    }
    n.finish();
  }
  if (!root.contains("lattice")) root.insert_or_assign("lattice", toml::table{});
  {
    TableReader l(*r.subtable("lattice"), "lattice", file);
    if (l.has("origin")) scene.lattice.origin = l.point("origin");
    scene.lattice.perturbation = l.number("perturbation", 0.0);
    if (!(scene.lattice.perturbation >= 0.0 && scene.lattice.perturbation <= kMaxLatticePerturbation)) {
      l.fail("perturbation", "= " + format_number(scene.lattice.perturbation) + " must lie in [0, " +
                                 format_number(kMaxLatticePerturbation) + "]");
    }
    const int64_t seed = l.integer("seed", 1);
    if (seed < 0) l.fail("seed", "must be >= 0");
    scene.lattice.seed = static_cast<std::uint64_t>(seed);
    l.finish();
  }
  toml::array* boundaries = r.table_array("boundary");
  if (!boundaries || boundaries->empty()) r.fail("boundary", "is missing: give at least one [[boundary]]");
  for (std::size_t i = 0; i < boundaries->size(); ++i) {
    scene.boundaries.push_back(read_boundary(*boundaries->get(i)->as_table(),
                                             "boundary." + std::to_string(i), file));
  }
  toml::array* fluids = r.table_array("fluid");
  if (!fluids || fluids->empty()) r.fail("fluid", "is missing: give at least one [[fluid]]");
  for (std::size_t i = 0; i < fluids->size(); ++i) {
    scene.fluids.push_back(read_fluid(*fluids->get(i)->as_table(), "fluid." + std::to_string(i), file));
  }
  if (toml::table* periodic = r.subtable("periodic")) {
    TableReader p(*periodic, "periodic", file);
    if (p.has("x")) {
      const Vec2 range = p.point("x");
      if (!(range.y() > range.x())) p.fail("x", "must be [x_min, x_max] with x_max > x_min");
      scene.periodicity.periodic[0] = true;
      scene.periodicity.lo.x() = range.x();
      scene.periodicity.length.x() = range.y() - range.x();
      for (const auto& line : scene.boundaries) {
        for (const auto& q : line.points) {
          if (q.x() < range.x() - 1e-12 || q.x() > range.y() + 1e-12) {
            p.fail("x", "= [" + format_number(range.x()) + ", " + format_number(range.y()) + "]: boundary '" +
                            line.name + "' has the point " + format_point<2>(q) + " outside the period");
          }
        }
      }
    }
    p.finish();
  }
  if (toml::table* check = r.subtable("operator_check")) scene.operator_check = read_operator_check(*check, file);
  if (r.has("time")) scene.flow = read_flow(root, r, file);
  // A log-law inlet (eq. 38) takes the scene's log-law constants and viscosity.
  for (std::size_t i = 0; i < scene.boundaries.size(); ++i) {
    auto& opening = scene.boundaries[i].opening;
    if (scene.boundaries[i].kind != BoundaryKind::velocity || opening.profile != OpeningSpec::Profile::log_law) continue;
    if (!scene.flow) {
      throw InputError(file + ": key 'boundary." + std::to_string(i) +
                       ".profile' = \"log_law\" needs a flow scene ([time] and [fluid_properties]: eq. 38 needs nu)");
    }
    const TurbulenceSpec c = scene.flow->turbulence ? *scene.flow->turbulence : TurbulenceSpec{};
    opening.log_law_kappa = c.kappa;
    opening.log_law_c_r = c.c_r;
    opening.log_law_c_mu = c.c_mu;
    opening.log_law_nu = scene.flow->fluid.nu;
  }
  for (std::size_t i = 0; i < scene.boundaries.size(); ++i) {
    const auto& thermal = scene.boundaries[i].thermal;
    if ((thermal.temperature || thermal.heat_flux) && !(scene.flow && scene.flow->temperature)) {
      throw InputError(file + ": key 'boundary." + std::to_string(i) + "." +
                       (thermal.temperature ? "temperature" : "heat_flux") +
                       "' needs a [temperature] table (temperature is off in this scene)");
    }
  }
  r.finish();
  check_scale(scene, file);
  std::ostringstream out;
  out << root << "\n";
  scene.resolved_toml = out.str();
  for (auto&& [key, node] : root) {
    const std::string k(key.str());
    if (k == "title" || k == "output" || k == "probe") continue;
    std::ostringstream text;
    if (k == "time") {
      toml::table time = *node.as_table();
      time.erase("end");
      text << time;
    } else {
      node.visit([&](auto&& v) { text << v; });
    }
    const std::string t = text.str();
    scene.fingerprint[k] = fnv1a_64(t.data(), t.size());
  }
  return scene;
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& source,
                  const std::vector<std::string>& overrides) {
  if (const auto [depth, line] = deepest_key_chain(text); depth > kMaxKeyDepth) {
    throw InputError(source + ":" + std::to_string(line) + ": keys nested " +
                     std::to_string(depth) + " levels deep (at most " +
                     std::to_string(kMaxKeyDepth) + ")");
  }
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << source << ":" << e.source().begin.line << ":" << e.source().begin.column
        << ": malformed TOML: " << e.description();
    throw InputError(msg.str());
  }
  for (const auto& o : overrides) apply_override(root, o, source);
  return scene_from_table(root, source);
}

Scene read_scene(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(path + ": is not a regular file (a scene is a TOML file)");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(path + ": cannot read the scene file: " + ec.message());
  if (size > kMaxSceneBytes) {
    throw InputError(path + ": " + std::to_string(size) +
                     " bytes is too large for a scene file (at most " +
                     std::to_string(kMaxSceneBytes) + ")");
  }
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the scene file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_scene(buffer.str(), path, overrides);
}

}  // namespace sluice
