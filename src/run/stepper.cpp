#include "stepper.hpp"

#include "error.hpp"

#include <algorithm>
#include <string>
#include <sstream>

namespace staples {
namespace {

// Stage length in time, checked before the simulation starts.
double stage_duration(const Scene& scene, const Stage& stage, int index, double phi_now, double L_now,
                      const StapleShape& shape) {
    const std::string key = "stage." + std::to_string(index);
    auto fail = [&](const std::string& sub, const std::string& msg) {
        throw InputError(located(scene.origin(key + "." + sub),
                                 scene.origin(key + "." + sub) == scene.file ? stage.line : 0, key + "." + sub, msg));
    };
    double T = 0.0;
    if (stage.duration)
        T = *stage.duration;
    else if (stage.strain)
        T = *stage.strain / std::abs(stage.rate);
    else if (stage.until_phi) {
        T = compression_time(phi_now, *stage.until_phi, stage.rate);
        if (T < 0) {
            std::ostringstream msg;
            msg << "rate " << stage.rate << " moves phi away from until_phi = " << *stage.until_phi << " (phi is "
                << phi_now << " when the stage starts)";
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

Leg leg_of(const Stage& st, double duration) {
    return Leg{st.protocol == Protocol::compress ? st.rate : 0.0, st.protocol == Protocol::shear ? st.rate : 0.0,
               duration};
}

}  // namespace

double compression_time(double phi_from, double phi_to, double epsilon) {
    return std::log(phi_to / phi_from) / (2.0 * epsilon);
}

std::vector<Leg> scene_legs(const Scene& scene, const State& start) {
    return scene_legs(scene, start.shape, start.size(), start.L);
}

std::vector<Leg> scene_legs(const Scene& scene, const StapleShape& shape, int N, double L_start) {
    std::vector<Leg> legs;
    double L = L_start, phi = shape.packing_fraction(N, L);
    for (std::size_t k = 0; k < scene.stages.size(); ++k) {
        const Stage& st = scene.stages[k];
        if (st.protocol == Protocol::minimize || st.protocol == Protocol::quasistatic) {
            const std::string key = "stage." + std::to_string(k) + ".protocol";
            throw InputError(located(scene.origin(key), scene.origin(key) == scene.file ? st.line : 0, key,
                                     "a minimize or quasistatic stage is no time integration: `staples run` runs it"));
        }
        const double T = stage_duration(scene, st, static_cast<int>(k), phi, L, shape);
        legs.push_back(leg_of(st, T));
        if (st.protocol == Protocol::compress) {
            L *= std::exp(-st.rate * T);
            phi = shape.packing_fraction(N, L);
        }
    }
    return legs;
}

std::vector<Leg> scene_legs(const Scene& scene, const std::vector<double>& durations) {
    std::vector<Leg> legs;
    for (std::size_t k = 0; k < scene.stages.size() && k < durations.size(); ++k)
        legs.push_back(leg_of(scene.stages[k], durations[k]));
    return legs;
}

StepperSettings StepperSettings::of(const Scene& scene) {
    StepperSettings s;
    s.method = scene.method;
    s.dt = scene.dt;
    s.skin = scene.skin;
    s.max_displacement = scene.max_displacement;
    s.tolerance = scene.tolerance;
    s.dt_min = scene.dt_min;
    s.dt_max = scene.dt_max;
    return s;
}

Stepper::Stepper(const StapleShape& shape, const StepperSettings& settings)
    : shape_(shape),
      settings_(settings),
      forces_(std::make_unique<ForceField>(shape, settings.skin)),
      integrator_(std::make_unique<Integrator>(settings.method, *forces_, StepGuard{settings.max_displacement})),
      h_adaptive_(settings.dt) {}

void Stepper::anchor(const State& state, double duration) {
    const Leg& leg = legs_[leg_];
    flow_ = Flow{};
    flow_.compression_rate = leg.compression_rate;
    flow_.shear_rate = leg.shear_rate;
    flow_.t0 = state.time;
    flow_.L0 = state.L;
    flow_.strain0 = state.strain;
    t_end_ = flow_.t0 + duration;
    leg_steps_ = 0;
}

void Stepper::set_protocol(std::vector<Leg> legs, const State& state, std::size_t first) {
    legs_ = std::move(legs);
    leg_ = first;
    leg_started_ = false;
    leg_steps_ = 0;
    start_leg(state);
}

void Stepper::resume(std::vector<Leg> legs, std::size_t leg, long long steps, const Flow& flow) {
    legs_ = std::move(legs);
    leg_ = leg;
    leg_started_ = false;
    leg_steps_ = 0;
    if (leg_ < legs_.size() && steps > 0) {
        flow_ = flow;
        flow_.compression_rate = legs_[leg_].compression_rate;
        flow_.shear_rate = legs_[leg_].shear_rate;
        t_end_ = flow_.t0 + legs_[leg_].duration;
        leg_steps_ = steps;
        leg_started_ = true;
    }
}

// Skips legs of no length; anchors the first one left at the state.
void Stepper::start_leg(const State& state) {
    if (leg_started_) return;
    while (leg_ < legs_.size() && !(legs_[leg_].duration > 0)) ++leg_;
    if (leg_ >= legs_.size()) return;
    anchor(state, legs_[leg_].duration);
    leg_started_ = true;
}

void Stepper::set_settings(const StepperSettings& settings, const State& state) {
    const bool rebuild = settings.skin != settings_.skin;
    const bool reintegrate =
        rebuild || settings.method != settings_.method || settings.max_displacement != settings_.max_displacement;
    if (settings.method != settings_.method || settings.dt != settings_.dt) h_adaptive_ = settings.dt;
    settings_ = settings;
    if (rebuild) forces_ = std::make_unique<ForceField>(shape_, settings_.skin);
    if (reintegrate)
        integrator_ = std::make_unique<Integrator>(settings_.method, *forces_, StepGuard{settings_.max_displacement});
    if (leg_started_ && leg_ < legs_.size()) {
        const double left = t_end_ - state.time;
        anchor(state, left);
    }
}

double Stepper::adaptive_step(State& state, double event, long& rejected, bool& last) {
    const AdaptiveControl control{settings_.tolerance, settings_.dt_min, settings_.dt_max, settings_.skin};
    double h = std::min(h_adaptive_, control.dt_max);
    bool truncated = false;
    if (state.time + h >= event - 1e-9 * h) {
        h = event - state.time;
        truncated = true;
    }
    for (;;) {
        const double t_next = truncated ? event : state.time + h;
        const AdaptiveAttempt a = integrator_->attempt(state, flow_, h, t_next, control);
        if (a.accepted) {
            // PI controller (Gustafsson) on the error of an order-2 pair.
            const double err = std::max(a.error, 1e-10);
            double factor = 0.9 * std::pow(err, -0.35) * std::pow(previous_error_, 0.2);
            factor = std::clamp(factor, 0.2, 5.0);
            previous_error_ = err;
            h_adaptive_ = truncated ? std::max(h * factor, h_adaptive_) : h * factor;
            h_adaptive_ = std::clamp(std::min(h_adaptive_, a.h_skin), control.dt_min, control.dt_max);
            last = t_next == t_end_;
            return h;
        }
        ++rejected;
        const double factor = std::isfinite(a.error) ? std::max(0.2, 0.9 * std::pow(a.error, -0.5)) : 0.2;
        h = std::min(h * factor, 0.9 * a.h_skin);
        truncated = false;
        if (!(h >= control.dt_min)) {
            std::ostringstream msg;
            msg << "heun_adaptive needs a step below dt_min = " << control.dt_min << " at t = " << state.time
                << " (tolerance " << control.tolerance << ")";
            throw SimulationError(msg.str());
        }
    }
}

StepInfo Stepper::step(State& state, double event) {
    start_leg(state);
    if (finished()) throw SimulationError("the protocol is over: no step to take");
    StepInfo info;
    info.leg = leg_;
    bool last = false;
    const long long n = leg_steps_ + 1;
    if (adaptive()) {
        info.h = adaptive_step(state, std::min(t_end_, event), info.rejected, last);
    } else {
        // The last step is shortened (or a sliver merged) so that the leg ends exactly.
        const double dt = settings_.dt;
        double t_next = flow_.t0 + static_cast<double>(n) * dt;
        if (t_next >= t_end_ - 1e-9 * dt) {
            t_next = t_end_;
            last = true;
        }
        info.h = t_next - state.time;
        integrator_->step(state, flow_, info.h, t_next);
    }
    leg_steps_ = n;
    info.step = n;
    info.leg_end = last;
    if (last) {
        ++leg_;
        leg_started_ = false;
        leg_steps_ = 0;
    }
    return info;
}

}  // namespace staples
