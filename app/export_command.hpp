#pragma once
/// \file export_command.hpp
/// `staples export TRAJ.xyz --to ovito|gsd OUT`: a trajectory for OVITO (rods as
/// spherocylinders) or as GSD (trajectory_export.hpp).

#include <CLI/CLI.hpp>

namespace staples::cli {

/// Registers `export` on the app.
void add_export_subcommand(CLI::App& app);

}  // namespace staples::cli
