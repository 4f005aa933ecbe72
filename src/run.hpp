#pragma once
/// \file run.hpp
/// Runs a scene: the initial state, each stage in turn, and the writers (measurement
/// rows, trajectory frames, frame sinks) at their own cadences; final.xyz and
/// summary.json at the end of every run, also a failed or interrupted one.

#include "frame_sink.hpp"
#include "scene.hpp"
#include "state.hpp"

#include <atomic>
#include <memory>
#include <string>
#include <vector>

namespace staples {

/// How a run is carried out (not part of the physics).
struct RunOptions {
    bool progress = false;                          ///< progress line on stderr
    std::string command_line;                       ///< recorded in summary.json
    std::vector<std::unique_ptr<FrameSink>> sinks;  ///< renderers, if any
    const std::atomic<bool>* stop = nullptr;        ///< set by a signal: stop cleanly
    /// Continue from scene.out_dir/checkpoint (the scene must be out_dir/scene.toml as
    /// written by the interrupted run; checkpoint.hpp).
    bool resume = false;
};

/// What a run did.
struct RunSummary {
    std::string status = "ok";   ///< "ok", "interrupted" or "failed: ..."
    long steps = 0;
    long force_evaluations = 0;
    long neighbour_rebuilds = 0;
    long observable_passes = 0;
    double wall_seconds = 0.0;
    State final_state;
};

/// The initial state of a scene: its state file, or random sequential addition.
State initial_state(const Scene& scene);

/// Runs the scene. Throws InputError for bad input found before the simulation starts;
/// a numerical failure is reported in the summary's status (and final.xyz holds the
/// last good state).
RunSummary run_scene(const Scene& scene, RunOptions& options);

/// Version string (git describe at build time).
const char* version();

}  // namespace staples
