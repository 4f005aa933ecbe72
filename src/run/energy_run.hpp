#pragma once
/// \file energy_run.hpp
/// The scenes whose stage is an energy minimisation rather than a time integration:
/// `protocol = "minimize"` (FIRE to an energy minimum) and `protocol = "quasistatic"`
/// (compression by steps with a minimisation after each and a bisection on φ for the
/// jamming point; quasistatic.hpp). Such a scene has that one stage. run_scene runs it as
/// every other scene (run.cpp: the output directory, the manifest, final.xyz,
/// summary.json, the writers on their triggers), with an EnergyStage in place of the
/// stepper's legs: each minimised state is an instant at a leg's end (a minimize scene's
/// state as given, the run's start). It writes scene.toml, measurements.csv (one row per
/// minimised state), final.xyz, summary.json and manifest.json (docs/outputs.md); a
/// quasistatic run also writes unjammed.xyz, the densest unjammed state. It keeps no
/// checkpoint: an interrupted run continued with `--resume` starts again from the
/// beginning and, being deterministic, writes the same files.

#include "forces.hpp"
#include "output_dir.hpp"
#include "quasistatic.hpp"
#include "scene.hpp"
#include "writer.hpp"

#include <nlohmann/json.hpp>

#include <atomic>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>

namespace staples {

/// True when the scene's stage is `minimize` or `quasistatic`.
bool is_energy_scene(const Scene& scene);

/// The stage of an energy scene and what it found.
class EnergyStage {
public:
    /// Validates the stage for `state` (InputError: no particles, a phi_tolerance above
    /// phi_step), before anything is written.
    EnergyStage(const Scene& scene, const State& state);

    /// measurements.csv: its header at the run's begin, a row for every instant that
    /// carries a minimised state (Instant::trial); at the end, unjammed.xyz.
    std::unique_ptr<Writer> make_rows(OutputSet& outputs) const;
    /// The progress lines on `out` when `on`: "started" at the run's begin, one per
    /// minimised state, the jamming point at the end.
    std::unique_ptr<Writer> make_progress(bool on, std::FILE* out = stderr) const;

    /// One minimised state (or, `start`, a minimize scene's state as given).
    using Emit = std::function<void(const QuasistaticTrial& trial, const State& state, bool start)>;
    /// Runs the stage; `state` ends as the run's final state (minimised; the jammed end
    /// of the bracket). Throws SimulationError for a numerical failure.
    void run(State& state, ForceField& forces, const std::atomic<bool>* stop, const Emit& emit);

    long iterations() const { return iterations_; }
    bool interrupted() const { return interrupted_; }
    /// summary.json's keys of the stage: protocol, minimizer, start and minimized (or jamming).
    void describe(nlohmann::json& summary) const;

private:
    friend class EnergyProgress;
    friend class EnergyRows;

    const Scene& scene_;
    int start_n_ = 0;  // the state the run starts from, for the first progress line
    double start_phi_ = 0.0;
    bool quasistatic_ = false;
    int dof_ = 3;
    QuasistaticSettings qs_;
    long iterations_ = 0;
    bool interrupted_ = false;
    std::optional<QuasistaticResult> search_;  // the quasistatic search, once it has returned
    nlohmann::json result_;
    std::optional<State> unjammed_;
};

}  // namespace staples
