#pragma once
/// \file error.hpp
/// Errors the user can act on. Each message is one line naming where the problem is
/// ("scene.toml:12: stage.0.rate: must be finite"), so the CLI prints it and exits 1.

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

namespace staples {

/// Bad input: a scene, a state file, a command-line value.
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;  ///< runtime_error's constructors
};

/// A run that went numerically bad (non-finite values, an overlap or step past the
/// safety bound, a box that would become smaller than a staple).
class SimulationError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;  ///< runtime_error's constructors
};

/// A run stopped by SIGINT/SIGTERM inside a long pass before its first step (random
/// sequential addition of a large N): nothing has been written.
class Interrupted : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;  ///< runtime_error's constructors
};

/// Formats "file:line: key: message" (line omitted when 0, key omitted when empty).
std::string located(const std::string& file, int line, const std::string& key, const std::string& message);

}  // namespace staples

namespace staples {

/// The candidate nearest to `word` by edit distance (case-insensitive), or "" when none
/// is close enough to be a likely typo (distance at most 1 for short words, else a third
/// of the word's length, at most 3).
std::string nearest(const std::string& word, const std::vector<std::string>& candidates);

/// "; did you mean `x`?" for the nearest candidate, or "" when none is close.
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

/// The operating system's reason for the last failed call (strerror(errno)).
std::string os_reason();

/// The flag a signal sets to stop the run in progress (RunOptions::stop), for the long
/// passes that poll it between their pieces (placement, packing compression, trajectory
/// export); null when no run is being stopped by one. Set by run_scene for its run.
void set_stop_flag(const std::atomic<bool>* flag);
/// The flag set_stop_flag installed; null when none.
const std::atomic<bool>* stop_flag();
/// Throws Interrupted("interrupted during <what>") when the stop flag is set.
void poll_stop(const char* what);

}  // namespace staples
