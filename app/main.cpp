// staples: simulate, measure and render soft U-shaped particles in two dimensions.
#include "build_info.hpp"
#include "commands.hpp"
#include "staples/error.hpp"
#include "export_command.hpp"
#include "staples/run.hpp"
#include "sweep.hpp"

#ifdef STAPLES_HAVE_RENDER
#include "render_command.hpp"
#endif
#ifdef STAPLES_HAVE_VIEWER
#include "view_command.hpp"
#endif

#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

namespace {

// `staples --version`: the version and what this build was built with.
void print_version() {
    std::printf("staples %s\n", staples::version());
    std::printf("  build:    %s, %s\n", STAPLES_BUILD_TYPE, STAPLES_BUILD_COMPILER);
    std::printf("  SIMD:     %s\n", STAPLES_BUILD_SIMD);
#ifdef STAPLES_HAVE_RENDER
    std::printf("  renderer: yes (OpenGL 3.3 core through OSMesa and EGL, headless)\n");
    std::printf("  FFmpeg:   yes (H.264 .mp4, MPEG-1 .mpg)\n");
#else
    std::printf("  renderer: no (GL backends: none)\n");
    std::printf("  FFmpeg:   no\n");
#endif
#ifdef STAPLES_HAVE_VIEWER
    std::printf("  viewer:   yes (GLFW + Dear ImGui)\n");
#else
    std::printf("  viewer:   no (GLFW + Dear ImGui not found)\n");
#endif
#ifdef STAPLES_HAVE_MPI
    std::printf("  MPI:      yes (staples sweep --mpi)\n");
#else
    std::printf("  MPI:      no (staples sweep --mpi needs libopenmpi-dev at configure time)\n");
#endif
#ifdef STAPLES_HAVE_PYTHON
    std::printf("  Python:   yes (import staples from build/python)\n");
#else
    std::printf("  Python:   no (needs pybind11-dev and python3-dev)\n");
#endif
}

// The words after "...not expected: " in an ExtrasError.
std::vector<std::string> unexpected_words(const std::string& message) {
    std::vector<std::string> out;
    const auto colon = message.find(": ");
    if (colon == std::string::npos) return out;
    std::istringstream in(message.substr(colon + 2));
    std::string w;
    while (in >> w) out.push_back(w);
    return out;
}

// "; did you mean `--threads`?" for the first unexpected word of an ExtrasError: option
// names of the subcommand being parsed, or subcommand names at the top level.
std::string suggestion(const CLI::App& app, const std::string& message) {
    const std::vector<CLI::App*> parsed = app.get_subcommands();
    const CLI::App* where = parsed.empty() ? &app : parsed.back();
    for (const std::string& word : unexpected_words(message)) {
        std::vector<std::string> candidates;
        if (word.rfind("-", 0) == 0) {
            const std::string name = word.substr(0, word.find('='));
            for (const CLI::Option* o : where->get_options()) {
                for (const auto& l : o->get_lnames()) candidates.push_back("--" + l);
                for (const auto& s : o->get_snames()) candidates.push_back("-" + s);
            }
            if (const std::string hint = staples::did_you_mean(name, candidates); !hint.empty()) return hint;
        } else if (parsed.empty()) {
            for (const CLI::App* sub : app.get_subcommands({})) candidates.push_back(sub->get_name());
            if (const std::string hint = staples::did_you_mean(word, candidates); !hint.empty()) return hint;
        }
    }
    return "";
}

}  // namespace

int main(int argc, char** argv) {
    std::string command_line;
    for (int i = 0; i < argc; ++i) command_line += (i ? " " : "") + std::string(argv[i]);
    if (argc == 2 && (std::strcmp(argv[1], "--version") == 0 || std::strcmp(argv[1], "-V") == 0)) {
        print_version();
        return 0;
    }

    CLI::App app{"staples: overdamped jamming of U-shaped particles in 2D (Marschall, Franklin & Teitel 2015)"};
    app.require_subcommand(1);
    bool version_flag = false;  // handled before parsing (it needs no subcommand); listed in --help
    app.add_flag("-V,--version", version_flag,
                 "Print the version and the build's options (SIMD, renderer, FFmpeg, viewer, MPI, Python)");
    app.footer(
        "Errors print one line `staples: error: ...` and exit 1; a run that goes numerically bad exits 3;\n"
        "Ctrl-C exits 130 (continue with `staples run --resume DIR`); `staples view` without a display exits 2.");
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
        std::fprintf(stderr,
                     "staples: error: the viewer was not built (needs GLFW and Dear ImGui); use `staples run`\n");
        throw CLI::RuntimeError(1);
    });
#endif
    try {
        app.parse(argc, argv);
    } catch (const CLI::RuntimeError& e) {
        return e.get_exit_code();
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) return app.exit(e);  // --help
        // Every parser error as one line, exit 1 (CLI11's own codes are not the documented ones).
        std::string message = e.what();
        const std::vector<CLI::App*> parsed = app.get_subcommands();
        const std::string help = parsed.empty() ? "staples --help" : "staples " + parsed.back()->get_name() + " --help";
        if (dynamic_cast<const CLI::RequiredError*>(&e) && parsed.empty()) {
            std::vector<std::string> names;
            std::string list;
            for (const CLI::App* sub : app.get_subcommands({})) {
                names.push_back(sub->get_name());
                list += (list.empty() ? "" : ", ") + sub->get_name();
            }
            // The first word that is no option is the mistyped command.
            std::string word;
            for (int i = 1; i < argc && word.empty(); ++i)
                if (argv[i][0] != '-') word = argv[i];
            message = word.empty() ? "a command is required (" + list + ")"
                                   : "unknown command `" + word + "`" + staples::did_you_mean(word, names) +
                                         " (commands: " + list + ")";
        } else if (dynamic_cast<const CLI::ExtrasError*>(&e)) {
            message += suggestion(app, message);
        }
        if (!message.empty()) message[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(message[0])));
        std::fprintf(stderr, "staples: error: %s (see %s)\n", message.c_str(), help.c_str());
        return 1;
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
