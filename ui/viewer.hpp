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
    std::optional<std::filesystem::path> scene;   ///< nothing: the built-in demo
    std::vector<std::string> overrides;           ///< --set key=value, applied to the scene
    std::optional<std::filesystem::path> script;  ///< timed commands (view_script.hpp)
    long frames = 0;                              ///< with --screenshot/--exit: after this many frames
    std::optional<std::filesystem::path> screenshot;
    bool exit = false;  ///< quit after --frames (or the script's last command)
    std::optional<std::filesystem::path>
        log;        ///< CSV: frame, t, strain, phi, rates, steps, holding, wall seconds, UI frames/s, physics steps/s
    int width = 0;  ///< 0 (with height 0): the screen's work area
    int height = 0;
    float ui_scale = 1.0f;  ///< fonts, widgets and plots together (0.5 .. 4)
    double max_fps = 60.0;  ///< the UI draws at most this many frames a second (0: no cap)
    int threads = 0;        ///< the physics' threads (0: viewer_physics_threads())
};

/// The physics' threads when neither --threads nor STAPLES_THREADS / OMP_NUM_THREADS
/// says: one core fewer than the machine has (at least one), since the UI thread and
/// the software rasteriser need a core of their own. On 2 cores that is one thread: a
/// team of two fighting llvmpipe's threads for the cores waits at every barrier for a
/// member the scheduler has taken off its core (README, "Interactive viewer").
int viewer_physics_threads(int cores);

/// Opens the window and runs until it is closed (or the script / --exit ends it).
/// Returns the exit status: 0, 1 for bad input, 2 when no window can be opened.
int run_viewer(const ViewerOptions& options);

}  // namespace staples::ui
