#pragma once
/// \file sweep_internal.hpp
/// What the parts of `staples sweep` (app/sweep*.cpp) share besides sweep_grid.hpp: the
/// command's arguments, the sweep file's parser and the runners the command picks from.

#include "sweep_grid.hpp"

#include <toml++/toml.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace staples::cli {

/// `staples sweep`'s command line.
struct SweepArgs {
    std::string file;
    int jobs = 0;
    int threads = 0;
    long max_runs = -1;
    long point = -1;
    bool dry_run = false;
    bool quiet = false;
    bool slurm = false;
    bool submit = false;
    bool collect = false;
    bool mpi = false;
    bool rerun_stale = false;
    std::vector<std::string> sbatch;
};

/// Parses sweep text (`path` names it in messages) and checks every scene key it sets;
/// reads no base scene. Throws InputError.
Sweep parse_sweep(const std::string& text, const std::filesystem::path& path);
/// A TOML value as TOML text (floats with 17 digits, kept floats).
std::string toml_text(const toml::node& n);
/// summary.json's "status" in dir; "" without one.
std::string run_status(const std::filesystem::path& dir);
/// The JSON file at path; null when it is missing or does not parse.
nlohmann::json read_json(const std::filesystem::path& path);

/// All unfinished points, `jobs` at a time, here (or what would run, with --dry-run).
int local_command(const Sweep& sw, const std::vector<Point>& points, const SweepArgs& args);
/// OUT/sweep.sbatch: a Slurm job array over the unfinished points (--submit: sbatch it).
int slurm_command(const Sweep& sw, const std::vector<Point>& points, const SweepArgs& args);
/// OUT/sweep.csv, and the points that are not finished with their error lines.
int collect_command(const Sweep& sw, const std::vector<Point>& points);

}  // namespace staples::cli
