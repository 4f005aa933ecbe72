#pragma once
/// \file error.hpp
/// Errors the user can act on. Each message is one line naming where the problem is
/// ("scene.toml:12: stage.0.rate: must be finite"), so the CLI prints it and exits 1.

#include <stdexcept>
#include <string>

namespace staples {

/// Bad input: a scene, a state file, a command-line value.
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// A run that went numerically bad (non-finite values, an overlap or step past the
/// safety bound, a box that would become smaller than a staple).
class SimulationError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Formats "file:line: key: message" (line omitted when 0, key omitted when empty).
std::string located(const std::string& file, int line, const std::string& key,
                    const std::string& message);

}  // namespace staples
