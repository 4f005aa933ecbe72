#include "session.hpp"

#include "staples/error.hpp"
#include "staples/io.hpp"
#include "staples/observables_angles.hpp"
#include "staples/run.hpp"
#include "staples/snapshot_builder.hpp"
#include "staples/team.hpp"

#include "web_presets.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>

namespace staples::web {
namespace {

using Clock = std::chrono::steady_clock;

std::string toml_text(const toml::table& table) {
    std::ostringstream out;
    out << table << "\n";
    return out.str();
}

// The stages the page can integrate; a minimize or quasistatic stage is `staples run`'s.
void check_stages(const Scene& scene) {
    for (const Stage& stage : scene.stages)
        if (stage.protocol == Protocol::minimize || stage.protocol == Protocol::quasistatic)
            throw InputError(scene.file +
                             ": stage: the page runs relax, compress and shear stages; `staples run` runs "
                             "minimize and quasistatic");
    if (scene.state_file) throw InputError(scene.file + ": system.state: the page has no files; give N, phi0 and seed");
}

}  // namespace

const std::vector<PresetText>& presets() {
    static const std::vector<PresetText> list(std::begin(web_preset_texts), std::end(web_preset_texts));
    return list;
}

Session::Session() {
    set_threads(1);
    const std::string message = load_scene(presets().front().text, presets().front().file);
    if (!message.empty()) throw InputError(message);
}

void Session::adopt(Scene scene, State state) {
    std::vector<Leg> legs = scene_legs(scene, state);
    auto stepper = std::make_unique<Stepper>(state.shape, StepperSettings::of(scene));
    scene_legs_ = legs.size();
    legs.push_back(Leg{});  // then an open-ended relaxation
    stepper->set_protocol(std::move(legs), state);
    stepper_ = std::move(stepper);
    scene_ = std::move(scene);
    state_ = std::move(state);
    error_.clear();
    clear_statistics();
}

std::string Session::load_scene(const std::string& text, const std::string& name) {
    try {
        Scene scene = parse_scene(text, name, ".");
        check_stages(scene);
        State state = initial_state(scene);
        adopt(std::move(scene), std::move(state));
        steps_ = 0;
        return "";
    } catch (const std::exception& e) {
        return e.what();
    }
}

std::string Session::reset(const std::vector<std::string>& overrides) {
    try {
        Scene scene = parse_scene(toml_text(scene_.as_run), scene_.file, scene_.dir, overrides);
        check_stages(scene);
        State state = initial_state(scene);
        adopt(std::move(scene), std::move(state));
        steps_ = 0;
        return "";
    } catch (const std::exception& e) {
        return e.what();
    }
}

std::string Session::set_drive(const std::string& drive, const std::string& rate, const std::string& target_phi) {
    try {
        if (std::find(drive_names().begin(), drive_names().end(), drive) == drive_names().end())
            throw InputError("drive: unknown drive " + drive + "; expected relax, compress, decompress or shear");
        toml::table table = scene_.as_run;
        table.erase("stage");
        std::vector<std::string> overrides;
        const bool compressing = drive == "compress" || drive == "decompress";
        overrides.push_back(std::string("stage.0.protocol=") + (compressing ? "compress" : drive));
        if (compressing) {
            overrides.push_back("stage.0.rate=" + rate);
            overrides.push_back("stage.0.until_phi=" + target_phi);
        } else if (drive == "shear") {
            overrides.push_back("stage.0.rate=" + rate);
            overrides.push_back("stage.0.strain=1000.0");  // on until the drive is changed
        } else {
            overrides.push_back("stage.0.duration=100.0");
        }
        Scene scene = parse_scene(toml_text(table), scene_.file, scene_.dir, overrides);
        if (drive == "decompress") {
            // The field holds |epsilon|; a decompression is a compression at -|epsilon|.
            Stage& stage = scene.stages.front();
            stage.rate = -std::abs(stage.rate);
            if (auto* stages = scene.as_run["stage"].as_array())
                if (auto* first = stages->empty() ? nullptr : (*stages)[0].as_table())
                    first->insert_or_assign("rate", stage.rate);
        }
        std::vector<Leg> legs = scene_legs(scene, state_);
        scene_legs_ = legs.size();
        legs.push_back(Leg{});
        stepper_->set_protocol(std::move(legs), state_);
        scene_ = std::move(scene);
        error_.clear();
        clear_statistics();
        return "";
    } catch (const std::exception& e) {
        return e.what();
    }
}

void Session::clear_statistics() {
    std::fill(orientation_counts_.begin(), orientation_counts_.end(), 0.0);
    abs_rate_sum_ = 0.0;
    statistics_steps_ = 0;
}

long Session::advance(double budget_ms, long max_steps, double max_time) {
    return advance_until(budget_ms, max_steps, max_time, false);
}

long Session::advance_until(double budget_ms, long max_steps, double max_time, bool stages_end) {
    if (!error_.empty()) return 0;
    const auto start = Clock::now();
    const double t0 = state_.time;
    const auto budget = std::chrono::duration<double, std::milli>(budget_ms);
    std::vector<double> theta_before;
    long n = 0;
    while (n < max_steps && !(stages_end && stages_done())) {
        if (max_time > 0.0 && state_.time - t0 + stepper_->current_dt() > max_time) break;
        const std::size_t leg = stepper_->leg();
        theta_before = state_.theta;
        StepInfo info;
        try {
            info = stepper_->step(state_);
        } catch (const SimulationError& e) {
            error_ = e.what();
            break;
        }
        ++n;
        ++steps_;
        if (stepper_->leg() != leg)
            clear_statistics();  // a new stage or the target reached
        else if (info.h > 0.0) {
            for (int i = 0; i < state_.size(); ++i)
                abs_rate_sum_ += std::abs(state_.theta[i] - theta_before[i]) / info.h / state_.size();
            add_angle_counts(state_.theta, orientation_counts_);  // P(theta)'s binning
            ++statistics_steps_;
        }
        if (Clock::now() - start >= budget) break;
    }
    return n;
}

long Session::run_stages(long max_steps) { return advance_until(1e12, max_steps, 0.0, true); }

bool Session::stages_done() const { return stepper_->leg() >= scene_legs_; }

std::string Session::drive() const {
    if (stages_done()) return "relax";
    const Leg& leg = stepper_->legs()[stepper_->leg()];
    if (leg.shear_rate != 0.0) return "shear";
    if (leg.compression_rate > 0.0) return "compress";
    if (leg.compression_rate < 0.0) return "decompress";
    return "relax";
}

Snapshot Session::snapshot() {
    const ContactReport report = stepper_->forces().report(state_.position, state_.theta, state_.box());
    const Flow& flow = stepper_->flow();
    return make_snapshot(state_, &report, flow.shear_rate, flow.compression_rate);
}

Sample Session::sample(const Snapshot& s) const {
    Sample out;
    out.time = s.time;
    out.strain = s.strain;
    out.packing_fraction = s.packing_fraction;
    out.pressure = s.pressure;
    out.mean_contact_number = s.mean_contact_number;
    if (s.shear_rate != 0.0 && !s.angular_velocity.empty()) {
        double mean_rate = 0.0;
        for (double w : s.angular_velocity) mean_rate += w;
        mean_rate /= double(s.angular_velocity.size());
        out.rotation_ratio = std::abs(mean_rate / s.shear_rate);
    }
    return out;
}

std::vector<double> Session::orientation_density() const {
    double total = 0.0;
    for (double c : orientation_counts_) total += c;
    std::vector<double> density(orientation_bins, 0.0);
    const double bin_width = 2.0 * std::numbers::pi / orientation_bins;
    if (total > 0.0)
        for (int k = 0; k < orientation_bins; ++k) density[k] = orientation_counts_[k] / (total * bin_width);
    return density;
}

double Session::mean_abs_rotation_ratio() const {
    const double gamma_dot = std::abs(stepper_->flow().shear_rate);
    if (statistics_steps_ == 0 || gamma_dot == 0.0) return 0.0;
    return abs_rate_sum_ / statistics_steps_ / gamma_dot;
}

std::string Session::state_xyz() const { return format_frame(state_); }

std::string Session::scene_toml() const {
    std::ostringstream out;
    out << "# Saved from the Staples web page at t = " << state_.time << " (step " << steps_
        << "); `staples run` runs it.\n"
        << "# It holds the settings; the state of the page is in the .xyz saved beside it: to start from\n"
        << "# that state instead, put `state = \"<that file>.xyz\"` in [system] in place of N, phi0 and seed.\n";
    out << toml_text(scene_.as_run);
    const std::string text = out.str();
    parse_scene(text, scene_.file, ".");  // what `staples run` would refuse fails here
    return text;
}

}  // namespace staples::web
