#pragma once
/// \file sweep_grid.hpp
/// The pieces of `staples sweep` that every way of running a grid shares (local
/// processes, one point at a time under Slurm, ranks of an MPI job): the grid read from
/// the sweep file, its points in their fixed order, and running one point as a child
/// `staples run` in its own directory.
///
/// A point's directory holds, besides the run's own files:
///   statepoint.json  the point's index, name, grid values, every --set override and the
///                    hash of the scene as run (the layout signac-style tools index);
///   log.txt          the run's stdout and stderr (a resumed run appends);
///   exit.json        the exit code of its last attempt, with the error line if it failed.

#include <filesystem>
#include <optional>
#include <string>
#include <sys/types.h>
#include <vector>

namespace staples::cli {

struct Axis {
    std::string name;                 ///< as written in [grid]
    std::vector<std::string> keys;    ///< scene keys it sets
    std::vector<std::string> values;  ///< TOML text of each value, then each label
};

struct Sweep {
    std::string file;
    std::filesystem::path scene;
    std::filesystem::path out;
    int jobs = 0;
    int threads = 1;
    std::vector<std::string> sets;
    std::vector<Axis> axes;
};

struct Point {
    std::size_t index = 0;                ///< place in the grid's fixed order
    std::string name;                     ///< directory name
    std::vector<std::string> labels;      ///< value per axis, as text
    std::vector<std::string> overrides;   ///< --set strings of its grid values
    std::filesystem::path dir;
};

/// Where a point stands, from its directory.
struct PointState {
    enum Kind { missing, interrupted, failed, finished } kind = missing;
    int exit_code = 0;
    std::string error;  ///< the failed attempt's error line
};

/// How to start a point: `staples run` arguments (after the program name).
struct PointLaunch {
    std::vector<std::string> args;
    bool resume = false;
};

Sweep read_sweep(const std::filesystem::path& path);
std::vector<Point> grid_points(const Sweep& sw);
PointState point_state(const std::filesystem::path& dir);
/// Writes statepoint.json and chooses a fresh run or a resume; nullopt when the point's
/// scene does not load (recorded as its failure in exit.json and log.txt). Throws when
/// the directory holds a run of another scene.
std::optional<PointLaunch> prepare_point(const Sweep& sw, const Point& p);
/// Starts the point's run as a child process (stdout and stderr to its log.txt).
pid_t spawn_point(const Point& p, const PointLaunch& l);
/// Records the end of a point's run (exit.json) from its wait status; returns the exit
/// code recorded: 0 finished, 130 interrupted (resumable), else failed.
int finish_point(const Point& p, int wait_status);
/// Runs one point to its end in the foreground, forwarding SIGINT and SIGTERM to it;
/// returns finish_point's code (0 too when the point had already finished).
int run_point(const Sweep& sw, const Point& p, bool quiet);
/// OUT/sweep.csv from the points' directories.
void write_combined(const Sweep& sw, const std::vector<Point>& points);

/// `--mpi`: the points handed out to the ranks of an MPI job; rank 0 writes sweep.csv.
/// Returns the process's exit code.
int sweep_mpi(const Sweep& sw, const std::vector<Point>& points, bool quiet);

}  // namespace staples::cli
