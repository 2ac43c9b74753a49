// The table of scene keys: every key the scene reader (scene.cpp) may read, with its type,
// default, range, unit and meaning. The reader consults it for every key it asks for and refuses,
// as a programming error, a key the table lacks; `sluice keys` prints it and the README's key
// table is generated from it, so the documentation and the reader cannot drift apart.
//
// A key is named by its pattern: dotted, with [] for an entry of an array of tables
// ("boundary[].name", "fluid[].box.min").
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace sluice {

struct SceneKey {
  std::string_view pattern;
  std::string_view type;           // number, integer, boolean, string, point, ...
  std::string_view default_value;  // "required", "none" (optional, unset) or the value
  std::string_view range;          // allowed values, "" where any value of the type
  std::string_view unit;           // SI unit, "1" for a pure number, "" for text and tables
  std::string_view meaning;
};

std::span<const SceneKey> scene_keys();

// The pattern of a key path: decimal segments (array indices) become [] on the segment before,
// "boundary.3.name" -> "boundary[].name".
std::string scene_key_pattern(std::string_view path);

// The entry of a pattern, or nothing.
std::optional<SceneKey> find_scene_key(std::string_view pattern);

// The table as a Markdown table (one row per key, header included) or as a JSON array.
std::string scene_keys_markdown();
std::string scene_keys_json();

}  // namespace sluice
