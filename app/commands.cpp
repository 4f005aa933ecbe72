#include "commands.hpp"

#include "staples/team.hpp"

#include "staples/checkpoint_info.hpp"
#include "staples/error.hpp"
#include "staples/forces.hpp"
#include "staples/io.hpp"
#include "staples/run.hpp"
#include "staples/scene.hpp"
#include "staples/scene_keys.hpp"
#include "staples/state_checks.hpp"

#include <nlohmann/json.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <numbers>
#include <unistd.h>

#ifdef STAPLES_HAVE_RENDER
#include "frame_writer.hpp"
#endif

namespace staples::cli {
namespace {

std::atomic<bool> stop_requested{false};

extern "C" void on_signal(int) { stop_requested.store(true); }

struct RunArgs {
    std::string scene;
    std::vector<std::string> sets;
    std::string out;
    std::string gl;
    std::string resume;
    bool quiet = false;
    int threads = 0;
    bool overwrite = false;
    bool force = false;
    bool from_previous = false;
    std::string progress = "auto";
    double progress_every = 30.0;
};

int finish_run(const Scene& scene, RunOptions& options, bool quiet) {
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    RunSummary summary;
    try {
        summary = run_scene(scene, options);
    } catch (const Interrupted& e) {
        // Stopped before the first step (placement): nothing was written, nothing to resume.
        std::fprintf(stderr, "staples: %s; nothing was written\n", e.what());
        return 130;
    }
    const std::string dir = scene.out_dir.string();
    if (summary.status == "complete") {
        if (!quiet)
            std::fprintf(stderr,
                         "staples: %s already holds this run, finished (same scene and seed); nothing to do "
                         "(--overwrite runs it again)\n",
                         dir.c_str());
        return 0;
    }
    if (summary.status == "interrupted") {
        // Said even with --quiet: it is what to do next.
        std::fprintf(stderr,
                     "staples: interrupted; continue with: staples run --resume %s (stopped after %ld steps, %.2f s)\n",
                     dir.c_str(), summary.steps, summary.wall_seconds);
        return 130;
    }
    if (!quiet) {
        std::fprintf(stderr, "staples: %s after %ld steps (%.2f s); outputs in %s\n", summary.status.c_str(),
                     summary.steps, summary.wall_seconds, dir.c_str());
    }
    if (summary.status == "ok") return 0;
    std::fprintf(stderr, "staples: error: %s; the last good state is in %s\n", summary.status.c_str() + 8,
                 (scene.out_dir / "final.xyz").string().c_str());
    return 3;
}

// `staples run --resume DIR`: the scene as run (DIR/scene.toml) from DIR/checkpoint.
// What every run shares: provenance, progress line, signal flag, and the renderer the
// scene's [render] table asks for (created here, before any simulation).
// A resumed run's renderer numbers its PNGs on from the checkpoint, but a video cannot
// be appended to: it goes to the first free DIR/<name>.partK<ext> (K = 2, 3, ...), so the
// video written before the interruption is kept.
RunOptions make_run_options(const Scene& scene, const std::string& command_line, const RunArgs& args,
                            [[maybe_unused]] bool resuming) {
    RunOptions options;
    options.command_line = command_line;
    const bool tty = isatty(STDERR_FILENO);
    const bool shown = args.progress == "always" || (args.progress == "auto" && !args.quiet);
    options.progress_mode = !shown ? ProgressMode::none : tty ? ProgressMode::terminal : ProgressMode::lines;
    options.progress_every = args.progress_every;
    options.stop = &stop_requested;
    options.overwrite = args.overwrite;
    options.force = args.force;
    options.out_key = args.out.empty() ? "output.dir" : "--out";
    if (scene.render) {
#ifdef STAPLES_HAVE_RENDER
        // Parsed (every value checked) now; the sink is opened by the run once the scene,
        // the state and the output directory have been validated.
        render::FrameSettings settings = render::parse_frame_settings(*scene.render, scene.file, scene.overridden);
        if (settings.png_pattern) options.output_patterns.push_back(*settings.png_pattern);
        options.frame_budgets = render::frame_budgets(settings);  // for the estimate of the outputs
        const bool quiet = args.quiet;
        options.open_sinks = [settings, resuming, quiet, out_dir = scene.out_dir](RunOptions& o) mutable {
            if (resuming && settings.video && std::filesystem::exists(out_dir / *settings.video)) {
                const std::filesystem::path old = *settings.video;
                for (int part = 2;; ++part) {
                    std::filesystem::path next = old;
                    next.replace_extension(".part" + std::to_string(part) + old.extension().string());
                    if (!std::filesystem::exists(out_dir / next)) {
                        settings.video = next;
                        break;
                    }
                }
                if (!quiet)
                    std::fprintf(stderr, "staples: resuming: %s is kept; the video goes on in %s\n",
                                 (out_dir / old).string().c_str(), (out_dir / *settings.video).string().c_str());
            }
            o.sinks.push_back(render::make_frame_sink(settings, out_dir));
        };
#else
        throw InputError(located(scene.file, 0, "render", "this staples was built without the renderer"));
#endif
    }
    return options;
}

int resume_command(const RunArgs& args, const std::string& command_line) {
    if (!args.scene.empty() || !args.sets.empty() || !args.out.empty() || !args.gl.empty() || args.overwrite)
        throw InputError(located("--resume", 0, "",
                                 "takes no scene, --set, --out, --gl or --overwrite: it runs DIR/scene.toml into DIR"));
    if (args.threads > 0) set_threads(args.threads);
    const std::filesystem::path dir = args.resume;
    const std::filesystem::path file = dir / "scene.toml";
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec))
        throw InputError(located(
            "--resume", 0, "",
            dir.string() + ": " + (std::filesystem::exists(dir, ec) ? "not a directory" : "no such directory")));
    if (!std::filesystem::exists(file, ec))
        throw InputError(located("--resume", 0, "", dir.string() + ": holds no run to resume (no scene.toml)"));
    // One writer per directory: locked before its checkpoint is read, held to the end.
    DirLock lock = DirLock::acquire(dir, "--resume");
    const std::string text = read_file(file);
    // The first line names the scene file the run was started from (messages, summary).
    std::string origin = file.string();
    const std::string first = text.substr(0, text.find('\n'));
    if (const auto at = first.rfind(" (from "); at != std::string::npos && first.size() > at + 8 && first.back() == ')')
        origin = first.substr(at + 7, first.size() - at - 8);
    Scene scene = parse_scene(text, origin, dir);
    scene.out_dir = dir;
    // A finished run has nothing to resume: say so before any output is opened (and
    // refuse an edited scene.toml as a resume inside the run would).
    const std::string from = args.from_previous ? "checkpoint.prev" : "checkpoint";
    const std::filesystem::path checkpoint = dir / from;
    if (args.from_previous && !std::filesystem::exists(checkpoint))
        throw InputError(located(checkpoint.string(), 0, "", "no previous checkpoint to resume from"));
    if (std::filesystem::exists(checkpoint)) {
        // A damaged checkpoint is refused; the one before it is kept as checkpoint.prev.
        const std::string ck_text = read_file(checkpoint);
        if (const std::string damage = checkpoint_damage(ck_text); !damage.empty()) {
            std::string hint;
            const std::filesystem::path prev = dir / "checkpoint.prev";
            if (!args.from_previous && std::filesystem::exists(prev) && checkpoint_damage(read_file(prev)).empty())
                hint = "; the previous checkpoint " + prev.string() +
                       " is whole: continue from it with: staples run --resume " + dir.string() + " --from-previous";
            throw InputError(located(checkpoint.string(), 0, "", damage + hint));
        }
        const CheckpointInfo ck = read_checkpoint_info(ck_text, checkpoint.string());
        if (hex64(fnv1a64(text)) != ck.scene_hash)
            throw InputError(located(checkpoint.string(), 0, "scene_hash",
                                     "scene.toml has changed since the checkpoint was written"));
        if (ck.complete) {
            if (!args.quiet)
                std::fprintf(stderr, "staples: %s: the run is complete; nothing to resume\n", dir.string().c_str());
            return 0;
        }
    }
    RunOptions options = make_run_options(scene, command_line, args, true);
    options.resume = true;
    options.lock = std::move(lock);
    options.resume_from = from;
    return finish_run(scene, options, args.quiet);
}

int run_command(const RunArgs& args, const std::string& command_line) {
    if (args.threads > 0) set_threads(args.threads);
    std::vector<std::string> sets = args.sets;
    if (!args.resume.empty()) return resume_command(args, command_line);
    Scene scene = args.scene.empty() ? demo_scene(sets) : load_scene(args.scene, sets);
    if (!args.gl.empty()) {
        if (!scene.render)
            throw InputError(located("--gl", 0, "", "the scene has no [render] table, so nothing is rendered"));
        sets.push_back("render.gl=\"" + args.gl + "\"");
        scene = args.scene.empty() ? demo_scene(sets) : load_scene(args.scene, sets);
    }
    if (!args.out.empty()) scene.out_dir = args.out;
    if (args.from_previous) throw InputError(located("--from-previous", 0, "", "goes with --resume DIR"));

    RunOptions options = make_run_options(scene, command_line, args, false);
    return finish_run(scene, options, args.quiet);
}

struct EvalArgs {
    std::string path;
    std::string drag;
    bool all_frames = false;  ///< every frame of a trajectory, one JSON object a line
    bool scalars = false;     ///< without the per-staple force and torque arrays
};

// One configuration's JSON object (docs/outputs.md, "staples eval").
nlohmann::json eval_state(const State& s, const std::string& path, bool scalars) {
    if (s.L < s.shape.min_box)
        throw InputError(
            located(path, 2, "Lattice", "box side below the smallest allowed " + std::to_string(s.shape.min_box)));
    ForceField field(s.shape, 0.5);
    const ContactReport rep = field.report(s.position, s.theta, s.box());
    nlohmann::json j;
    j["N"] = s.size();
    j["L"] = s.L;
    j["strain"] = s.strain;
    j["phi"] = s.packing_fraction();
    j["drag"] = to_string(s.shape.drag);
    j["shape"] = to_string(s.shape.kind);
    j["energy"] = rep.energy;  // total (measurements.csv has it per staple; docs/outputs.md)
    j["energy_per_staple"] = rep.energy / s.size();
    j["pressure"] = rep.pressure();
    j["stress"] = {{rep.stress(0, 0), rep.stress(0, 1)}, {rep.stress(1, 0), rep.stress(1, 1)}};
    j["contacts"] = rep.contacts.size();
    j["crossings"] = rep.crossings;
    j["z"] = rep.mean_contact_number();
    j["max_overlap"] = rep.max_overlap;
    // The shear cross-checks (state_checks.hpp; docs/outputs.md).
    const NamedChecks checks = named_checks(s, state_checks(s, rep));
    for (const auto& [key, value] : checks.top) j[key] = value;
    nlohmann::json fabric = nlohmann::json::object();
    for (const auto& [key, value] : checks.fabric) fabric[key] = value;
    j["fabric"] = fabric;
    if (scalars) return j;
    nlohmann::json force = nlohmann::json::array(), torque = nlohmann::json::array();
    for (int i = 0; i < s.size(); ++i) {
        force.push_back({rep.forces.force[i].x(), rep.forces.force[i].y()});
        torque.push_back(rep.forces.torque[i]);
    }
    j["force"] = force;
    j["torque"] = torque;
    return j;
}

int eval_command(const EvalArgs& args) {
    std::optional<DragModel> drag;
    if (!args.drag.empty()) {
        DragModel d;
        if (!parse_drag_model(args.drag, d))
            throw InputError(located("--drag", 0, "", "unknown drag model '" + args.drag + "' (thin_rod or area)"));
        drag = d;
    }
    if (!args.all_frames) {
        std::cout << eval_state(read_state(args.path, drag), args.path, args.scalars).dump() << "\n";
        return 0;
    }
    for (const State& s : read_trajectory(args.path, drag))
        std::cout << eval_state(s, args.path, args.scalars).dump() << "\n";
    return 0;
}

struct InfoArgs {
    double A = 4.0;
    std::string drag = "thin_rod";
    std::string shape = "staple";
    std::vector<double> diameters{1.0, 1.4}, fractions{0.5, 0.5}, rods;
    bool explain = false;
    bool sizes_given = false;  ///< --diameters on the command line (a rod then gets sizes)
};

// `staples info --shape rod|disk|composite`: the general body's constants.
int shape_info(const InfoArgs& a, DragModel drag, ShapeKind kind) {
    ShapeSpec spec;
    spec.kind = kind;
    spec.A = a.A;
    spec.drag = drag;
    // A rod is monodisperse unless --diameters is given (the disks' default 1, 1.4 is not
    // a rod's); with it, fractions default to equal shares.
    if (kind != ShapeKind::rod || a.sizes_given) {
        spec.diameters = a.diameters;
        spec.fractions = a.fractions;
        if (kind == ShapeKind::rod && spec.fractions.size() != spec.diameters.size() && a.fractions.size() == 2 &&
            a.fractions[0] == 0.5 && a.fractions[1] == 0.5)
            spec.fractions.assign(spec.diameters.size(), 1.0 / static_cast<double>(spec.diameters.size()));
    } else {
        spec.diameters.clear();
        spec.fractions.clear();
    }
    if (kind == ShapeKind::composite) {
        if (a.rods.empty() || a.rods.size() % 4 != 0)
            throw InputError(located("--rods", 0, "", "expected x0,y0,x1,y1 for each rod (4 numbers a rod)"));
        for (std::size_t k = 0; k < a.rods.size(); k += 4)
            spec.rods.push_back({a.rods[k], a.rods[k + 1], a.rods[k + 2], a.rods[k + 3]});
    }
    StapleShape s;
    try {
        s = make_shape(spec);
    } catch (const InputError& e) {
        const char* option = kind == ShapeKind::disk || (kind == ShapeKind::rod && a.sizes_given) ? "--diameters"
                             : kind == ShapeKind::composite                                       ? "--rods"
                                                                                                  : "--A";
        throw InputError(located(option, 0, "", e.what()));
    }
    nlohmann::json j;
    j["shape"] = to_string(s.kind);
    j["drag"] = to_string(s.drag);
    j["D"] = s.D;
    if (kind == ShapeKind::rod) j["A"] = s.A;
    if (kind == ShapeKind::rod && s.sized()) {
        // Polydisperse rods: aspect ratio A/D for every size; per species its axis length
        // and area (the D = 1 rod scaled by d); area above is the species' mean.
        j["aspect_ratio"] = s.A / s.D;
        j["diameters"] = s.species_D;
        j["fractions"] = s.species_fraction;
        nlohmann::json lengths = nlohmann::json::array(), areas = nlohmann::json::array();
        for (double d : s.species_D) {
            lengths.push_back(s.A * d);
            areas.push_back(s.rod_area * d * d);
        }
        j["axis_per_species"] = lengths;
        j["area_per_species"] = areas;
    }
    j["area"] = s.area;
    j["I"] = s.moment;
    j["C"] = s.anisotropy;
    j["isolated_rotation_ratio"] = s.isolated_rotation_ratio();
    j["min_box"] = s.min_box;
    j["reach"] = s.reach;
    if (kind == ShapeKind::disk) {
        j["diameters"] = s.species_D;
        j["fractions"] = s.species_fraction;
        j["translational_drag"] = 1.0;  // the same for every disk (docs/physics.md)
        nlohmann::json moments = nlohmann::json::array();
        for (double d : s.species_D) moments.push_back(d * d / 8);
        j["I_per_species"] = moments;
    } else {
        j["strain_per_half_turn"] = s.isolated_rotation_ratio() > 0 ? std::numbers::pi / s.isolated_rotation_ratio()
                                                                    : std::numeric_limits<double>::infinity();
        if (!std::isfinite(j["strain_per_half_turn"].get<double>())) j["strain_per_half_turn"] = nullptr;
        nlohmann::json body = nlohmann::json::array();
        for (int k = 0; k < s.rods; ++k)
            body.push_back({s.body_from[k].x(), s.body_from[k].y(), s.body_to[k].x(), s.body_to[k].y()});
        j["body_rods"] = body;
        if (kind == ShapeKind::composite) {
            j["centre"] = {s.centre.x(), s.centre.y()};
            j["delta"] = s.delta;
        }
    }
    if (!a.explain) {
        std::cout << j.dump(2) << "\n";
        return 0;
    }
    for (auto it = j.begin(); it != j.end(); ++it)
        std::printf("%-24s %s\n", it.key().c_str(),
                    it.value().is_string() ? it.value().get<std::string>().c_str() : it.value().dump().c_str());
    return 0;
}

int info_command(const InfoArgs& args) {
    const double A = args.A;
    const bool explain = args.explain;
    DragModel drag = DragModel::thin_rod;
    if (!parse_drag_model(args.drag, drag))
        throw InputError(located("--drag", 0, "", "unknown drag model '" + args.drag + "' (thin_rod or area)"));
    ShapeKind kind;
    if (!parse_shape_kind(args.shape, kind))
        throw InputError(
            located("--shape", 0, "", "unknown shape '" + args.shape + "' (staple, rod, disk or composite)"));
    if (!(A > 0) || !std::isfinite(A)) throw InputError(located("--A", 0, "", "must be a finite number > 0"));
    if (kind != ShapeKind::staple) return shape_info(args, drag, kind);
    const StapleShape s = StapleShape::make(A, drag);
    nlohmann::json j;
    j["A"] = s.A;
    j["D"] = s.D;
    j["drag"] = to_string(s.drag);
    j["area"] = s.area;
    j["offset_c"] = s.offset;
    j["I"] = s.moment;
    j["C"] = s.anisotropy;
    j["isolated_rotation_ratio"] = s.isolated_rotation_ratio();
    j["strain_per_half_turn"] = std::numbers::pi / s.isolated_rotation_ratio();
    j["min_box"] = s.min_box;
    if (!explain) {
        std::cout << j.dump(2) << "\n";
        return 0;
    }
    // One line per number: name, value, unit, meaning (docs/physics.md has the derivations).
    struct Line {
        const char* key;
        const char* unit;
        const char* meaning;
    };
    const Line lines[] = {
        {"A", "D", "rod axis length of each of the three rods (spine and two barbs)"},
        {"D", "D", "rod diameter, the unit of length"},
        {"drag", "", "drag model: where the reference point r_i sits and how drag is spread"},
        {"area", "D^2", "area of one staple (the three spherocylinders, overlaps counted once)"},
        {"offset_c", "D", "c: distance of r_i below the spine axis, along the symmetry axis"},
        {"I", "D^2", "moment of the drag about r_i divided by the total drag (I = int r^2 / int 1)"},
        {"C", "1", "anisotropy of the isolated staple's rotation, f(theta) = (1 - C cos 2theta) / 2"},
        {"isolated_rotation_ratio", "1", "<|dtheta/dt|> / shear rate of an isolated staple = sqrt(1 - C^2) / 2"},
        {"strain_per_half_turn", "1", "strain over which an isolated staple turns by pi = pi / the ratio above"},
        {"min_box", "D", "smallest box side allowed: the staple's longest chord + D (no staple meets its own image)"},
    };
    for (const Line& l : lines) {
        const nlohmann::json& v = j[l.key];
        const std::string value = v.is_string() ? v.get<std::string>() : v.dump();
        std::printf("%-24s %-20s %-4s %s\n", l.key, value.c_str(), l.unit, l.meaning);
    }
    return 0;
}

}  // namespace

void add_engine_commands(CLI::App& app, const std::string& command_line) {
    auto run_args = std::make_shared<RunArgs>();
    CLI::App* run = app.add_subcommand("run", "Run a scene (the built-in demo when none is given)");
    run->add_option("scene", run_args->scene, "Scene file (TOML)");
    run->add_option("--set", run_args->sets,
                    "Override a scene value: key.path=value (e.g. system.N=256, stage.0.rate=1e-4)");
    run->add_option("--out", run_args->out, "Output directory (overrides output.dir)");
    run->add_option("--gl", run_args->gl, "GL context for [render]: osmesa, egl or auto")
        ->check(CLI::IsMember({"osmesa", "egl", "auto"}));
    run->add_option("--threads", run_args->threads,
                    "Worker threads, 1 .. 1024, pinned (default: the CPUs the process may use, fewer while they are "
                    "busy; docs/performance-threads.md)")
        ->check(CLI::Range(1, 1024));
    run->add_option("--resume", run_args->resume,
                    "Continue the run in DIR from DIR/checkpoint (scene: DIR/scene.toml)");
    run->add_flag("--quiet,-q", run_args->quiet, "No progress (unless --progress always) and no closing message");
    run->add_flag("--overwrite", run_args->overwrite,
                  "Replace the run in the output directory: first remove the files its manifest.json lists");
    run->add_option("--progress", run_args->progress,
                    "auto: a live line on a terminal, else a line every --progress-every seconds (not with --quiet); "
                    "always: also with --quiet; never")
        ->check(CLI::IsMember({"auto", "always", "never"}))
        ->capture_default_str();
    run->add_option("--progress-every", run_args->progress_every, "Seconds between progress lines off a terminal")
        ->check(CLI::Range(0.01, 1e9))
        ->capture_default_str();
    run->add_flag("--force", run_args->force,
                  "Run even when the estimate of its memory or outputs exceeds what the machine has (docs/outputs.md)");
    run->add_flag("--from-previous", run_args->from_previous,
                  "With --resume: continue from DIR/checkpoint.prev (the checkpoint before the last one)");
    run->callback([run_args, command_line]() { throw CLI::RuntimeError(run_command(*run_args, command_line)); });

    auto eval_args = std::make_shared<EvalArgs>();
    CLI::App* ev = app.add_subcommand("eval", "Energy, stress, contacts, forces and torques of a state file, as JSON");
    ev->add_option("state", eval_args->path, "State file (extended XYZ)")->required();
    ev->add_option("--drag", eval_args->drag, "Drag model (default: the file's Drag=)");
    ev->add_flag("--all-frames", eval_args->all_frames,
                 "Every frame of a trajectory: one JSON object a line (default: the first frame)");
    ev->add_flag("--scalars", eval_args->scalars, "Leave out the per-staple force and torque arrays");
    ev->callback([eval_args]() { throw CLI::RuntimeError(eval_command(*eval_args)); });

    auto info_args = std::make_shared<InfoArgs>();
    CLI::App* info = app.add_subcommand("info", "Geometry constants of a shape: area, c, I, C, isolated rotation");
    info->add_option("--shape", info_args->shape, "staple (default), rod, disk or composite");
    info->add_option("--A", info_args->A, "Rod axis length A (in D): staple and rod");
    info->add_option("--drag", info_args->drag, "Drag model: thin_rod or area");
    info->add_option("--diameters", info_args->diameters,
                     "Disk diameters (default 1 1.4); for --shape rod: polydisperse rods of aspect ratio A")
        ->delimiter(',')
        ->each([info_args](const std::string&) { info_args->sizes_given = true; });
    info->add_option("--fractions", info_args->fractions, "Disk (or rod) number fractions (default 0.5 0.5)")
        ->delimiter(',');
    info->add_option("--rods", info_args->rods, "Composite rods: x0,y0,x1,y1 per rod, all in one list")->delimiter(',');
    info->add_flag("--explain", info_args->explain, "One line per number: value, unit and meaning (instead of JSON)");
    info->callback([info_args]() { throw CLI::RuntimeError(info_command(*info_args)); });

    auto keys_markdown = std::make_shared<bool>(false);
    CLI::App* keys =
        app.add_subcommand("keys", "Every scene key with type, default, unit and meaning (docs/scenes.md)");
    keys->add_flag("--markdown", *keys_markdown, "As docs/scenes.md (the default is the same text)");
    keys->callback([keys_markdown]() {  // keeps the flag's storage alive while CLI11 parses
        std::cout << scene_keys_markdown();
        throw CLI::RuntimeError(0);
    });
}

}  // namespace staples::cli
