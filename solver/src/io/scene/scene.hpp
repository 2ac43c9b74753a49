// A scene: everything a run needs, read from a TOML file (strict: an unknown key, a value of the
// wrong type or out of range is an error naming the file and the key path). Every default that
// was filled in is recorded, so the resolved scene written beside a run reproduces it.
#pragma once

#include <string>
#include <vector>

#include "scene_spec.hpp"

namespace sluice {

// overrides: "key.path=value" (value in TOML syntax; a bare word is taken as a string).
Scene read_scene(const std::string& path, const std::vector<std::string>& overrides = {});

// Same, from text (source names it in messages).
Scene parse_scene(const std::string& text, const std::string& source,
                  const std::vector<std::string>& overrides = {});

}  // namespace sluice
