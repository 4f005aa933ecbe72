#pragma once
/// \file energy_run.hpp
/// `staples run` for the scenes whose stage is an energy minimisation rather than a
/// time integration: `protocol = "minimize"` (FIRE to an energy minimum) and
/// `protocol = "quasistatic"` (compression by steps with a minimisation after each and a
/// bisection on φ for the jamming point; quasistatic.hpp). Such a scene has that one
/// stage. It writes scene.toml, measurements.csv (one row per minimised state),
/// final.xyz, summary.json and manifest.json (docs/outputs.md); a quasistatic run also
/// writes unjammed.xyz, the densest unjammed state. It keeps no checkpoint: an
/// interrupted run continued with `--resume` starts again from the beginning and, being
/// deterministic, writes the same files.

#include "run.hpp"
#include "scene.hpp"

namespace staples {

/// True when the scene's stage is `minimize` or `quasistatic`.
bool is_energy_scene(const Scene& scene);

/// Runs such a scene (run_scene hands them here). Throws InputError for bad input found
/// before anything is written.
RunSummary run_energy_scene(const Scene& scene, RunOptions& options);

}  // namespace staples
