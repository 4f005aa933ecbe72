#include "run.hpp"

#include "checkpoint.hpp"
#include "energy_run.hpp"
#include "error.hpp"
#include "forces.hpp"
#include "integrator.hpp"
#include "io.hpp"
#include "observables.hpp"
#include "observables_overlaps.hpp"
#include "placement.hpp"
#include "snapshot_builder.hpp"
#include "run_writers.hpp"
#include "stepper.hpp"
#include "version.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <unistd.h>

namespace staples {

const char* version() { return staples_version; }

State initial_state(const Scene& scene) {
    if (scene.state_file) {
        State s = read_state(*scene.state_file, scene.drag);
        if (scene.as_run.at_path("system.A") && s.shape.A != scene.A)
            throw InputError(located(scene.origin("system.A"), 0, "system.A",
                                     "differs from the state file's A=" + std::to_string(s.shape.A)));
        if (scene.as_run.at_path("system.shape") && s.shape.kind != scene.shape)
            throw InputError(located(scene.origin("system.shape"), 0, "system.shape",
                                     "differs from the state file's Shape=" + to_string(s.shape.kind)));
        if (s.L < s.shape.min_box) {
            std::ostringstream msg;
            msg << "box side L = " << s.L << " is below the smallest allowed " << s.shape.min_box
                << " (a staple would reach its own image)";
            throw InputError(located(scene.state_file->string(), 2, "Lattice", msg.str()));
        }
        return s;
    }
    const int line = scene_line(scene, "system.phi0");
    try {
        return random_sequential_addition(make_shape(scene.shape_spec()), scene.N, scene.phi0, scene.seed);
    } catch (const InputError& e) {
        throw InputError(located(scene.origin("system.phi0"), line, "system", e.what()));
    } catch (const SimulationError& e) {
        // Not a numerical failure: the scene asked for more than random placement reaches.
        std::ostringstream msg;
        msg << e.what() << "; give a smaller phi0 and reach " << scene.phi0 << " with a compress stage";
        throw InputError(located(scene.origin("system.phi0"), line, "system.phi0", msg.str()));
    }
}

int scene_line(const Scene& scene, const std::string& key) {
    if (scene.overridden.count(key)) return 0;
    const toml::node* n = scene.as_run.at_path(key).node();
    return n ? static_cast<int>(n->source().begin.line) : 0;
}

double measurement_value(const std::string& c, const State& s, const ContactReport* rep,
                         const MeasurementCounters& counters) {
    if (c == "t") return s.time;
    if (c == "phi") return s.packing_fraction();
    if (c == "L") return s.L;
    if (c == "strain") return s.strain;
    if (c == "rebuilds") return static_cast<double>(counters.rebuilds);
    if (c == "evaluations") return static_cast<double>(counters.evaluations);
    if (c == "dt") return counters.dt;
    if (c == "energy") return rep->energy / static_cast<double>(s.size());  // per staple
    if (c == "p") return rep->pressure();
    if (c == "Pxx") return rep->stress(0, 0);
    if (c == "Pxy") return rep->stress(0, 1);
    if (c == "Pyx") return rep->stress(1, 0);
    if (c == "Pyy") return rep->stress(1, 1);
    if (c == "z") return rep->mean_contact_number();
    if (c == "contacts") return static_cast<double>(rep->contacts.size());
    if (c == "crossings") return static_cast<double>(rep->crossings);
    if (c == "max_overlap") return rep->max_overlap;
    if (const auto threshold = overlap_column_threshold(c)) return overlap_fraction(*rep, *threshold);
    return 0.0;
}

namespace {

// Step sizes one stage used.
struct StageStats {
    long steps = 0;
    long rejected = 0;
    long force_evaluations = 0;
    double duration = 0.0;
    double h_min = INFINITY, h_max = 0.0;
    void add(double h) {
        ++steps;
        h_min = std::min(h_min, h);
        h_max = std::max(h_max, h);
    }
};

// summary.json's keys of every run: what ran, how it ended, the work it took.
nlohmann::json summary_json(const Scene& scene, const RunOptions& options, const RunSummary& summary,
                            const State& state, const std::string& scene_hash, bool resumed) {
    nlohmann::json j;
    j["version"] = version();
    j["scene_hash"] = scene_hash;
    j["resumed"] = resumed;
    j["status"] = summary.status;
    j["scene"] = scene.file;
    j["command"] = options.command_line;
    j["seed"] = scene.seed;
    j["N"] = state.size();
    j["wall_seconds"] = summary.wall_seconds;
    j["steps"] = summary.steps;
    j["force_evaluations"] = summary.force_evaluations;
    j["neighbour_rebuilds"] = summary.neighbour_rebuilds;
    j["observable_passes"] = summary.observable_passes;
    j["final"] = {{"time", state.time}, {"phi", state.packing_fraction()}, {"strain", state.strain}, {"L", state.L}};
    return j;
}

// ... and of a time integration: the integrator, the observables' samples, the renderers,
// the step sizes stage by stage.
void describe_integration(nlohmann::json& j, const Scene& scene, const RunOptions& options, long samples,
                          const std::vector<StageStats>& stage_stats) {
    j["integrator"] = to_string(scene.method);
    j["dt"] = scene.dt;
    j["observable_samples"] = samples;
    long contexts = 0;
    nlohmann::json sinks = nlohmann::json::array();
    for (auto& sink : options.sinks) {
        nlohmann::json sj = nlohmann::json::parse(sink->summary_json(), nullptr, false);
        if (sj.is_object() && sj.contains("gl_contexts_created") && sj["gl_contexts_created"].is_number())
            contexts += sj["gl_contexts_created"].get<long>();
        sinks.push_back(sj);
    }
    j["gl_contexts_created"] = contexts;
    nlohmann::json stages = nlohmann::json::array();
    for (const StageStats& st : stage_stats)
        stages.push_back({{"steps", st.steps},
                          {"rejected_steps", st.rejected},
                          {"force_evaluations", st.force_evaluations},
                          {"duration", st.duration},
                          {"dt_min", st.steps ? st.h_min : 0.0},
                          {"dt_max", st.h_max},
                          {"dt_mean", st.steps ? st.duration / st.steps : 0.0},
                          {"force_evaluations_per_time", st.duration > 0 ? st.force_evaluations / st.duration : 0.0}});
    j["stages"] = stages;
    j["renderers"] = sinks;
}

}  // namespace

RunIdentity run_identity(const Scene& scene) {
    std::ostringstream text;
    text << scene.as_run;
    std::string bytes = text.str();
    if (scene.state_file) {
        std::error_code ec;
        if (std::filesystem::exists(*scene.state_file, ec)) bytes += "\n# state\n" + read_file(*scene.state_file);
    }
    return RunIdentity{hex64(fnv1a64(bytes)), scene.seed, scene.file};
}

namespace {

namespace fs = std::filesystem;

// What a run starts from. Resumed (issue 7): the checkpoint, and the scene.toml the run
// was started with (the checkpoint names its hash, so a scene edited since is refused).
// New: the scene's text as it will be written to DIR/scene.toml. An energy scene
// (energy_run.hpp) keeps no checkpoint: resumed, it starts again (`restart`).
struct StartPoint {
    std::optional<Checkpoint> ck;
    bool restart = false;
    std::string scene_hash, scene_text;
};

StartPoint read_start_point(const Scene& scene, const RunOptions& options, bool energy) {
    StartPoint p;
    if (options.resume && !energy) {
        const fs::path path = scene.out_dir / options.resume_from;
        p.ck = parse_checkpoint(read_file(path), path.string());
        if (p.ck->format < 4)
            throw InputError(located(
                path.string(), 0, "",
                "written by an older staples (checkpoint format " + std::to_string(p.ck->format) + "): cannot resume"));
        p.scene_hash = hex64(fnv1a64(read_file(scene.out_dir / "scene.toml")));
        if (p.scene_hash != p.ck->scene_hash)
            throw InputError(
                located(path.string(), 0, "scene_hash", "scene.toml has changed since the checkpoint was written"));
        if (p.ck->durations.size() != scene.stages.size() ||
            p.ck->stage > static_cast<long long>(scene.stages.size()) || p.ck->method != to_string(scene.method))
            throw InputError(located(path.string(), 0, "", "does not match scene.toml (stages or integrator)"));
    } else {
        std::ostringstream text;
        text << "# scene as run by staples " << version() << " (from " << scene.file << ")\n" << scene.as_run << "\n";
        p.scene_text = text.str();
        p.scene_hash = hex64(fnv1a64(p.scene_text));
        p.restart = options.resume;
    }
    return p;
}

// The output directory of a run (output_dir.hpp): claimed, created, the sinks opened
// in it, the earlier run's files removed (--overwrite), and its manifest kept.
class OutputDirectory {
public:
    OutputDirectory(const Scene& scene, RunOptions& options) : scene_(scene), options_(options) {
        manifest_.version = version();
        manifest_.identity = run_identity(scene);
        manifest_.patterns = options.output_patterns;
    }

    // False when the directory already holds this run, finished (nothing to do).
    bool open(const StartPoint& start) {
        std::error_code ec;
        const bool existed = fs::exists(scene_.out_dir, ec);
        ClaimResult claim;
        // One writer per directory: the lock comes before the claim reads the directory
        // (or, for a new directory, right after it is made) and before any write.
        if (fs::is_directory(scene_.out_dir, ec) && ::access(scene_.out_dir.c_str(), W_OK | X_OK) == 0) lock();
        std::vector<std::string> keep;
        if (start.restart) {
            // Starts again, into the directory of the run it continues (its scene.toml kept).
            if (const auto old = read_manifest(scene_.out_dir)) {
                if (old->complete) return false;
                manifest_.identity = old->identity;
                claim.remove = old;
            }
            keep.push_back("scene.toml");
        } else if (!start.ck) {
            if (scene_.state_file && fs::equivalent(*scene_.state_file, scene_.out_dir / "final.xyz", ec))
                throw InputError(located(options_.out_key, 0, "",
                                         "the run would overwrite its own state file " + scene_.state_file->string()));
            if (!scene_.file.empty() && fs::equivalent(scene_.file, scene_.out_dir / "scene.toml", ec))
                throw InputError(located(options_.out_key, 0, "",
                                         "the run would overwrite its scene file " + scene_.file +
                                             " (DIR/scene.toml is the scene as run): give another output directory"));
            claim = claim_output_dir(scene_.out_dir, manifest_.identity, options_.overwrite, options_.out_key);
            if (claim.claim == Claim::same_complete) return false;
        } else if (const auto old = read_manifest(scene_.out_dir)) {
            manifest_.identity = old->identity;
            manifest_.files = old->files;
            for (const auto& p : old->patterns)
                if (std::find(manifest_.patterns.begin(), manifest_.patterns.end(), p) == manifest_.patterns.end())
                    manifest_.patterns.push_back(p);
        }
        fs::create_directories(scene_.out_dir, ec);
        if (ec || !fs::is_directory(scene_.out_dir)) {
            const bool from_scene = options_.out_key == "output.dir";
            throw InputError(
                located(from_scene ? scene_.origin("output.dir") : options_.out_key, 0, from_scene ? "output.dir" : "",
                        "cannot create directory " + scene_.out_dir.string() + (ec ? ": " + ec.message() : "")));
        }
        lock();
        open_sinks(existed);
        // Only now, with every check passed (the sinks' GL context and codec included), the
        // earlier run's files go (--overwrite), except those the sinks have just opened.
        std::vector<std::string> opened = outputs_.take(scene_.out_dir);
        keep.insert(keep.end(), opened.begin(), opened.end());
        if (claim.remove) remove_run_files(scene_.out_dir, *claim.remove, keep, options_.output_patterns);
        manifest_.files.insert(manifest_.files.end(), opened.begin(), opened.end());
        if (start.restart)
            manifest_.files.push_back("scene.toml");
        else if (!start.ck)
            write_file_atomic(outputs_, scene_.out_dir / "scene.toml", start.scene_text, true);
        if (!start.ck) update_manifest(false);
        return true;
    }

    // The files this run has written.
    OutputSet& outputs() { return outputs_; }

    void update_manifest(bool complete) {
        for (auto& f : outputs_.take(scene_.out_dir)) manifest_.files.push_back(std::move(f));
        manifest_.files.push_back(manifest_name);
        manifest_.complete = complete;
        write_manifest(scene_.out_dir, manifest_);
    }

private:
    void lock() {
        if (!options_.lock.held() || options_.lock.dir() != scene_.out_dir)
            options_.lock = DirLock::acquire(scene_.out_dir, options_.out_key);
    }

    void open_sinks(bool dir_existed) {
        if (!options_.open_sinks) return;
        std::error_code ec;
        std::vector<fs::path> new_dirs;  // frame directories the sinks will create
        for (const std::string& p : options_.output_patterns) {
            const fs::path d = (scene_.out_dir / p).parent_path();
            if (!fs::exists(d, ec)) new_dirs.push_back(d);
        }
        try {
            options_.open_sinks(options_);
            for (auto& sink : options_.sinks) sink->note_outputs_in(outputs_);
        } catch (...) {
            // The sinks are the last check (a GL context, a codec): leave no directory
            // behind that this run made.
            options_.sinks.clear();
            if (!dir_existed) fs::remove_all(scene_.out_dir, ec);
            for (const fs::path& d : new_dirs)
                if (fs::is_directory(d, ec) && fs::is_empty(d, ec)) fs::remove(d, ec);
            throw;
        }
    }

    const Scene& scene_;
    RunOptions& options_;
    Manifest manifest_;
    OutputSet outputs_;
};

// A run in progress: the state, the stepper (or, for an energy scene, its EnergyStage),
// the writers, the counters.
class Run {
public:
    Run(const Scene& scene, RunOptions& options, StartPoint start, State state, std::vector<Leg> legs,
        OutputDirectory& dir, EnergyStage* energy)
        : scene_(scene),
          options_(options),
          start_(std::move(start)),
          state_(std::move(state)),
          legs_(std::move(legs)),
          dir_(dir),
          energy_(energy),
          stepper_(state_.shape, StepperSettings::of(scene)),
          wall_start_(std::chrono::steady_clock::now()) {
        for (const Leg& leg : legs_) durations_.push_back(leg.duration);
        for (double T : durations_) total_time_ += T;
        make_writers();
        if (start_.ck)
            resume(*start_.ck);
        else if (!energy_)
            stepper_.resume(legs_, 0, 0, Flow{});
    }

    RunSummary run() {
        try {
            if (energy_)
                run_energy();
            else
                run_legs();
        } catch (const SimulationError& e) {
            summary_.status = std::string("failed: ") + e.what();
            // An energy run's final.xyz is the state its minimisation reached.
            if (!energy_) write_state(dir_.outputs(), scene_.out_dir / "last_good.xyz", state_);
        }
        finish();
        summary_.final_state = state_;
        return summary_;
    }

    // checkpoint.hpp: the run's own counters, the stepper's, then every writer's state.
    void save_checkpoint(const ProtocolPosition& at, bool complete) {
        Checkpoint c;
        c.version = version();
        c.scene_hash = start_.scene_hash;
        c.complete = complete;
        c.stage = static_cast<long long>(at.leg);
        c.step = at.step;
        c.flow_t0 = at.t0;
        c.flow_L0 = at.L0;
        c.flow_strain0 = at.strain0;
        c.durations = durations_;
        c.steps = summary_.steps;
        c.evaluations = forces().evaluations();
        c.method = to_string(scene_.method);
        c.integrator = {stepper_.controller_step(), stepper_.controller_error()};
        c.state = state_;
        const ForceField::ListOrigin& o = forces().list_origin();
        c.list_built = o.built;
        c.list_rebuilds = forces().rebuilds();
        c.list_L = o.box.L;
        c.list_strain = o.box.strain;
        c.list_position = o.position;
        c.list_theta = o.theta;
        for (const auto& w : writers_) {
            std::ostringstream out;
            w->save(out);
            c.writers.emplace_back(w->name(), out.str());
        }
        write_checkpoint_file(format_checkpoint(c));
        dir_.update_manifest(complete);
    }

private:
    ForceField& forces() { return stepper_.forces(); }

    void run_legs() {
        if (!start_.ck) {
            Moment m = moment(state_);
            m.start = true;
            write_due(m, ProtocolPosition{}, state_);
        }
        while (summary_.status == "ok") {
            stepper_.begin_leg(state_);
            if (stepper_.finished()) break;
            run_leg();
        }
    }

    // The energy stage in place of the legs: every minimised state is an instant at a
    // leg's end (a minimize scene's state as given, the run's start).
    void run_energy() {
        energy_->run(state_, forces(), options_.stop, [&](const QuasistaticTrial& t, const State& s, bool start) {
            Moment m = moment(s);
            m.start = start;
            m.leg_end = !start;
            write_due(m, ProtocolPosition{}, s, &t);
        });
        summary_.steps = energy_->iterations();
        if (energy_->interrupted()) summary_.status = "interrupted";
    }

    // The writers in the order they write at an instant; the checkpoint comes last, so
    // that it holds what the others wrote at the same instant.
    void make_writers();

    // Every counter, accumulator and file as it was at the checkpoint.
    void resume(const Checkpoint& ck) {
        for (auto& w : writers_) w->begin(true);
        summary_.steps = static_cast<long>(ck.steps);
        if (ck.integrator.size() == 2) stepper_.restore_controller(ck.integrator[0], ck.integrator[1]);
        ForceField::ListOrigin o;
        o.built = ck.list_built;
        o.position = ck.list_position;
        o.theta = ck.list_theta;
        o.box = Box{ck.list_L, ck.list_strain};
        forces().restore_list(o, static_cast<long>(ck.list_rebuilds), static_cast<long>(ck.evaluations));
        // Each writer takes the next saved state of its name; one the checkpoint lacks
        // (a renderer that was not open) starts afresh.
        std::size_t next = 0;
        for (auto& w : writers_) {
            for (std::size_t k = next; k < ck.writers.size(); ++k) {
                if (ck.writers[k].first != w->name()) continue;
                std::istringstream in(ck.writers[k].second);
                w->load(in);
                next = k + 1;
                break;
            }
        }
        if (ck.step > 0) {
            // Resumed inside a stage: its anchor as it was when the stage began.
            Flow anchor;
            anchor.t0 = ck.flow_t0;
            anchor.L0 = ck.flow_L0;
            anchor.strain0 = ck.flow_strain0;
            stepper_.resume(legs_, static_cast<std::size_t>(ck.stage), ck.step, anchor);
        } else {
            stepper_.resume(legs_, static_cast<std::size_t>(ck.stage), 0, Flow{});
        }
    }

    std::string description() const {
        std::ostringstream what;
        what << scene_.file << " -> " << scene_.out_dir.string() << ": " << state_.size() << " staples, "
             << scene_.stages.size() << (scene_.stages.size() == 1 ? " stage" : " stages") << ", t = " << state_.time
             << " to " << state_.time + total_time_ << (start_.ck ? " (resumed)" : "") << "; a line every "
             << options_.progress_every << " s";
        return what.str();
    }

    Moment moment(const State& s) const {
        Moment m;
        m.time = s.time;
        m.strain = s.strain;
        m.phi = s.packing_fraction();
        m.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
        return m;
    }

    // The next time a writer that lands (measurement rows, trajectory frames) is due.
    double next_landing() const {
        double t = INFINITY;
        for (const auto& w : writers_)
            if (w->lands()) t = std::min(t, w->trigger().next_time());
        return t;
    }

    // Asks every writer's trigger; computes what the due ones need once; writes. `s` is
    // the run's state, or an energy run's minimised state `trial`.
    void write_due(const Moment& m, const ProtocolPosition& at, const State& s,
                   const QuasistaticTrial* trial = nullptr) {
        std::vector<Writer*> due;
        Needs needs;
        for (const auto& w : writers_) {
            if (!w->trigger()(m)) continue;
            due.push_back(w.get());
            needs |= w->needs();
        }
        if (due.empty()) return;
        Instant in{s, m};
        in.trial = trial;
        in.shear_rate = shear_rate_;
        in.compression_rate = compression_rate_;
        // The counters before the contact pass (which may rebuild the neighbour list).
        in.counters = RunCounters{summary_.steps, forces().rebuilds(), forces().evaluations(), forces().reports(),
                                  stepper_.current_dt()};
        std::optional<ContactReport> report;
        if (needs.contacts) report = forces().report(s.position, s.theta, s.box());
        in.position = at;
        in.done = (done_time_ + (s.time - leg_t0_)) / std::max(total_time_, 1e-300);
        in.report = report ? &*report : nullptr;
        if (needs.step && !trial && step_h_ > 0) {
            in.theta_before = &theta_before_;
            in.step_h = step_h_;
        }
        std::optional<Snapshot> plain, with_contacts;
        for (Writer* w : due) {
            const Needs n = w->needs();
            if (!n.snapshot) continue;
            if (n.contacts && !with_contacts)
                with_contacts = make_snapshot(s, &*report, shear_rate_, compression_rate_);
            if (!n.contacts && !plain) plain = make_snapshot(s, nullptr, shear_rate_, compression_rate_);
        }
        in.snapshot = plain ? &*plain : nullptr;
        in.snapshot_with_contacts = with_contacts ? &*with_contacts : nullptr;
        for (Writer* w : due) w->write(in);
    }

    // Steps through the current leg to its end (or a stop signal).
    void run_leg() {
        const std::size_t k = stepper_.leg();
        const Flow flow = stepper_.flow();
        shear_rate_ = flow.shear_rate;
        compression_rate_ = flow.compression_rate;
        done_time_ = 0.0;
        for (std::size_t j = 0; j < k; ++j)
            if (durations_[j] > 0) done_time_ += durations_[j];
        leg_t0_ = flow.t0;
        StageStats stats;
        const long evals_before = forces().evaluations();
        for (;;) {
            // heun_adaptive lands exactly on the measurement and trajectory times too.
            if (keeps_step_) theta_before_ = state_.theta;
            const StepInfo info = stepper_.step(state_, next_landing());
            step_h_ = info.h;
            ++summary_.steps;
            stats.rejected += info.rejected;
            stats.add(info.h);
            Moment m = moment(state_);
            m.leg_end = info.leg_end;
            m.stop = options_.stop && options_.stop->load();
            // (leg, step): `step` steps of `leg` done; a finished leg is step 0 of the next.
            const ProtocolPosition at = info.leg_end ? ProtocolPosition{k + 1, 0, flow.t0, flow.L0, flow.strain0}
                                                     : ProtocolPosition{k, info.step, flow.t0, flow.L0, flow.strain0};
            write_due(m, at, state_);
            if (m.stop) {
                summary_.status = "interrupted";
                break;
            }
            if (info.leg_end) break;
        }
        stats.force_evaluations = forces().evaluations() - evals_before;
        stats.duration = state_.time - flow.t0;
        stage_stats_.push_back(stats);
    }

    // Every writer's finish, final.xyz, the counters; the summary and the last
    // checkpoint are writers too and come last (a run without checkpoints: the manifest).
    void finish() {
        Instant last{state_, moment(state_)};
        last.shear_rate = shear_rate_;
        last.compression_rate = compression_rate_;
        for (auto& w : writers_) {
            if (w.get() == checkpoint_writer_) continue;
            if (w.get() == summary_writer_) {
                write_state(dir_.outputs(), scene_.out_dir / "final.xyz", state_);
                summary_.force_evaluations = forces().evaluations();
                summary_.neighbour_rebuilds = forces().rebuilds();
                summary_.observable_passes = forces().reports();
                summary_.wall_seconds =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
            }
            w->finish(last);
        }
        if (checkpoint_writer_)
            checkpoint_writer_->finish(last);
        else
            dir_.update_manifest(summary_.status == "ok");
    }

    void write_checkpoint_file(const std::string& text) {
        const fs::path path = scene_.out_dir / "checkpoint", previous = scene_.out_dir / "checkpoint.prev";
        // checkpoint.prev is a second link to the current file (when it is whole), renamed
        // into place, and the new checkpoint replaces `checkpoint` by a rename: at every
        // moment both names hold a whole checkpoint (a kill between the steps loses neither).
        std::error_code e;
        if (fs::exists(path, e) && checkpoint_damage(read_file(path)).empty()) {
            const fs::path link = previous.string() + ".tmp";
            fs::remove(link, e);
            fs::create_hard_link(path, link, e);
            if (!e) fs::rename(link, previous, e);
            if (!e) dir_.outputs().note(previous);
        }
        write_file_atomic(dir_.outputs(), path, text, true);
    }

    friend class CheckpointWriter;
    friend class SummaryWriter;

    const Scene& scene_;
    RunOptions& options_;
    StartPoint start_;
    State state_;
    std::vector<Leg> legs_;
    OutputDirectory& dir_;
    EnergyStage* energy_;  // an energy scene's stage, in place of the legs
    Stepper stepper_;
    std::chrono::steady_clock::time_point wall_start_;
    std::vector<double> durations_;
    double total_time_ = 0.0;
    double shear_rate_ = 0.0, compression_rate_ = 0.0;
    double done_time_ = 0.0;  // the protocol's time in the legs before the current one
    double leg_t0_ = 0.0;     // the current leg's start time
    RunSummary summary_;
    std::vector<StageStats> stage_stats_;
    std::vector<std::unique_ptr<Writer>> writers_;
    bool keeps_step_ = false;           // a writer needs the angles before each step
    std::vector<double> theta_before_;  // the angles before the last step (keeps_step_)
    double step_h_ = 0.0;               // its length; 0 before the run's first step
    Writer* observables_ = nullptr;
    Writer* summary_writer_ = nullptr;
    Writer* checkpoint_writer_ = nullptr;
};

// Checkpoints (issue 7, checkpoint.hpp): at the start, every [output] checkpoint_every_time
// of time and checkpoint_every wall seconds (since the last one), when a signal stops
// the run, and at its end (complete) when it ended well.
class CheckpointWriter final : public Writer {
public:
    CheckpointWriter(Run& run, double t0)
        : Writer(
              Trigger::any_of({Trigger::at_start(), Trigger::every(Clock::time, run.scene_.checkpoint_every_time, t0),
                               Trigger::every(Clock::wall, run.scene_.checkpoint_every), Trigger::at_stop()})),
          run_(run) {}
    std::string name() const override { return "checkpoint"; }
    void write(const Instant& in) override { run_.save_checkpoint(in.position, false); }
    void finish(const Instant&) override {
        if (run_.summary_.status == "ok")
            run_.save_checkpoint(ProtocolPosition{run_.scene_.stages.size()}, true);
        else
            run_.dir_.update_manifest(false);
    }

private:
    Run& run_;
};

// summary.json, at the end of every run.
class SummaryWriter final : public Writer {
public:
    explicit SummaryWriter(Run& run) : run_(run) {}
    std::string name() const override { return "summary"; }
    void write(const Instant&) override {}
    void finish(const Instant&) override {
        const StartPoint& start = run_.start_;
        nlohmann::json j = summary_json(run_.scene_, run_.options_, run_.summary_, run_.state_, start.scene_hash,
                                        start.ck.has_value() || start.restart);
        if (run_.energy_)
            run_.energy_->describe(j);
        else
            describe_integration(j, run_.scene_, run_.options_, run_.observables_ ? run_.observables_->written() : 0,
                                 run_.stage_stats_);
        write_file_atomic(run_.dir_.outputs(), run_.scene_.out_dir / "summary.json", j.dump(2) + "\n", true);
    }

private:
    Run& run_;
};

void Run::make_writers() {
    const double t0 = state_.time;  // a resumed run's writers take their grids' origins from the checkpoint
    leg_t0_ = t0;
    if (energy_) {
        writers_.push_back(energy_->make_progress(options_.progress_mode != ProgressMode::none || options_.progress));
        writers_.push_back(energy_->make_rows(dir_.outputs()));
        writers_.push_back(std::make_unique<SummaryWriter>(*this));
        summary_writer_ = writers_.back().get();
        for (auto& w : writers_) w->begin(false);
        return;
    }
    ProgressSettings progress;
    progress.mode = options_.progress_mode != ProgressMode::none ? options_.progress_mode
                    : options_.progress                          ? ProgressMode::terminal
                                                                 : ProgressMode::none;
    progress.every = options_.progress_every;
    progress.description = description();
    progress.first_steps = start_.ck ? static_cast<long>(start_.ck->steps) : 0;
    writers_.push_back(make_progress_writer(progress));
    writers_.push_back(make_measurement_writer(scene_, t0, dir_.outputs()));
    writers_.push_back(make_trajectory_writer(scene_, t0, dir_.outputs()));
    for (auto& sink : options_.sinks) writers_.push_back(make_sink_writer(*sink));
    if (scene_.observables) {
        writers_.push_back(make_observables(*scene_.observables, scene_, &dir_.outputs()));
        observables_ = writers_.back().get();
    }
    writers_.push_back(std::make_unique<SummaryWriter>(*this));
    summary_writer_ = writers_.back().get();
    writers_.push_back(std::make_unique<CheckpointWriter>(*this, t0));
    checkpoint_writer_ = writers_.back().get();
    for (const auto& w : writers_) keeps_step_ = keeps_step_ || w->needs().step;
    if (!start_.ck)
        for (auto& w : writers_) w->begin(false);
}

}  // namespace

namespace {

// The run's stop flag for the passes that poll it (error.hpp), for as long as it runs.
class StopFlagScope {
public:
    explicit StopFlagScope(const std::atomic<bool>* flag) : previous_(stop_flag()) {
        if (flag) set_stop_flag(flag);
    }
    ~StopFlagScope() { set_stop_flag(previous_); }
    StopFlagScope(const StopFlagScope&) = delete;
    StopFlagScope& operator=(const StopFlagScope&) = delete;

private:
    const std::atomic<bool>* previous_;
};

// Refuses what cannot fit (budget.hpp): from the scene's N and phi0 before placement, or
// from the state file's particles.
void check_scene_budget(const Scene& scene, const RunOptions& options, const StapleShape& shape, int N, double L) {
    if (options.force || options.resume) return;
    const std::vector<Leg> legs = is_energy_scene(scene) ? std::vector<Leg>{} : scene_legs(scene, shape, N, L);
    check_budget(scene, estimate_run(scene, shape, N, L, legs, options.frame_budgets),
                 available_resources(scene.out_dir));
}

}  // namespace

void check_scene_budget(const Scene& scene, const RunOptions& options) {
    if (options.force || options.resume || scene.state_file) return;
    StapleShape shape = make_shape(scene.shape_spec());
    assign_particle_sizes(shape, scene.N, scene.seed);
    check_scene_budget(scene, options, shape, scene.N, shape.box_side(scene.N, scene.phi0));
}

void check_scene_budget(const Scene& scene, const RunOptions& options, const State& state) {
    check_scene_budget(scene, options, state.shape, state.size(), state.L);
}

RunSummary run_scene(const Scene& scene, RunOptions& options) {
    // The directory's lock (output_dir.hpp) is held to the end of the run, and no longer.
    struct ReleaseLock {
        DirLock& lock;
        ~ReleaseLock() { lock.release(); }
    } release_lock{options.lock};
    const StopFlagScope stop_scope(options.stop);
    check_scene_budget(scene, options);  // before placement: N and phi0 are known
    // Everything is validated before anything is written: the checkpoint, the state, the
    // stage lengths (so that no run fails after hours on bad input) or the energy stage,
    // the observables, the output directory (issue 16).
    const bool energy = is_energy_scene(scene);  // minimize, quasistatic
    StartPoint start = read_start_point(scene, options, energy);
    State state = start.ck ? start.ck->state : initial_state(scene);
    std::vector<Leg> legs = energy     ? std::vector<Leg>{}
                            : start.ck ? scene_legs(scene, start.ck->durations)
                                       : scene_legs(scene, state);
    if (!start.ck && scene.state_file) check_scene_budget(scene, options, state);
    std::optional<EnergyStage> stage;
    if (energy) stage.emplace(scene, state);
    if (scene.observables) (void)make_observables(*scene.observables, scene);
    OutputDirectory dir(scene, options);
    if (!dir.open(start)) {
        RunSummary summary;
        summary.status = "complete";
        summary.final_state = state;
        return summary;
    }
    Run run(scene, options, std::move(start), std::move(state), std::move(legs), dir, stage ? &*stage : nullptr);
    return run.run();
}

}  // namespace staples
