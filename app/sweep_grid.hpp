#pragma once
/// \file sweep_grid.hpp
/// The pieces of `staples sweep` that every way of running a grid shares (local
/// processes, one point at a time under Slurm, ranks of an MPI job): the grid read from
/// the sweep file, its points in their fixed order, and running one point as a child
/// `staples run` in its own directory.
///
/// A point's directory holds, besides the run's own files:
///   statepoint.json  the point's index, name, grid values, every --set override, the
///                    hash of the scene as run (the layout signac-style tools index) and
///                    the point's identity (PointIdentity);
///   log.txt          the run's stdout and stderr (a resumed run appends);
///   exit.json        the exit code of its last attempt, with the error line if it failed;
///   .lock            while a process writes there (output_dir.hpp's DirLock).
///
/// A point is done only when its run finished and that run's identity is the one the
/// sweep would run now; a run of another identity is stale (docs/sweeps.md).

#include "staples/output_dir.hpp"

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <sys/types.h>
#include <vector>

namespace staples::cli {

/// A scene key as the sweep file names it, with its line (for messages).
struct KeyRef {
    std::string key;
    int line = 0;
    std::string where;  ///< the sweep key that holds it: "set", "alias.phi", "grid.phi"
};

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
    int scene_line = 0;        ///< line of `scene`
    std::vector<KeyRef> keys;  ///< every scene key it sets (set, alias, grid)
    bool rerun_stale = false;  ///< --rerun-stale: a stale point runs again from the start
};

/// What makes a point's run the one the sweep runs now (recorded in statepoint.json's
/// "identity", format `format`): the scene as run (base scene, the sweep's `set`, the
/// point's grid values), the bytes of the state file it reads, the seed, the overrides.
struct PointIdentity {
    static constexpr int format = 1;
    bool loaded = false;  ///< false: the point's scene does not load (`error`)
    std::string error;
    std::string as_run;      ///< the scene as run, as TOML text
    std::string scene_hash;  ///< FNV-1a-64 of as_run (statepoint.json's scene_hash)
    std::string state_hash;  ///< FNV-1a-64 of the state file's bytes; "" without one
    std::string run_hash;    ///< run_identity's hash, as the run's manifest.json records it
    std::uint64_t seed = 1;
    std::vector<std::string> overrides;  ///< the sweep's `set`, then the point's grid values
};

struct Point {
    std::size_t index = 0;               ///< place in the grid's fixed order
    std::string name;                    ///< directory name
    std::vector<std::string> labels;     ///< value per axis, as text
    std::vector<std::string> overrides;  ///< --set strings of its grid values
    std::filesystem::path dir;
    /// Its identity now (point_identity), worked out once.
    mutable std::shared_ptr<const PointIdentity> identity;
};

/// Where a point stands, from its directory.
struct PointState {
    enum Kind { missing, interrupted, failed, finished } kind = missing;
    int exit_code = 0;
    std::string error;  ///< the failed attempt's error line
    /// The directory holds a run of another identity than the point's now (whatever its
    /// kind): not done, not resumed; `why` says what changed.
    bool stale = false;
    std::string why;
};

/// How to start a point: `staples run` arguments (after the program name).
struct PointLaunch {
    std::vector<std::string> args;
    bool resume = false;
    /// The point directory's lock, held from before the first write until the run has
    /// ended and exit.json is written; the child run takes it over (lock_fd_env).
    std::shared_ptr<DirLock> lock;
};

Sweep read_sweep(const std::filesystem::path& path);
std::vector<Point> grid_points(const Sweep& sw);
/// The point's identity now (its scene loaded with every override; cached in p).
const PointIdentity& point_identity(const Sweep& sw, const Point& p);
/// Where the point stands, from its directory, stale included.
PointState point_state(const Sweep& sw, const Point& p);
/// "point K (NAME) is stale: WHY; rerun it with --rerun-stale".
std::string stale_message(const Point& p, const PointState& st);
/// Throws InputError naming the first stale point (and how many there are) unless
/// sw.rerun_stale; nothing runs then.
void refuse_stale(const Sweep& sw, const std::vector<Point>& points);
/// Locks the point's directory, writes statepoint.json and chooses a fresh run or a
/// resume; nullopt when the point's scene does not load (recorded as its failure in
/// exit.json and log.txt). Throws DirLocked when another process writes there, and
/// InputError when the point is stale and sw.rerun_stale is false.
std::optional<PointLaunch> prepare_point(const Sweep& sw, const Point& p);
/// Starts the point's run as a child process (stdout and stderr to its log.txt).
pid_t spawn_point(const Point& p, const PointLaunch& l);
/// Records the end of a point's run (exit.json) from its wait status; returns the exit
/// code recorded: 0 finished, 130 interrupted (resumable), else failed.
int finish_point(const Point& p, int wait_status);
/// Runs one point to its end in the foreground, forwarding SIGINT and SIGTERM to it;
/// returns finish_point's code (0 too when the point had already finished).
int run_point(const Sweep& sw, const Point& p, bool quiet);
/// OUT/sweep.csv from the points' directories (a stale point's row: status "stale", no values).
void write_combined(const Sweep& sw, const std::vector<Point>& points);

/// `--mpi`: the points handed out to the ranks of an MPI job; rank 0 writes sweep.csv.
/// Returns the process's exit code.
int sweep_mpi(const Sweep& sw, const std::vector<Point>& points, bool quiet);

}  // namespace staples::cli
