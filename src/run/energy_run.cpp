#include "energy_run.hpp"

#include "checkpoint.hpp"
#include "error.hpp"
#include "forces.hpp"
#include "io.hpp"
#include "output_dir.hpp"
#include "quasistatic.hpp"
#include "rattlers.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <unistd.h>

namespace staples {

bool is_energy_scene(const Scene& scene) {
    return scene.stages.size() == 1 &&
           (scene.stages[0].protocol == Protocol::minimize || scene.stages[0].protocol == Protocol::quasistatic);
}

namespace {

namespace fs = std::filesystem;

// measurements.csv of an energy scene: one row per minimised state (docs/outputs.md).
const char* const header =
    "trial,phi,L,jammed,energy,p,Pxx,Pxy,Pyx,Pyy,z,z_nr,rattlers,contacts,crossings,max_overlap,residual,"
    "iterations,stop,phi_lo,phi_hi,from\n";

std::string num(double x) {
    if (std::isnan(x)) return "";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.12g", x);
    return buf;
}

std::string row(const QuasistaticTrial& t, double L, const std::string& stop) {
    std::ostringstream r;
    r << t.index << ',' << num(t.phi) << ',' << num(L) << ',' << (t.jammed ? 1 : 0) << ',' << num(t.energy) << ','
      << num(t.pressure) << ',' << num(t.stress(0, 0)) << ',' << num(t.stress(0, 1)) << ',' << num(t.stress(1, 0))
      << ',' << num(t.stress(1, 1)) << ',' << num(t.z) << ',' << num(t.rattlers.mean_contact_number()) << ','
      << t.rattlers.rattlers << ',' << t.contacts << ',' << t.crossings << ',' << num(t.max_overlap) << ','
      << num(t.fire.residual) << ',' << t.fire.iterations << ',' << stop << ',' << num(t.phi_lo) << ',' << num(t.phi_hi)
      << ',' << t.from << '\n';
    return r.str();
}

void append(const fs::path& path, const std::string& text) {
    std::FILE* f = std::fopen(path.c_str(), "ab");
    if (!f) throw InputError(located(path.string(), 0, "", "cannot append"));
    std::fwrite(text.data(), 1, text.size(), f);  // one whole row per write
    std::fclose(f);
}

nlohmann::json describe(const QuasistaticTrial& t, int N, int dof) {
    return {{"phi", t.phi},
            {"energy_per_particle", t.energy},
            {"p", t.pressure},
            {"z", t.z},
            {"z_without_rattlers", t.rattlers.mean_contact_number()},
            {"rattlers", t.rattlers.rattlers},
            {"particles_without_rattlers", N - t.rattlers.rattlers},
            {"contacts", t.contacts},
            {"contacts_without_rattlers", t.rattlers.contacts},
            {"z_isostatic", 2 * dof},
            {"crossings", t.crossings},
            {"max_overlap", t.max_overlap},
            {"residual", t.fire.residual},
            {"iterations", t.fire.iterations},
            {"stop", to_string(t.fire.stop)},
            {"jammed", t.jammed}};
}

nlohmann::json describe(const FireSettings& f) {
    return {{"method", "fire"},
            {"dt", f.dt},
            {"dt_max", f.dt_max},
            {"dt_min", f.dt_min},
            {"alpha_start", f.alpha_start},
            {"f_alpha", f.f_alpha},
            {"f_inc", f.f_inc},
            {"f_dec", f.f_dec},
            {"n_min", f.n_min},
            {"max_move", f.max_move},
            {"force_tolerance", f.force_tolerance},
            {"energy_tolerance", f.energy_tolerance},
            {"energy_change_tolerance", f.energy_change_tolerance},
            {"check_every", f.check_every},
            {"max_iterations", f.max_iterations}};
}

}  // namespace

RunSummary run_energy_scene(const Scene& scene, RunOptions& options) {
    const auto wall_start = std::chrono::steady_clock::now();
    std::error_code ec;
    const Stage& stage = scene.stages.at(0);
    const bool quasistatic = stage.protocol == Protocol::quasistatic;

    // Validation first: nothing is written for a bad scene or state.
    State state = initial_state(scene);
    if (scene.state_file) check_scene_budget(scene, options, state);
    if (state.size() == 0) throw InputError(located(scene.file, 0, "system", "no particles to minimise"));
    const int dof = stage.dof.value_or(degrees_of_freedom(state.shape));
    QuasistaticSettings qs;
    qs.phi_step = stage.phi_step.value_or(qs.phi_step);
    qs.phi_tolerance = stage.phi_tolerance.value_or(qs.phi_tolerance);
    qs.phi_max = stage.until_phi.value_or(qs.phi_max);
    qs.dof = dof;
    if (quasistatic && qs.phi_tolerance > qs.phi_step)
        throw InputError(located(scene.origin("stage.0.phi_tolerance"), stage.line, "stage.0.phi_tolerance",
                                 "must not exceed phi_step (" + num(qs.phi_step) + ")"));

    std::ostringstream text;
    text << "# scene as run by staples " << version() << " (from " << scene.file << ")\n" << scene.as_run << "\n";
    const std::string scene_text = text.str();
    const std::string scene_hash = hex64(fnv1a64(scene_text));

    Manifest manifest;
    manifest.version = version();
    manifest.identity = run_identity(scene);
    RunSummary summary;
    ClaimResult claim;
    std::vector<std::string> keep;
    // One writer per directory (output_dir.hpp): locked before the directory is read.
    auto lock = [&] {
        if (!options.lock.held() || options.lock.dir() != scene.out_dir)
            options.lock = DirLock::acquire(scene.out_dir, options.out_key);
    };
    if (fs::is_directory(scene.out_dir, ec) && ::access(scene.out_dir.c_str(), W_OK | X_OK) == 0) lock();
    if (options.resume) {
        // No checkpoint: the run starts again from the beginning, into its own directory.
        if (const auto old = read_manifest(scene.out_dir)) {
            if (old->complete) {
                summary.status = "complete";
                summary.final_state = state;
                return summary;
            }
            manifest.identity = old->identity;
            claim.remove = old;
        }
        keep.push_back("scene.toml");
    } else {
        if (scene.state_file && fs::equivalent(*scene.state_file, scene.out_dir / "final.xyz", ec))
            throw InputError(located(options.out_key, 0, "",
                                     "the run would overwrite its own state file " + scene.state_file->string()));
        if (!scene.file.empty() && fs::equivalent(scene.file, scene.out_dir / "scene.toml", ec))
            throw InputError(located(options.out_key, 0, "",
                                     "the run would overwrite its scene file " + scene.file +
                                         " (DIR/scene.toml is the scene as run): give another output directory"));
        claim = claim_output_dir(scene.out_dir, manifest.identity, options.overwrite, options.out_key);
        if (claim.claim == Claim::same_complete) {
            summary.status = "complete";
            summary.final_state = state;
            return summary;
        }
    }
    fs::create_directories(scene.out_dir, ec);
    if (ec || !fs::is_directory(scene.out_dir))
        throw InputError(
            located(options.out_key == "output.dir" ? scene.origin("output.dir") : options.out_key, 0,
                    options.out_key == "output.dir" ? "output.dir" : "",
                    "cannot create directory " + scene.out_dir.string() + (ec ? ": " + ec.message() : "")));
    lock();
    take_noted_outputs(scene.out_dir);
    if (claim.remove) remove_run_files(scene.out_dir, *claim.remove, keep);
    auto update_manifest = [&](bool complete) {
        for (auto& f : take_noted_outputs(scene.out_dir)) manifest.files.push_back(std::move(f));
        manifest.files.push_back(manifest_name);
        manifest.complete = complete;
        write_manifest(scene.out_dir, manifest);
    };
    if (!options.resume)
        write_file_atomic(scene.out_dir / "scene.toml", scene_text, true);
    else
        manifest.files.push_back("scene.toml");
    update_manifest(false);

    const fs::path csv = scene.out_dir / "measurements.csv";
    write_file_atomic(csv, header);
    const bool progress = options.progress_mode != ProgressMode::none || options.progress;
    if (progress)
        std::fprintf(stderr, "staples: started %s -> %s: %s of %d particles from phi = %.6g\n", scene.file.c_str(),
                     scene.out_dir.string().c_str(), quasistatic ? "quasistatic jamming" : "minimisation", state.size(),
                     state.packing_fraction());

    ForceField forces(state.shape, scene.skin);
    const FireSettings& fire = scene.minimizer;
    nlohmann::json result;
    std::optional<State> unjammed;
    try {
        if (!quasistatic) {
            // Row 0: the state as given; row 1: minimised.
            QuasistaticTrial start;
            {
                const ContactReport rep = forces.report(state.position, state.theta, state.box());
                start = measure_state(state, rep, fire.energy_tolerance, dof);
                start.fire.residual = force_residual(rep.forces.force, rep.forces.torque, rotation_length(state.shape));
                start.phi_lo = start.phi_hi = NAN;
            }
            append(csv, row(start, state.L, "start"));
            QuasistaticTrial t = minimise_and_measure(state, forces, fire, dof, options.stop);
            t.index = 1;
            t.phi_lo = t.phi_hi = NAN;
            append(csv, row(t, state.L, to_string(t.fire.stop)));
            summary.steps = t.fire.iterations;
            if (t.fire.stop == FireStop::interrupted) summary.status = "interrupted";
            result["start"] = describe(start, state.size(), dof);
            result["minimized"] = describe(t, state.size(), dof);
            if (progress)
                std::fprintf(stderr, "staples: minimised: E/N = %.6g, residual %.3g, %ld iterations (%s)\n", t.energy,
                             t.fire.residual, t.fire.iterations, to_string(t.fire.stop).c_str());
        } else {
            auto on_trial = [&](const QuasistaticTrial& t, const State& s) {
                append(csv, row(t, s.L, to_string(t.fire.stop)));
                if (progress)
                    std::fprintf(stderr,
                                 "staples: trial %d: phi = %.8f %s, E/N = %.4g, p = %.4g, <z> = %.4g (%.4g without %d "
                                 "rattlers), %ld iterations (%s)\n",
                                 t.index, t.phi, t.jammed ? "jammed  " : "unjammed", t.energy, t.pressure, t.z,
                                 t.rattlers.mean_contact_number(), t.rattlers.rattlers, t.fire.iterations,
                                 to_string(t.fire.stop).c_str());
            };
            QuasistaticResult q = quasistatic_jamming(state, forces, fire, qs, on_trial, options.stop);
            summary.steps = q.iterations;
            if (q.interrupted) summary.status = "interrupted";
            nlohmann::json jam;
            jam["found"] = q.found;
            if (!q.found) jam["message"] = q.message;
            jam["phi_step"] = qs.phi_step;
            jam["phi_tolerance"] = qs.phi_tolerance;
            jam["until_phi"] = qs.phi_max;
            jam["dof"] = dof;
            jam["trials"] = q.trials.size();
            if (q.found) {
                jam["phi_J"] = q.phi_jamming();
                jam["phi_unjammed"] = q.below_jamming->phi;
                jam["at_jamming"] = describe(*q.at_jamming, state.size(), dof);
                jam["below_jamming"] = describe(*q.below_jamming, state.size(), dof);
                state = *q.jammed;
                unjammed = q.unjammed;
            } else if (!q.trials.empty()) {
                jam["last"] = describe(q.trials.back(), state.size(), dof);
            }
            result["jamming"] = jam;
            if (progress && q.found)
                std::fprintf(stderr, "staples: phi_J = %.8f (unjammed at %.8f), <z> = %.5g without %d rattlers\n",
                             q.phi_jamming(), q.below_jamming->phi, q.at_jamming->rattlers.mean_contact_number(),
                             q.at_jamming->rattlers.rattlers);
            else if (progress)
                std::fprintf(stderr, "staples: no jamming point: %s\n", q.message.c_str());
        }
    } catch (const SimulationError& e) {
        summary.status = std::string("failed: ") + e.what();
    }

    write_state(scene.out_dir / "final.xyz", state);
    if (unjammed) write_state(scene.out_dir / "unjammed.xyz", *unjammed);
    summary.force_evaluations = forces.evaluations();
    summary.neighbour_rebuilds = forces.rebuilds();
    summary.observable_passes = forces.reports();
    summary.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

    nlohmann::json j;
    j["version"] = version();
    j["scene_hash"] = scene_hash;
    j["resumed"] = options.resume;
    j["status"] = summary.status;
    j["scene"] = scene.file;
    j["command"] = options.command_line;
    j["seed"] = scene.seed;
    j["N"] = state.size();
    j["protocol"] = quasistatic ? "quasistatic" : "minimize";
    j["minimizer"] = describe(fire);
    j["wall_seconds"] = summary.wall_seconds;
    j["steps"] = summary.steps;
    j["force_evaluations"] = summary.force_evaluations;
    j["neighbour_rebuilds"] = summary.neighbour_rebuilds;
    j["observable_passes"] = summary.observable_passes;
    j["final"] = {{"time", state.time}, {"phi", state.packing_fraction()}, {"strain", state.strain}, {"L", state.L}};
    for (auto& [key, value] : result.items()) j[key] = value;
    write_file_atomic(scene.out_dir / "summary.json", j.dump(2) + "\n", true);
    update_manifest(summary.status == "ok");
    summary.final_state = state;
    return summary;
}

}  // namespace staples
