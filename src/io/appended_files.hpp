#pragma once
// Files that a run appends to as it goes (measurements.csv, samples.csv,
// stress_windows.csv), and cut back to a checkpoint's lengths when it resumes.

#include <filesystem>
#include <string>

namespace staples {

/// The length of a file (0 when it does not exist).
long long file_bytes(const std::filesystem::path& path);
/// Cuts a file back to `bytes` (a resumed run: what was appended after the checkpoint);
/// throws InputError when it is shorter.
void truncate_file(const std::filesystem::path& path, long long bytes);
/// Appends text to a file in one write (one whole row per write); throws InputError when
/// it cannot.
void append_file(const std::filesystem::path& path, const std::string& text);

}  // namespace staples
