#include "energy_run.hpp"

#include "error.hpp"
#include "io.hpp"
#include "run_writers.hpp"

#include <cmath>
#include <sstream>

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

nlohmann::json trial_json(const QuasistaticTrial& t, int N, int dof) {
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

nlohmann::json fire_json(const FireSettings& f) {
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

// measurements.csv's rows, at the instants that carry a minimised state; unjammed.xyz at the end.
class EnergyRows final : public Writer {
public:
    EnergyRows(const EnergyStage& stage, OutputSet& outputs)
        : Writer(Trigger::any_of({Trigger::at_start(), Trigger::at_leg_end()})),
          stage_(stage),
          outputs_(outputs),
          path_(stage.scene_.out_dir / "measurements.csv") {}
    std::string name() const override { return "measurements"; }
    void begin(bool) override { write_file_atomic(outputs_, path_, header); }
    void write(const Instant& in) override {
        if (!in.trial) return;
        append_file(path_, row(*in.trial, in.state.L, in.moment.start ? "start" : to_string(in.trial->fire.stop)));
    }
    void finish(const Instant&) override {
        if (stage_.unjammed_) write_state(outputs_, stage_.scene_.out_dir / "unjammed.xyz", *stage_.unjammed_);
    }

private:
    const EnergyStage& stage_;
    OutputSet& outputs_;
    fs::path path_;
};

// The progress lines of an energy run: one per minimised state.
class EnergyProgress final : public Writer {
public:
    EnergyProgress(const EnergyStage& stage, bool on, std::FILE* out)
        : Writer(on ? Trigger::at_leg_end() : Trigger::never()), stage_(stage), on_(on), out_(out) {}
    std::string name() const override { return "progress"; }
    void begin(bool) override {
        if (!on_) return;
        const Scene& scene = stage_.scene_;
        std::fprintf(out_, "staples: started %s -> %s: %s of %d particles from phi = %.6g\n", scene.file.c_str(),
                     scene.out_dir.string().c_str(), stage_.quasistatic_ ? "quasistatic jamming" : "minimisation",
                     stage_.start_n_, stage_.start_phi_);
    }
    void write(const Instant& in) override {
        if (!in.trial || in.moment.start) return;
        const QuasistaticTrial& t = *in.trial;
        if (!stage_.quasistatic_)
            std::fprintf(out_, "staples: minimised: E/N = %.6g, residual %.3g, %ld iterations (%s)\n", t.energy,
                         t.fire.residual, t.fire.iterations, to_string(t.fire.stop).c_str());
        else
            std::fprintf(out_,
                         "staples: trial %d: phi = %.8f %s, E/N = %.4g, p = %.4g, <z> = %.4g (%.4g without %d "
                         "rattlers), %ld iterations (%s)\n",
                         t.index, t.phi, t.jammed ? "jammed  " : "unjammed", t.energy, t.pressure, t.z,
                         t.rattlers.mean_contact_number(), t.rattlers.rattlers, t.fire.iterations,
                         to_string(t.fire.stop).c_str());
    }
    void finish(const Instant&) override {
        if (!on_ || !stage_.search_) return;
        const QuasistaticResult& q = *stage_.search_;
        if (q.found)
            std::fprintf(out_, "staples: phi_J = %.8f (unjammed at %.8f), <z> = %.5g without %d rattlers\n",
                         q.phi_jamming(), q.below_jamming->phi, q.at_jamming->rattlers.mean_contact_number(),
                         q.at_jamming->rattlers.rattlers);
        else
            std::fprintf(out_, "staples: no jamming point: %s\n", q.message.c_str());
    }

private:
    const EnergyStage& stage_;
    bool on_;
    std::FILE* out_;
};

EnergyStage::EnergyStage(const Scene& scene, const State& state)
    : scene_(scene), start_n_(state.size()), start_phi_(state.packing_fraction()) {
    const Stage& stage = scene.stages.at(0);
    quasistatic_ = stage.protocol == Protocol::quasistatic;
    if (state.size() == 0) throw InputError(located(scene.file, 0, "system", "no particles to minimise"));
    dof_ = stage.dof.value_or(degrees_of_freedom(state.shape));
    qs_.phi_step = stage.phi_step.value_or(qs_.phi_step);
    qs_.phi_tolerance = stage.phi_tolerance.value_or(qs_.phi_tolerance);
    qs_.phi_max = stage.until_phi.value_or(qs_.phi_max);
    qs_.dof = dof_;
    if (quasistatic_ && qs_.phi_tolerance > qs_.phi_step)
        throw InputError(located(scene.origin("stage.0.phi_tolerance"), stage.line, "stage.0.phi_tolerance",
                                 "must not exceed phi_step (" + num(qs_.phi_step) + ")"));
}

std::unique_ptr<Writer> EnergyStage::make_rows(OutputSet& outputs) const {
    return std::make_unique<EnergyRows>(*this, outputs);
}

std::unique_ptr<Writer> EnergyStage::make_progress(bool on, std::FILE* out) const {
    return std::make_unique<EnergyProgress>(*this, on, out);
}

void EnergyStage::run(State& state, ForceField& forces, const std::atomic<bool>* stop, const Emit& emit) {
    const FireSettings& fire = scene_.minimizer;
    if (!quasistatic_) {
        // Row 0: the state as given; row 1: minimised.
        QuasistaticTrial start;
        {
            const ContactReport rep = forces.report(state.position, state.theta, state.box());
            start = measure_state(state, rep, fire.energy_tolerance, dof_);
            start.fire.residual = force_residual(rep.forces.force, rep.forces.torque, rotation_length(state.shape));
            start.phi_lo = start.phi_hi = NAN;
        }
        emit(start, state, true);
        QuasistaticTrial t = minimise_and_measure(state, forces, fire, dof_, stop);
        t.index = 1;
        t.phi_lo = t.phi_hi = NAN;
        emit(t, state, false);
        iterations_ = t.fire.iterations;
        interrupted_ = t.fire.stop == FireStop::interrupted;
        result_["start"] = trial_json(start, state.size(), dof_);
        result_["minimized"] = trial_json(t, state.size(), dof_);
        return;
    }
    auto on_trial = [&](const QuasistaticTrial& t, const State& s) { emit(t, s, false); };
    QuasistaticResult q = quasistatic_jamming(state, forces, fire, qs_, on_trial, stop);
    iterations_ = q.iterations;
    interrupted_ = q.interrupted;
    nlohmann::json jam;
    jam["found"] = q.found;
    if (!q.found) jam["message"] = q.message;
    jam["phi_step"] = qs_.phi_step;
    jam["phi_tolerance"] = qs_.phi_tolerance;
    jam["until_phi"] = qs_.phi_max;
    jam["dof"] = dof_;
    jam["trials"] = q.trials.size();
    if (q.found) {
        jam["phi_J"] = q.phi_jamming();
        jam["phi_unjammed"] = q.below_jamming->phi;
        jam["at_jamming"] = trial_json(*q.at_jamming, state.size(), dof_);
        jam["below_jamming"] = trial_json(*q.below_jamming, state.size(), dof_);
        state = *q.jammed;
        unjammed_ = q.unjammed;
    } else if (!q.trials.empty()) {
        jam["last"] = trial_json(q.trials.back(), state.size(), dof_);
    }
    result_["jamming"] = jam;
    search_ = std::move(q);
}

void EnergyStage::describe(nlohmann::json& j) const {
    j["protocol"] = quasistatic_ ? "quasistatic" : "minimize";
    j["minimizer"] = fire_json(scene_.minimizer);
    for (auto& [key, value] : result_.items()) j[key] = value;
}

}  // namespace staples
