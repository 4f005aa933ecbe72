#pragma once
/// \file commands.hpp
/// The `staples` subcommands other than those the renderer and viewer add.

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace staples::cli {

/// Registers `run`, `eval` and `info` on the app.
void add_engine_commands(CLI::App& app, const std::string& command_line);

}  // namespace staples::cli
