#pragma once
/// \file scene_keys.hpp
/// The table of every scene key: type, default, unit and meaning. The scene parser takes
/// its allowed keys from it (scene.cpp, observables.cpp, render/frame_settings.cpp), and
/// docs/scenes.md is generated from it (`staples keys --markdown`), so the two cannot
/// drift; a test compares them.

#include <string>
#include <vector>

namespace staples {

/// One scene key. `section` is "" (top level), "system", "integrator", "neighbours",
/// "stage" (each [[stage]] table), "output", "render" or "observables".
struct SceneKey {
    const char* section;        ///< "" or the table it is in
    const char* name;           ///< key name within its section
    const char* type;           ///< TOML type, as docs/scenes.md says it
    const char* default_value;  ///< default, as text ("required", "0.02")
    const char* unit;           ///< unit ("D", "1", "time"); "" when none
    const char* meaning;        ///< what it sets
};

/// Every key, in the order of docs/scenes.md.
const std::vector<SceneKey>& scene_keys();

/// The key names of one section, in table order.
std::vector<std::string> section_keys(const std::string& section);

/// The default of a numeric key ("integrator.dt_min") as the table states it: the one
/// place a default is written. Throws std::logic_error for a key that is not in the table
/// or whose default is not a number.
double key_default(const std::string& dotted_key);

/// docs/scenes.md as text.
std::string scene_keys_markdown();

}  // namespace staples
