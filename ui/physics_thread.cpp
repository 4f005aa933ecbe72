#include "physics_thread.hpp"

#include "staples/shape.hpp"

#include "staples/error.hpp"
#include "staples/observables_angles.hpp"
#include "staples/observables_rotation.hpp"
#include "staples/placement.hpp"
#include "staples/run.hpp"
#include "staples/snapshot_builder.hpp"
#include "staples/stepper.hpp"

#include <cstdio>
#include <chrono>
#include <cmath>
#include <complex>
#include <memory>
#include <numbers>

namespace staples::ui {
namespace {

using Clock = std::chrono::steady_clock;

// The densest box the controls offer sits this fraction above the smallest box the shape
// allows (no staple may reach its own image), so that a compression to it ends.
constexpr double densest_box_margin = 1.001;
// The viewer's bidisperse disks: the diameters of the classic 1 : 1.4 mixture, half each
// (the shipped disk scenes use the same).
constexpr double bidisperse_diameters[2] = {1.0, 1.4};

// Publishing more often than the screen refreshes only costs contact passes.
constexpr auto publish_interval = std::chrono::microseconds(16000);
// The frame budget: after publishing, the physics waits this long at most for the UI to
// take the frame, so that a UI thread busy drawing gets the cores (on a 2-core machine
// the physics would otherwise take them), while the physics keeps >= 80 % of its time.
constexpr auto ui_frame_budget = std::chrono::microseconds(4000);

// A system of the viewer's system controls, placed by random sequential addition.
State placed_system(const SystemSpec& spec) {
    ShapeSpec shape;  // the viewer's shape chooser (docs/physics.md, "Other shapes")
    shape.kind = spec.shape;
    shape.A = spec.A;
    shape.drag = spec.drag;
    shape.diameters = {bidisperse_diameters[0], bidisperse_diameters[1]};
    shape.fractions = {0.5, 0.5};
    shape.rods = {{0.0, 0.0, spec.A, 0.0}, {0.0, 0.0, 0.0, spec.A}};
    return random_sequential_addition(make_shape(shape), spec.N, spec.phi0, spec.seed);
}

}  // namespace

const char* drive_name(Drive drive) {
    switch (drive) {
        case Drive::relax: return "relax";
        case Drive::compress: return "compress";
        case Drive::decompress: return "decompress";
        case Drive::shear: return "shear";
    }
    return "relax";
}

bool parse_drive(const std::string& text, Drive& out) {
    for (Drive d : {Drive::relax, Drive::compress, Drive::decompress, Drive::shear})
        if (text == drive_name(d)) {
            out = d;
            return true;
        }
    return false;
}

/// Everything only the physics thread touches. The drive is a protocol of the engine's
/// Stepper (stepper.hpp), the object `staples run` steps too: an edit replaces the
/// protocol between steps, and a compression lands exactly on its target phi.
struct PhysicsThread::Simulation {
    State state;
    std::unique_ptr<Stepper> stepper;
    Controls controls;
    bool holding = false;
    std::string error;
    long steps = 0;
    std::vector<double> orientation_counts = std::vector<double>(orientation_bins, 0.0);
    double abs_rate_sum = 0.0;
    long statistics_steps = 0;
    std::string statistics_note;
    std::vector<double> theta_before;
    // A preset's programme: its stages run as legs of the protocol, one at a time.
    std::vector<ProgrammeStage> programme;
    std::vector<Leg> programme_legs;  // a scene's programme: its legs (scene_legs), one per stage
    std::size_t stage = 0;
    long programme_id = 0;
    bool programme_done = false;

    void adopt(State new_state) {
        state = std::move(new_state);
        stepper = std::make_unique<Stepper>(state.shape, controls.stepping);
        error.clear();
        clear_statistics("new system");
        start_protocol();
    }

    // Forgets P(theta) and <|theta-dot|>; `why` is shown beside them.
    void clear_statistics(const std::string& why) {
        std::fill(orientation_counts.begin(), orientation_counts.end(), 0.0);
        abs_rate_sum = 0.0;
        statistics_steps = 0;
        char at[64];
        std::snprintf(at, sizeof at, " at t = %.6g", state.time);
        statistics_note = "statistics restarted" + std::string(at) + ": " + why;
    }

    // The largest phi the box may reach for this N (docs/physics.md: no staple may reach its own image).
    double densest_phi() const {
        return state.shape.packing_fraction(state.size(), state.shape.min_box * densest_box_margin);
    }

    // The protocol the controls name, starting at the current state: compress/decompress
    // run to the target phi and then hold; relax and shear are open-ended. In a programme
    // the first leg is the stage, ending exactly where its StageEnd says.
    void start_protocol() {
        std::vector<Leg> legs;
        const bool compressing = controls.drive == Drive::compress || controls.drive == Drive::decompress;
        const double epsilon = controls.signed_compression_rate();
        const double shear = controls.drive == Drive::shear ? controls.shear_rate : 0.0;
        double to_target = INFINITY;
        if (compressing) {
            const double phi = state.packing_fraction();
            const double target = std::min(controls.target_phi, densest_phi());
            // Rounding leaves phi a few ulps from the target it landed on: that counts as there
            // (an exact test would re-anchor forever with steps of 1e-14).
            const double reached = 1e-9 * target;
            to_target = 0.0;
            if (epsilon != 0.0 && !(epsilon > 0.0 && phi >= target - reached) &&
                !(epsilon < 0.0 && phi <= target + reached))
                to_target = compression_time(phi, target, epsilon);
        }
        if (in_programme() && stage < programme_legs.size()) {
            legs = {programme_legs[stage], Leg{}};
        } else if (in_programme()) {
            const StageEnd& end = programme[stage].end;
            double T = INFINITY;
            if (end.at_target && compressing) T = std::min(T, to_target);
            if (end.strain && shear != 0.0) T = std::min(T, *end.strain / std::abs(shear));
            if (end.duration) T = std::min(T, *end.duration);
            // A compression without an end still stops at its target (and holds).
            if (compressing) T = std::min(T, to_target);
            legs = {Leg{epsilon, shear, T}, Leg{}};
        } else if (compressing) {
            legs = {Leg{epsilon, 0.0, to_target}, Leg{}};
        } else {
            legs = {Leg{0.0, shear, INFINITY}};
        }
        stepper->set_protocol(std::move(legs), state);
        update_holding();
    }

    bool in_programme() const { return !programme.empty() && stage < programme.size(); }

    // Starts stage `k` of the programme (or relaxes after the last), between two steps.
    void start_stage(std::size_t k) {
        stage = k;
        Controls next = controls;
        if (in_programme()) {
            next = programme[k].controls;
            next.speed = controls.speed;
            next.paused = controls.paused;
        } else {
            next.drive = Drive::relax;
            programme_done = true;
        }
        apply_settings(next.stepping);
        controls = next;
        char what[96];
        if (in_programme())
            std::snprintf(what, sizeof what, "programme stage %zu of %zu (%s)", k + 1, programme.size(),
                          drive_name(controls.drive));
        else
            std::snprintf(what, sizeof what, "programme over (relax)");
        clear_statistics(what);
        start_protocol();
        // A stage already over where it starts (a target already reached) passes on at once.
        if (in_programme() && !(stepper->legs().front().duration > 0)) start_stage(k + 1);
    }

    void run_programme(const RunProgramme& p) {
        programme = p.stages;
        programme_id = p.id;
        programme_done = false;
        programme_legs.clear();
        if (p.scene) {
            try {
                programme_legs = scene_legs(*p.scene, state);
            } catch (const InputError& e) {
                error = e.what();  // a stage the viewer cannot run (minimize, quasistatic)
            }
        }
        start_stage(0);
    }

    void apply_settings(const StepperSettings& s) {
        const StepperSettings& old = stepper->settings();
        const bool changed = s.method != old.method || s.dt != old.dt || s.skin != old.skin ||
                             s.max_displacement != old.max_displacement || s.tolerance != old.tolerance ||
                             s.dt_min != old.dt_min || s.dt_max != old.dt_max;
        if (changed) stepper->set_settings(s, state);
    }

    void update_holding() {
        holding = (controls.drive == Drive::compress || controls.drive == Drive::decompress) && stepper->leg() == 1;
    }

    void set_controls(const Controls& next) {
        const bool drive_changed = next.drive != controls.drive || next.shear_rate != controls.shear_rate ||
                                   next.signed_compression_rate() != controls.signed_compression_rate() ||
                                   next.target_phi != controls.target_phi;
        apply_settings(next.stepping);
        controls = next;
        if (!controls.paused) error.clear();
        // An edit by hand ends a programme: the drive is the user's now, open-ended.
        if (in_programme()) {
            programme.clear();
            programme_done = true;
            clear_statistics("programme stopped by an edit");
            start_protocol();
        } else if (drive_changed) {
            clear_statistics("protocol or rate changed");
            start_protocol();
        }
    }

    // One step of the protocol; returns the simulated time it took.
    double step() {
        theta_before = state.theta;
        const StepInfo info = stepper->step(state);
        const double h = info.h;
        ++steps;
        if (h > 0.0) {
            for (int i = 0; i < state.size(); ++i)
                abs_rate_sum += std::abs(state.theta[i] - theta_before[i]) / h / state.size();
            add_angle_counts(state.theta, orientation_counts);  // p_theta's binning
            ++statistics_steps;
        }
        if (info.leg_end && in_programme() && info.leg == 0) {
            // The stage's leg ended exactly: the next stage starts before the next step.
            start_stage(stage + 1);
        } else if (info.leg_end) {
            // At the target phi: the rate is now zero, so the statistics start again.
            stepper->begin_leg(state);
            update_holding();
            clear_statistics("target phi reached");
        }
        return h;
    }
};

PhysicsThread::PhysicsThread(const Controls& controls, const SystemSpec& system)
    : initial_controls_(controls), initial_system_(system) {
    thread_ = std::thread([this] { run(); });
}

PhysicsThread::~PhysicsThread() {
    {
        std::lock_guard lock(edit_mutex_);
        stopping_ = true;
    }
    edit_signal_.notify_all();
    thread_.join();
}

void PhysicsThread::push(Edit edit) {
    {
        std::lock_guard lock(edit_mutex_);
        edits_.push_back(std::move(edit));
    }
    edit_signal_.notify_all();
}

bool PhysicsThread::latest(ViewFrame& out) {
    std::lock_guard lock(frame_mutex_);
    if (frame_.serial == out.serial) return false;
    out = frame_;
    taken_serial_ = frame_.serial;
    taken_signal_.notify_all();
    return true;
}

void PhysicsThread::drain_samples(std::vector<Sample>& out) {
    std::lock_guard lock(frame_mutex_);
    out.insert(out.end(), samples_.begin(), samples_.end());
    samples_.clear();
}

void PhysicsThread::run() {
    Simulation sim;
    sim.controls = initial_controls_;
    try {
        sim.adopt(placed_system(initial_system_));
    } catch (const std::exception& e) {
        sim.error = e.what();
    }
    if (!sim.stepper) sim.adopt(random_sequential_addition(StapleShape::make(4.0, DragModel::thin_rod), 1, 0.05, 1));

    long serial = 0;
    long rate_steps = 0;
    double steps_per_second = 0.0;
    auto rate_start = Clock::now();
    auto publish = [&]() {
        ViewFrame next;
        next.serial = ++serial;
        const ContactReport report = sim.stepper->forces().report(sim.state.position, sim.state.theta, sim.state.box());
        const Flow& flow = sim.stepper->flow();
        next.snapshot = make_snapshot(sim.state, &report, flow.shear_rate, flow.compression_rate);
        next.force = report.forces.force;
        next.torque = report.forces.torque;
        next.shape = sim.state.shape;
        next.controls = sim.controls;
        next.programme_id = sim.programme_id;
        next.programme_stage = sim.stage;
        next.programme_done = sim.programme_done;
        next.holding = sim.holding;
        next.steps = sim.steps;
        next.neighbour_rebuilds = sim.stepper->forces().rebuilds();
        next.dt = sim.stepper->current_dt();
        next.error = sim.error;
        next.orientation_counts = sim.orientation_counts;
        next.mean_abs_rotation_rate = sim.statistics_steps ? sim.abs_rate_sum / sim.statistics_steps : 0.0;
        next.statistics_steps = sim.statistics_steps;
        next.statistics_note = sim.statistics_note;
        const auto now = Clock::now();
        const double window = std::chrono::duration<double>(now - rate_start).count();
        if (window > 0.5) {
            steps_per_second = (sim.steps - rate_steps) / window;
            rate_steps = sim.steps;
            rate_start = now;
        }
        next.steps_per_second = steps_per_second;

        Sample sample;
        sample.time = sim.state.time;
        sample.strain = sim.state.strain;
        sample.packing_fraction = sim.state.packing_fraction();
        sample.pressure = report.pressure();
        sample.mean_contact_number = report.mean_contact_number();
        // S_2 and omega-bar / gamma-dot as [observables] computes them (order, omega).
        sample.nematic_order = order_parameter(sim.state.theta, 2).S;
        if (flow.shear_rate != 0.0 && !next.snapshot.angular_velocity.empty()) {
            const RotationSample r = rotation_sample(sim.state, report.forces, next.snapshot.angular_velocity);
            sample.rotation_ratio = std::abs(r.mean_rate / flow.shear_rate);
        }
        std::lock_guard lock(frame_mutex_);
        frame_ = std::move(next);
        samples_.push_back(sample);
    };
    publish();

    long step_requests = 0;
    double time_budget = 0.0;
    auto last_wall = Clock::now();
    std::deque<Edit> edits;
    while (true) {
        {
            std::unique_lock lock(edit_mutex_);
            const bool idle = sim.controls.paused && step_requests == 0;
            if (idle)
                edit_signal_.wait(lock, [&] { return stopping_ || !edits_.empty(); });
            else if (sim.controls.speed > 0.0 && time_budget < sim.stepper->current_dt())
                edit_signal_.wait_for(lock, std::chrono::milliseconds(2), [&] { return stopping_ || !edits_.empty(); });
            if (stopping_) return;
            edits.swap(edits_);
        }
        const bool edited = !edits.empty();
        apply_edits(sim, edits, step_requests);
        const bool stepped = advance(sim, step_requests, time_budget, last_wall);
        if (stepped || edited || !sim.error.empty()) publish();
        if (stepped && !sim.controls.paused) {
            std::unique_lock lock(frame_mutex_);
            taken_signal_.wait_for(lock, ui_frame_budget, [&] { return taken_serial_ == serial; });
        }
    }
}

void PhysicsThread::apply_edits(Simulation& sim, std::deque<Edit>& edits, long& step_requests) {
    for (Edit& edit : edits) {
        if (auto* set = std::get_if<SetControls>(&edit))
            sim.set_controls(set->controls);
        else if (auto* run = std::get_if<RunProgramme>(&edit))
            sim.run_programme(*run);
        else if (auto* pace = std::get_if<SetPace>(&edit)) {
            sim.controls.speed = pace->speed;
            sim.controls.paused = pace->paused;
            if (!pace->paused) sim.error.clear();
        } else if (std::holds_alternative<StepOnce>(edit))
            ++step_requests;
        else if (auto* reset = std::get_if<ResetSystem>(&edit)) {
            try {
                sim.adopt(placed_system(reset->system));
            } catch (const std::exception& e) {
                sim.error = e.what();
            }
        } else if (auto* load = std::get_if<LoadScene>(&edit)) {
            try {
                // The scene's integration: its method (heun_adaptive too), skin and guard.
                sim.controls.stepping = StepperSettings::of(load->scene);
                sim.adopt(initial_state(load->scene));
            } catch (const std::exception& e) {
                sim.error = e.what();
            }
        } else if (std::holds_alternative<ClearStatistics>(edit))
            sim.clear_statistics("cleared by hand");
    }
    edits.clear();
}

bool PhysicsThread::advance(Simulation& sim, long& step_requests, double& time_budget, Clock::time_point& last_wall) {
    const auto start = Clock::now();
    if (sim.controls.speed > 0.0) {
        // Simulated time follows the wall clock; a budget cap keeps a slow step from snowballing.
        time_budget += sim.controls.speed * std::chrono::duration<double>(start - last_wall).count();
        time_budget = std::min(time_budget, sim.controls.speed * 0.1 + sim.stepper->current_dt());
    }
    last_wall = start;
    bool stepped = false;
    try {
        if (sim.controls.paused) {
            time_budget = 0.0;
            for (; step_requests > 0; --step_requests) {
                sim.step();
                stepped = true;
            }
        } else {
            step_requests = 0;
            while (Clock::now() - start < publish_interval) {
                if (sim.controls.speed > 0.0 && time_budget < sim.stepper->current_dt()) break;
                const double h = sim.step();
                if (sim.controls.speed > 0.0) time_budget -= h;
                stepped = true;
            }
        }
    } catch (const SimulationError& e) {
        sim.error = e.what();
        sim.controls.paused = true;
        step_requests = 0;
    }
    return stepped;
}

}  // namespace staples::ui
