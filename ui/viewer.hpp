#pragma once
/// \file viewer.hpp
/// The viewer's window: GLFW + Dear ImGui controls and plots around the scene, which
/// the headless renderer draws (render::SceneRenderer) from the physics thread's snapshots.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace staples::ui {

/// What `staples view` was asked to do.
struct ViewerOptions {
    std::optional<std::filesystem::path> scene;  ///< nothing: the built-in demo
    std::vector<std::string> overrides;          ///< --set key=value, applied to the scene
    std::optional<std::filesystem::path> script; ///< timed commands (view_script.hpp)
    long frames = 0;                             ///< with --screenshot/--exit: after this many frames
    std::optional<std::filesystem::path> screenshot;
    bool exit = false;                           ///< quit after --frames (or the script's last command)
    std::optional<std::filesystem::path> log;    ///< CSV: frame, t, strain, phi, rates, steps, holding, wall seconds, UI frames/s, physics steps/s
    int width = 1280;
    int height = 800;
    float ui_scale = 1.0f;                       ///< fonts, widgets and plots together (0.5 .. 4)
};

/// Opens the window and runs until it is closed (or the script / --exit ends it).
/// Returns the exit status: 0, 1 for bad input, 2 when no window can be opened.
int run_viewer(const ViewerOptions& options);

}  // namespace staples::ui
