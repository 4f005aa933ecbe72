#pragma once
/// \file sweep.hpp
/// `staples sweep SWEEP.toml`: a grid of runs over a base scene, as many at once as
/// there are cores, each `staples run` in its own output directory, resumable (a run
/// whose summary.json says "ok" and whose identity is the point's now is skipped), with
/// one combined CSV of their summaries. docs/sweeps.md is the user's page: every key, the
/// identity and stale rule (--rerun-stale), the directory lock.
///
/// Sweep file:
///   title = "..."                      # optional
///   scene = "base.toml"                # base scene, relative to the sweep file
///   out   = "out/my-sweep"             # root of the run directories (relative to the file)
///   jobs  = 2                          # runs at once (default: cores; --jobs overrides)
///   threads = 1                        # engine threads per run, pinned (default: the
///                                      # CPUs shared among the runs at once, adapting)
///   set   = ["observables.every=50"]   # overrides applied to every run (optional)
///   [alias]                            # optional short names for one or more scene keys
///   phi  = ["stage.0.until_phi"]
///   rate = "stage.1.rate"
///   [grid]                             # the cartesian product of these values
///   phi = [0.50, 0.55]
///   "system.seed" = [1, 2]
/// Grid keys are aliases or scene key paths as `--set` takes them; they vary in
/// alphabetical order (the last one fastest). Each run goes to
/// out/NNNN_key-value_..., its log to log.txt there; out/sweep.csv has one row per run.
///
/// Ways to run the grid (sweep_grid.hpp holds what they share):
///   staples sweep FILE                 all unfinished points, `jobs` at a time, here
///   staples sweep FILE --point K       point K only (idempotent: finished does nothing,
///                                      interrupted resumes from its checkpoint)
///   staples sweep FILE --slurm [--submit] [--sbatch OPT]...
///                                      OUT/sweep.sbatch, a job array of --point tasks
///   staples sweep FILE --collect       OUT/sweep.csv, and what is missing or failed
///   mpirun -np R staples sweep FILE --mpi
///                                      the points handed out to R ranks as they free up
/// A point that fails (a bad value, a blow-up) is recorded in its exit.json and the
/// others go on; every later call runs again only what is unfinished or failed. A point
/// whose directory holds a run of another identity (the base scene, `set`, a state file
/// edited since) is stale: refused before anything runs, or with --rerun-stale run again
/// from the start. A missing base scene, or a key that is no scene key, is an error
/// before anything runs.

#include <CLI/CLI.hpp>

#include <cstddef>
#include <string>

namespace staples::cli {

/// Parses sweep text (`file` names it in messages), checks that every key it sets is a
/// scene key, and expands its grid, without reading the base scene or running anything;
/// returns the number of runs. Throws InputError.
std::size_t expand_sweep(const std::string& text, const std::string& file);

/// Registers `sweep` on the app.
void add_sweep_subcommand(CLI::App& app);

}  // namespace staples::cli
