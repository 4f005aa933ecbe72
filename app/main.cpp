// staples: simulate, measure and render soft U-shaped particles in two dimensions.
#include "commands.hpp"
#include "error.hpp"
#include "export_command.hpp"
#include "sweep.hpp"

#ifdef STAPLES_HAVE_RENDER
#include "render_command.hpp"
#endif
#ifdef STAPLES_HAVE_VIEWER
#include "view_command.hpp"
#endif

#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>

int main(int argc, char** argv) {
    std::string command_line;
    for (int i = 0; i < argc; ++i) command_line += (i ? " " : "") + std::string(argv[i]);

    CLI::App app{"staples: overdamped jamming of U-shaped particles in 2D (Marschall, Franklin & Teitel 2015)"};
    app.require_subcommand(1);
    staples::cli::add_engine_commands(app, command_line);
    staples::cli::add_sweep_subcommand(app);
    staples::cli::add_export_subcommand(app);
#ifdef STAPLES_HAVE_RENDER
    staples::render::add_render_subcommand(app);
#endif
#ifdef STAPLES_HAVE_VIEWER
    staples::ui::add_view_subcommand(app);
#else
    CLI::App* view = app.add_subcommand("view", "Interactive viewer (not built)");
    view->allow_extras();
    view->callback([]() {
        std::fprintf(stderr, "staples: error: the viewer was not built (needs GLFW and Dear ImGui); use `staples run`\n");
        throw CLI::RuntimeError(1);
    });
#endif
    try {
        app.parse(argc, argv);
    } catch (const CLI::RuntimeError& e) {
        return e.get_exit_code();
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    } catch (const staples::InputError& e) {
        std::fprintf(stderr, "staples: error: %s\n", e.what());
        return 1;
    } catch (const staples::SimulationError& e) {
        std::fprintf(stderr, "staples: error: %s\n", e.what());
        return 3;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "staples: error: %s\n", e.what());
        return 1;
    }
    return 0;
}
