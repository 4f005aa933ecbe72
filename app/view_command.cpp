#include "view_command.hpp"

#include "view_script.hpp"
#include "viewer.hpp"

#include <cstdio>
#include <memory>

namespace staples::ui {

void add_view_subcommand(CLI::App& app) {
    auto options = std::make_shared<ViewerOptions>();
    auto scene = std::make_shared<std::string>();
    auto script = std::make_shared<std::string>();
    auto screenshot = std::make_shared<std::string>();
    auto log = std::make_shared<std::string>();
    auto size = std::make_shared<std::string>();
    CLI::App* view =
        app.add_subcommand("view", "Interactive viewer: watch, steer and plot a simulation (GLFW + Dear ImGui)");
    view->add_option("scene", *scene, "Scene file (TOML) to start from; default: the built-in demo");
    view->add_option("--set", options->overrides, "Override a scene key, e.g. --set system.N=128")->take_all();
    view->add_option("--script", *script,
                     "Timed commands: lines 'at FRAME set KEY VALUE', 'at FRAME screenshot F', ...");
    view->add_option("--frames", options->frames, "Frames before --screenshot is taken and --exit quits")
        ->check(CLI::NonNegativeNumber);
    view->add_option("--screenshot", *screenshot,
                     "Write the window as PNG after --frames frames (without --frames: the first frame that shows the "
                     "scene; with --exit the viewer then quits)");
    view->add_flag("--exit", options->exit, "Quit after --frames frames (or the script's last command)");
    view->add_option("--log", *log,
                     "CSV of every frame: frame,t,strain,phi,shear_rate,compression_rate,steps,holding,wall,"
                     "ui_fps,steps_per_second,ui_scale");
    view->add_option("--size", *size, "Window size WxH (default: the screen's work area)");
    view->add_option("--ui-scale", options->ui_scale,
                     "Scale of fonts, widgets and plots (1 = normal, 2 for a lecture hall; Ctrl +/- in the window)")
        ->check(CLI::Range(0.5f, 4.0f))
        ->capture_default_str();
    view->add_option("--max-fps", options->max_fps,
                     "The UI draws at most this many frames a second (0: as many as it can), leaving the rest "
                     "of the cores to the physics")
        ->check(CLI::Range(0.0, 1000.0))
        ->capture_default_str();
    view->add_option("--threads", options->threads,
                     "The physics' threads, 1 .. 1024 (default: STAPLES_THREADS, else one core fewer than the "
                     "machine has, so the UI keeps a core)")
        ->check(CLI::Range(1, 1024));
    {
        std::string keys;
        for (const auto& k : setting_keys()) keys += (keys.empty() ? "" : ", ") + k;
        view->footer(
            "Script (--script FILE): one command a line, `#` starts a comment, FRAME counts UI frames from 0:\n"
            "  at FRAME set KEY VALUE     the edit a widget makes; KEY is one of:\n"
            "                             " +
            keys +
            "\n"
            "  at FRAME pause | resume | step | reset | clear\n"
            "  at FRAME preset NAME       a teaching preset or a scene file of assets/scenes/\n"
            "  at FRAME screenshot FILE   the whole window as PNG\n"
            "  at FRAME layout FILE       the layout drawn as JSON (canvas, panels, widgets' rectangles)\n"
            "  at FRAME record FILE       start recording the scene (.mp4 or .mpg; another name is an error)\n"
            "  at FRAME stop              stop recording\n"
            "  at FRAME quit\n"
            "The scene keeps at least 55% of the window's width: panels that do not fit at the UI scale\n"
            "collapse to buttons (C: controls, P: plots) that open them over the scene. Recording writes\n"
            "the scene alone, at most one frame per drawn frame; SIGINT/SIGTERM finish it (exit 130).\n"
            "Layout, recording and keys: docs/viewer.md.\n"
            "Without a display it exits with code 2 (try `xvfb-run -a staples view ...`).");
    }
    view->callback([=]() {
        ViewerOptions o = *options;
        if (!scene->empty()) o.scene = *scene;
        if (!script->empty()) o.script = *script;
        if (!screenshot->empty()) o.screenshot = *screenshot;
        if (!log->empty()) o.log = *log;
        char rest = 0;
        if (!size->empty() && (std::sscanf(size->c_str(), "%dx%d%c", &o.width, &o.height, &rest) != 2 ||
                               o.width < 320 || o.height < 240 || o.width > 8192 || o.height > 8192)) {
            std::fprintf(stderr, "staples: error: view: --size must be WxH with W >= 320, H >= 240, not '%s'\n",
                         size->c_str());
            throw CLI::RuntimeError(1);
        }
        const int status = run_viewer(o);
        if (status != 0) throw CLI::RuntimeError(status);
    });
}

}  // namespace staples::ui
