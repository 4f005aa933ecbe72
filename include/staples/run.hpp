#pragma once
/// \file run.hpp
/// Runs a scene: the initial state, each stage in turn, and the writers (measurement
/// rows, trajectory frames, frame sinks) at their own cadences; final.xyz and
/// summary.json at the end of every run, also a failed or interrupted one.

#include "budget.hpp"
#include "frame_sink.hpp"
#include "output_dir.hpp"
#include "scene.hpp"
#include "state.hpp"

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace staples {

/// How progress is shown on stderr.
enum class ProgressMode {
    none,      ///< nothing
    terminal,  ///< a live line, redrawn in place (stderr is a terminal)
    lines,     ///< plain lines: one when the run starts, then one every `progress_every` seconds
};

/// How a run is carried out (not part of the physics).
struct RunOptions {
    bool progress = false;                            ///< live progress line on stderr (as ProgressMode::terminal)
    ProgressMode progress_mode = ProgressMode::none;  ///< overrides `progress` when not none
    double progress_every = 30.0;                     ///< seconds between lines (ProgressMode::lines)
    /// A directory holding another run's outputs (output_dir.hpp): true removes that run's
    /// files first (the library's default, and `staples run --overwrite`); false refuses it
    /// with an InputError, and an identical finished run gives status "complete".
    bool overwrite = true;
    /// What named the output directory, for messages ("--out" or "output.dir").
    std::string out_key = "output.dir";
    /// Opens the frame sinks once the scene, the state and the output directory have been
    /// validated and the directory exists (so that nothing is written for a bad run).
    std::function<void(RunOptions&)> open_sinks;
    /// Numbered files the sinks write ("frames/f_%05d.png"), listed in the manifest.
    std::vector<std::string> output_patterns;
    /// The checkpoint a resumed run starts from: "checkpoint", or "checkpoint.prev" (the
    /// one before it, kept by every checkpoint write) when the last one is damaged.
    std::string resume_from = "checkpoint";
    std::string command_line;                       ///< recorded in summary.json
    std::vector<std::unique_ptr<FrameSink>> sinks;  ///< renderers, if any
    const std::atomic<bool>* stop = nullptr;        ///< set by a signal: stop cleanly
    /// Run even when the estimate of its memory or outputs does not fit the machine
    /// (budget.hpp; `staples run --force`). A resumed run is not estimated again.
    bool force = false;
    /// The frames the sinks will write, for the estimate of the outputs (budget.hpp).
    std::vector<FrameBudget> frame_budgets;
    /// Continue from scene.out_dir/checkpoint (the scene must be out_dir/scene.toml as
    /// written by the interrupted run; checkpoint.hpp).
    bool resume = false;
    /// The output directory's lock (output_dir.hpp): taken by the caller before it reads
    /// the directory (`staples run --resume`), else by the run before its first write;
    /// released when run_scene returns (or throws).
    DirLock lock;
};

/// What a run did.
struct RunSummary {
    std::string status = "ok";    ///< "ok", "interrupted", "failed: ..." or "complete" (the
                                  ///< directory already held this run, finished: nothing done)
    long steps = 0;               ///< integrator steps taken
    long force_evaluations = 0;   ///< force evaluations
    long neighbour_rebuilds = 0;  ///< neighbour-list rebuilds
    long observable_passes = 0;   ///< observable sampling passes
    double wall_seconds = 0.0;    ///< wall-clock time of the run
    State final_state;            ///< the state at the end
};

/// The identity of a run (output_dir.hpp): the scene as run, its state file, the seed.
RunIdentity run_identity(const Scene& scene);

/// The line of `key` in the scene file (0 when it was given with --set or not at all).
int scene_line(const Scene& scene, const std::string& key);

/// The initial state of a scene: its state file, or random sequential addition (a
/// placement that gives up is an InputError naming system.phi0 and the phi reached).
State initial_state(const Scene& scene);

struct ContactReport;  ///< forces.hpp
/// Counters of a run at a measurement row: rebuilds and force evaluations so far, and the
/// step the integrator takes now (heun_adaptive: its controller's step, not a step
/// shortened to land on this row).
struct MeasurementCounters {
    long rebuilds = 0, evaluations = 0;  ///< neighbour-list rebuilds and force evaluations so far
    double dt = 0.0;                     ///< the integrator's step now
};
/// The value of one measurements.csv column (docs/outputs.md) for state s; `rep` (its
/// contact report) is needed only by the contact columns (energy, p, P.., z, contacts,
/// crossings, max_overlap).
double measurement_value(const std::string& column, const State& s, const ContactReport* rep,
                         const MeasurementCounters& counters);

/// Runs the scene. Throws InputError for bad input found before the simulation starts
/// (a run whose estimate does not fit the machine included, unless options.force),
/// Interrupted when options.stop is set during the placement before the first step;
/// a numerical failure is reported in the summary's status (and final.xyz holds the
/// last good state).
RunSummary run_scene(const Scene& scene, RunOptions& options);

/// Refuses a run whose memory or outputs (budget.hpp) do not fit the machine, with an
/// InputError naming the key that decides the size and the estimate; nothing when
/// options.force or options.resume. The first form estimates a scene placed by random
/// sequential addition (nothing for a state file), the second a run from `state`.
void check_scene_budget(const Scene& scene, const RunOptions& options);
/// Refuses a run from `state` as the first form refuses one placed by RSA.
void check_scene_budget(const Scene& scene, const RunOptions& options, const State& state);

/// Version string (git describe at build time).
const char* version();

}  // namespace staples
