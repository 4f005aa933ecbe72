#include "run.hpp"

#include "error.hpp"
#include "forces.hpp"
#include "integrator.hpp"
#include "io.hpp"
#include "observables.hpp"
#include "placement.hpp"
#include "snapshot_builder.hpp"
#include "version.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>

namespace staples {

const char* version() { return staples_version; }

State initial_state(const Scene& scene) {
    if (scene.state_file) {
        State s = read_state(*scene.state_file, scene.drag);
        if (scene.as_run.at_path("system.A") && s.shape.A != scene.A)
            throw InputError(located(scene.origin("system.A"), 0, "system.A",
                                     "differs from the state file's A=" + std::to_string(s.shape.A)));
        if (s.L < s.shape.min_box) {
            std::ostringstream msg;
            msg << "box side L = " << s.L << " is below the smallest allowed " << s.shape.min_box
                << " (a staple would reach its own image)";
            throw InputError(located(scene.state_file->string(), 2, "Lattice", msg.str()));
        }
        return s;
    }
    try {
        return random_sequential_addition(StapleShape::make(scene.A, scene.drag), scene.N, scene.phi0, scene.seed);
    } catch (const InputError& e) {
        throw InputError(located(scene.origin("system.phi0"), 0, "system", e.what()));
    }
}

namespace {

std::string fmt(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.12g", x);
    return buf;
}

// Stage length in time, checked before the simulation starts.
double stage_duration(const Scene& scene, const Stage& stage, int index, double phi_now, double L_now,
                      const StapleShape& shape) {
    const std::string key = "stage." + std::to_string(index);
    auto fail = [&](const std::string& sub, const std::string& msg) {
        throw InputError(located(scene.origin(key + "." + sub), scene.origin(key + "." + sub) == scene.file ? stage.line : 0,
                                 key + "." + sub, msg));
    };
    double T = 0.0;
    if (stage.duration) T = *stage.duration;
    else if (stage.strain) T = *stage.strain / std::abs(stage.rate);
    else if (stage.until_phi) {
        T = std::log(*stage.until_phi / phi_now) / (2.0 * stage.rate);
        if (T < 0) {
            std::ostringstream msg;
            msg << "rate " << stage.rate << " moves phi away from until_phi = " << *stage.until_phi
                << " (phi is " << phi_now << " when the stage starts)";
            fail("until_phi", msg.str());
        }
    }
    if (stage.protocol == Protocol::compress) {
        const double L_end = L_now * std::exp(-stage.rate * T);
        if (L_end < shape.min_box) {
            std::ostringstream msg;
            msg << "compression would shrink the box to L = " << L_end << ", below the smallest allowed "
                << shape.min_box << " (a staple would reach its own image)";
            fail(stage.until_phi ? "until_phi" : "duration", msg.str());
        }
        if (L_end > 1e12) fail("duration", "decompression would grow the box past 1e12");
    }
    if (T > 1e15) fail(stage.duration ? "duration" : "rate", "the stage would last longer than 1e15");
    return T;
}

// Rows of measurements at a time cadence, to measurements.csv.
class MeasurementWriter {
public:
    MeasurementWriter(const Scene& scene, const std::filesystem::path& path) : scene_(scene), path_(path) {
        std::string header;
        for (std::size_t k = 0; k < scene.columns.size(); ++k) header += (k ? "," : "") + scene.columns[k];
        write_file_atomic(path_, header + "\n");
    }

    void write(const State& s, const ContactReport* rep, long rebuilds) {
        std::string row;
        const double n = s.size();
        for (std::size_t k = 0; k < scene_.columns.size(); ++k) {
            const std::string& c = scene_.columns[k];
            double v = 0;
            if (c == "t") v = s.time;
            else if (c == "phi") v = s.packing_fraction();
            else if (c == "L") v = s.L;
            else if (c == "strain") v = s.strain;
            else if (c == "rebuilds") v = static_cast<double>(rebuilds);
            else if (c == "energy") v = rep->energy / n;
            else if (c == "p") v = rep->pressure();
            else if (c == "Pxx") v = rep->stress(0, 0);
            else if (c == "Pxy") v = rep->stress(0, 1);
            else if (c == "Pyx") v = rep->stress(1, 0);
            else if (c == "Pyy") v = rep->stress(1, 1);
            else if (c == "z") v = rep->mean_contact_number();
            else if (c == "contacts") v = static_cast<double>(rep->contacts.size());
            else if (c == "crossings") v = static_cast<double>(rep->crossings);
            else if (c == "max_overlap") v = rep->max_overlap;
            row += (k ? "," : "") + fmt(v);
        }
        row += "\n";
        std::FILE* f = std::fopen(path_.c_str(), "ab");
        if (!f) throw InputError(located(path_.string(), 0, "", "cannot append"));
        std::fwrite(row.data(), 1, row.size(), f);  // one whole row per write
        std::fclose(f);
        last_time_ = s.time;
        has_row_ = true;
    }

    bool written_at(double t) const { return has_row_ && last_time_ == t; }

private:
    const Scene& scene_;
    std::filesystem::path path_;
    double last_time_ = 0.0;
    bool has_row_ = false;
};

// Fires at t0 + k * every (k = 1, 2, ...), within a small fraction of a step.
class Cadence {
public:
    Cadence(double t0, double every) : t0_(t0), every_(every) {}
    bool due(double t, double dt) {
        if (every_ <= 0) return false;
        if (t < t0_ + (k_ + 1) * every_ - 1e-6 * dt) return false;
        while (t >= t0_ + (k_ + 1) * every_ - 1e-6 * dt) ++k_;
        return true;
    }

private:
    double t0_, every_;
    long long k_ = 0;
};

class Progress {
public:
    explicit Progress(bool on) : on_(on), start_(clock::now()), last_(start_) {}
    void update(double fraction, const State& s, long steps, bool shear) {
        if (!on_) return;
        const auto now = clock::now();
        if (std::chrono::duration<double>(now - last_).count() < 0.5) return;
        last_ = now;
        const double wall = std::chrono::duration<double>(now - start_).count();
        const double eta = fraction > 0 ? wall * (1 - fraction) / fraction : 0;
        std::fprintf(stderr, "\r%5.1f%%  ETA %6.0fs  t=%-10.4g %s=%-8.5g  %6.0f steps/s   ", 100 * fraction, eta,
                     s.time, shear ? "strain" : "phi", shear ? s.strain : s.packing_fraction(), steps / std::max(wall, 1e-9));
        std::fflush(stderr);
        shown_ = true;
    }
    ~Progress() {
        if (shown_) std::fprintf(stderr, "\n");
    }

private:
    using clock = std::chrono::steady_clock;
    bool on_;
    bool shown_ = false;
    clock::time_point start_, last_;
};

}  // namespace

RunSummary run_scene(const Scene& scene, RunOptions& options) {
    const auto wall_start = std::chrono::steady_clock::now();
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::create_directories(scene.out_dir, ec);
    if (ec || !fs::is_directory(scene.out_dir))
        throw InputError(located(scene.origin("output.dir"), 0, "output.dir",
                                 "cannot create directory " + scene.out_dir.string()));
    {
        std::ostringstream text;
        text << "# scene as run by staples " << version() << " (from " << scene.file << ")\n" << scene.as_run << "\n";
        write_file_atomic(scene.out_dir / "scene.toml", text.str());
    }

    State state = initial_state(scene);
    const StapleShape shape = state.shape;
    // Stage lengths are checked up front so that no run fails after hours on bad input.
    std::vector<double> durations;
    {
        double phi = state.packing_fraction(), L = state.L;
        for (std::size_t k = 0; k < scene.stages.size(); ++k) {
            const Stage& st = scene.stages[k];
            const double T = stage_duration(scene, st, static_cast<int>(k), phi, L, shape);
            durations.push_back(T);
            if (st.protocol == Protocol::compress) {
                L *= std::exp(-st.rate * T);
                phi = shape.packing_fraction(state.size(), L);
            }
        }
    }
    double total_time = 0.0;
    for (double T : durations) total_time += T;

    ForceField forces(shape, scene.skin);
    Integrator integrator(scene.method, forces, StepGuard{scene.max_displacement});
    MeasurementWriter measurements(scene, scene.out_dir / "measurements.csv");
    const fs::path trajectory = scene.out_dir / "trajectory.xyz";
    if (scene.trajectory_every > 0) write_file_atomic(trajectory, "");
    const bool want_contacts = scene.needs_contacts();
    bool sinks_need_contacts = false;
    for (const auto& s : options.sinks) sinks_need_contacts = sinks_need_contacts || s->needs_contacts();

    RunSummary summary;
    const double run_t0 = state.time;
    Cadence row_cadence(run_t0, scene.every), traj_cadence(run_t0, scene.trajectory_every);
    double shear_rate = 0.0, compression_rate = 0.0;

    auto measure = [&]() {
        if (want_contacts) {
            const ContactReport rep = forces.report(state.position, state.theta, state.box());
            measurements.write(state, &rep, forces.rebuilds());
        } else {
            measurements.write(state, nullptr, forces.rebuilds());
        }
    };
    std::unique_ptr<Sampler> sampler;
    if (scene.observables) sampler = make_observables(*scene.observables, scene);
    auto feed_sampler = [&]() {
        if (!sampler || !sampler->due(state.time, state.strain, state.packing_fraction())) return;
        const ContactReport rep = forces.report(state.position, state.theta, state.box());
        sampler->sample(SampleContext{state, rep, shear_rate, compression_rate});
    };
    auto feed_sinks = [&]() {
        std::optional<ContactReport> rep;
        for (auto& sink : options.sinks) {
            if (!sink->due(state.time, state.strain, state.packing_fraction())) continue;
            if (sink->needs_contacts() && !rep) rep = forces.report(state.position, state.theta, state.box());
            sink->consume(make_snapshot(state, rep ? &*rep : nullptr, shear_rate, compression_rate));
        }
    };
    (void)sinks_need_contacts;

    Progress progress(options.progress);
    double done_time = 0.0;
    try {
        measure();
        if (scene.trajectory_every > 0) append_frame(trajectory, state);
        feed_sinks();
        for (std::size_t k = 0; k < scene.stages.size() && summary.status == "ok"; ++k) {
            const Stage& st = scene.stages[k];
            const double T = durations[k];
            if (T <= 0) continue;
            Flow flow;
            flow.compression_rate = st.protocol == Protocol::compress ? st.rate : 0.0;
            flow.shear_rate = st.protocol == Protocol::shear ? st.rate : 0.0;
            flow.t0 = state.time;
            flow.L0 = state.L;
            flow.strain0 = state.strain;
            shear_rate = flow.shear_rate;
            compression_rate = flow.compression_rate;
            const double t_end = flow.t0 + T;
            const double dt = scene.dt;
            for (long long n = 1;; ++n) {
                double t_next = flow.t0 + static_cast<double>(n) * dt;
                bool last = false;
                // The last step is shortened (or a sliver merged) so the stage ends exactly.
                if (t_next >= t_end - 1e-9 * dt) { t_next = t_end; last = true; }
                integrator.step(state, flow, t_next - state.time, t_next);
                ++summary.steps;
                if (row_cadence.due(state.time, dt) || (last && !measurements.written_at(state.time))) measure();
                if (traj_cadence.due(state.time, dt)) append_frame(trajectory, state);
                if (!options.sinks.empty()) feed_sinks();
                feed_sampler();
                progress.update((done_time + (state.time - flow.t0)) / std::max(total_time, 1e-300), state, summary.steps,
                                flow.shear_rate != 0.0);
                if (options.stop && options.stop->load()) { summary.status = "interrupted"; break; }
                if (last) break;
            }
            done_time += T;
        }
    } catch (const SimulationError& e) {
        summary.status = std::string("failed: ") + e.what();
        write_state(scene.out_dir / "last_good.xyz", state);
    }
    for (auto& sink : options.sinks) sink->finish();
    if (sampler) sampler->finish(scene.out_dir);

    write_state(scene.out_dir / "final.xyz", state);
    summary.force_evaluations = forces.evaluations();
    summary.neighbour_rebuilds = forces.rebuilds();
    summary.observable_passes = forces.reports();
    summary.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

    nlohmann::json j;
    j["version"] = version();
    j["status"] = summary.status;
    j["scene"] = scene.file;
    j["command"] = options.command_line;
    j["seed"] = scene.seed;
    j["N"] = state.size();
    j["integrator"] = to_string(scene.method);
    j["dt"] = scene.dt;
    j["wall_seconds"] = summary.wall_seconds;
    j["steps"] = summary.steps;
    j["force_evaluations"] = summary.force_evaluations;
    j["neighbour_rebuilds"] = summary.neighbour_rebuilds;
    j["observable_passes"] = summary.observable_passes;
    j["observable_samples"] = sampler ? sampler->samples() : 0;
    j["final"] = {{"time", state.time}, {"phi", state.packing_fraction()}, {"strain", state.strain}, {"L", state.L}};
    long contexts = 0;
    nlohmann::json sinks = nlohmann::json::array();
    for (auto& sink : options.sinks) {
        nlohmann::json sj = nlohmann::json::parse(sink->summary_json(), nullptr, false);
        if (sj.is_object() && sj.contains("gl_contexts_created") && sj["gl_contexts_created"].is_number())
            contexts += sj["gl_contexts_created"].get<long>();
        sinks.push_back(sj);
    }
    j["gl_contexts_created"] = contexts;
    j["renderers"] = sinks;
    write_file_atomic(scene.out_dir / "summary.json", j.dump(2) + "\n");
    summary.final_state = state;
    return summary;
}

}  // namespace staples
