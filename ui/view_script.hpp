#pragma once
/// \file view_script.hpp
/// Scripts of timed viewer commands, for tests and demonstrations. One command a line,
/// `#` starts a comment; FRAME counts UI frames from 0:
///
///     at FRAME set KEY VALUE     the same edit a widget makes (keys: setting_keys())
///     at FRAME pause | resume | step | reset | clear
///     at FRAME preset NAME       a teaching preset or a scene file of assets/scenes/
///     at FRAME screenshot FILE   the whole window as PNG
///     at FRAME layout FILE       the layout drawn (JSON: canvas, panels, widgets' rectangles)
///     at FRAME record FILE       start recording the scene (.mp4 or .mpg)
///     at FRAME stop              stop recording
///     at FRAME quit

#include <filesystem>
#include <string>
#include <vector>

namespace staples::ui {

/// One scripted command.
struct ScriptCommand {
    long frame = 0;
    std::string verb;  ///< set, pause, resume, step, reset, clear, preset, screenshot, layout, record, stop, quit
    std::vector<std::string> args;  ///< KEY VALUE for set; NAME or FILE for the others
    std::string where;              ///< "file:line" for messages
};

/// Keys `set` accepts: protocol, target_phi, compression_rate, shear_rate, integrator,
/// dt, speed, N, A, drag, phi0, seed, color, contacts, images, overlay, ui_scale (0.5 .. 4),
/// canvas_only (on: the scene fills the window, panels hidden, as the Tab key does),
/// record_every (simulated time, or strain, between recorded frames), record_clock (time | strain),
/// controls, plots (on: a collapsed panel opened over the canvas, as the C and P keys do).
const std::vector<std::string>& setting_keys();

/// Reads a script, sorted by frame (stable); throws InputError naming file and line.
std::vector<ScriptCommand> read_script(const std::filesystem::path& file);
/// The same for script text; `file` names it in messages.
std::vector<ScriptCommand> parse_script(const std::string& text, const std::string& file);

}  // namespace staples::ui
