#pragma once
/// \file io.hpp
/// State files and trajectories in extended XYZ (docs/physics.md, "State files").

#include "state.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace staples {

/// Extra per-staple columns written after theta (e.g. omega:R:1, z:I:1).
struct ExtraColumns {
    std::vector<double> angular_velocity;  ///< written as omega:R:1 when not empty
    std::vector<int> contact_number;       ///< written as z:I:1 when not empty
};

/// x of r moved by a box side, if need be, into the cell that state files declare:
/// Origin + u (L, 0) + v (S, L), u, v in [0, 1), Origin = (-(L + S)/2, -L/2)
/// (docs/physics.md, "State files"); r must lie in [-L/2, L/2)^2.
double cell_x(const Box& box, const Eigen::Vector2d& r);

/// One frame as text, numbers with 17 significant digits so that it reloads bit for bit.
std::string format_frame(const State& state, const ExtraColumns& extra = {});

class OutputSet;

/// Writes one frame to a temporary file beside `path`, fsync'd, and renames it into place.
void write_state(const std::filesystem::path& path, const State& state, const ExtraColumns& extra = {});
/// The same, and notes `path` in a run's `outputs` (output_dir.hpp).
void write_state(OutputSet& outputs, const std::filesystem::path& path, const State& state,
                 const ExtraColumns& extra = {});

/// Appends one whole frame to a trajectory file.
void append_frame(const std::filesystem::path& path, const State& state, const ExtraColumns& extra = {});
/// The same, and notes `path` in a run's `outputs` (output_dir.hpp).
void append_frame(OutputSet& outputs, const std::filesystem::path& path, const State& state,
                  const ExtraColumns& extra = {});

/// Moves every r_i to the reference point of `drag` so that the rods stay where they
/// are (r_new = r_old + (c_old - c_new) R(theta) (0, 1)), then wraps the positions.
void convert_drag(State& state, DragModel drag);

/// Reads the first frame of a state file. With `drag` set, a file written under another
/// drag model is converted so that the rods stay where they are. Throws InputError
/// naming the file, line and key.
State read_state(const std::filesystem::path& path, std::optional<DragModel> drag = {});

/// Reads every frame of a trajectory.
std::vector<State> read_trajectory(const std::filesystem::path& path, std::optional<DragModel> drag = {});

/// Reads every frame of a trajectory with its extra columns (omega when the frame has
/// one; empty otherwise), one ExtraColumns per frame.
std::vector<State> read_trajectory(const std::filesystem::path& path, std::vector<ExtraColumns>& extras);

/// Parses frames from text (`name` is used in error messages); at most `max_frames`.
std::vector<State> parse_frames(const std::string& text, const std::string& name, std::optional<DragModel> drag,
                                std::size_t max_frames, std::vector<ExtraColumns>* extras = nullptr);

/// Writes text to a temporary file beside `path` (`path`.tmp) and renames it into
/// place, so a reader never sees half a file; with `durable`, the data is fsync'd before
/// the rename and the directory after it (for files whose loss would lose work). Errors
/// name the OS reason.
void write_file_atomic(const std::filesystem::path& path, const std::string& text, bool durable = false);
/// The same, and notes `path` in a run's `outputs` (output_dir.hpp) once it is in place.
void write_file_atomic(OutputSet& outputs, const std::filesystem::path& path, const std::string& text,
                       bool durable = false);

/// fsync of a file written in place (appended rows), so a checkpoint that counts its
/// bytes never counts bytes a crash could lose. Silently does nothing when it cannot.
void sync_file(const std::filesystem::path& path);
/// fsync of the directory holding `path` (makes a rename durable).
void sync_directory_of(const std::filesystem::path& path);

/// Reads a whole file; throws InputError with the OS reason when it cannot.
std::string read_file(const std::filesystem::path& path);

}  // namespace staples
