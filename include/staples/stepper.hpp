#pragma once
/// \file stepper.hpp
/// The one object that advances a simulation through a protocol: `staples run`
/// (run.cpp), the viewer's physics thread and the tests all step through it.
///
/// A protocol is a sequence of legs, each a background flow (compression rate epsilon,
/// shear rate gamma-dot) held for a duration (infinite: until the protocol is edited).
/// Every leg is anchored at the state it starts from (integrator.hpp's Flow). The stepper
/// lands exactly on every leg's end, and heun_adaptive also on the event time the caller
/// names (the next measurement or trajectory time); fixed steps keep t = t0 + n dt exact
/// within a leg. heun_adaptive's PI controller and the step guard live here and nowhere
/// else.

#include "forces.hpp"
#include "integrator.hpp"
#include "scene.hpp"
#include "state.hpp"

#include <cmath>
#include <cstddef>
#include <memory>
#include <vector>

namespace staples {

/// How a protocol is integrated (the [integrator] and [neighbours] tables of a scene).
struct StepperSettings {
    Method method = Method::heun;   ///< euler, heun, rk4 or heun_adaptive
    double dt = 0.02;               ///< the fixed step, or heun_adaptive's first step
    double skin = 0.5;              ///< neighbour-list skin
    double max_displacement = 1.0;  ///< the step guard
    double tolerance = 1e-4;        ///< heun_adaptive
    double dt_min = 1e-9;           ///< heun_adaptive
    double dt_max = 1.0;            ///< heun_adaptive

    /// The settings a scene names.
    static StepperSettings of(const Scene& scene);
};

/// One leg of a protocol.
struct Leg {
    double compression_rate = 0.0;  ///< epsilon (negative: decompression)
    double shear_rate = 0.0;        ///< gamma-dot
    double duration = INFINITY;     ///< 0 or less: skipped; infinite: open-ended
};

/// A scene's [[stage]] tables as legs, each stage's length in time computed from the
/// state it starts from (until_phi, strain or duration); throws InputError naming the
/// stage for one that cannot end (a rate away from until_phi, a box below its smallest
/// side, a length past 1e15).
std::vector<Leg> scene_legs(const Scene& scene, const State& start);
/// The same from N particles of `shape` in a box of side L (before they are placed).
std::vector<Leg> scene_legs(const Scene& scene, const StapleShape& shape, int N, double L);
/// The same with the lengths known (a checkpoint's).
std::vector<Leg> scene_legs(const Scene& scene, const std::vector<double>& durations);

/// The time a compression at rate `epsilon` (phi grows as e^{2 epsilon t}) takes from
/// phi_from to phi_to: ln(phi_to / phi_from) / (2 epsilon), negative when the rate moves
/// phi away from phi_to. The length of a compress stage with until_phi (scene_legs) and
/// of the viewer's compression to its target.
double compression_time(double phi_from, double phi_to, double epsilon);

/// What one step did.
struct StepInfo {
    double h = 0.0;        ///< the step taken
    bool leg_end = false;  ///< it landed on the end of its leg
    std::size_t leg = 0;   ///< the leg it belongs to
    long long step = 0;    ///< its number within the leg (1, 2, ...)
    long rejected = 0;     ///< heun_adaptive attempts rejected before it
};

/// Advances a state through a protocol.
class Stepper {
public:
    /// A stepper for particles of `shape`, with no protocol yet.
    Stepper(const StapleShape& shape, const StepperSettings& settings);

    /// Replaces the protocol; leg `first` starts at `state` (legs before it count as done).
    void set_protocol(std::vector<Leg> legs, const State& state, std::size_t first = 0);
    /// Continues a protocol inside leg `leg` after `steps` of its steps, with the flow
    /// anchored as it was when that leg began (a resumed run, checkpoint.hpp).
    void resume(std::vector<Leg> legs, std::size_t leg, long long steps, const Flow& flow);

    /// One step (throws SimulationError and keeps the state on failure). Starts the next
    /// leg of non-zero length first when the current one is over. heun_adaptive lands on
    /// min(leg end, event); fixed steps land on the leg end only.
    StepInfo step(State& state, double event = INFINITY);

    /// Starts the next leg of non-zero length at `state` when the current one is over
    /// (step() does so itself; this makes flow() the new leg's at once).
    void begin_leg(const State& state) { start_leg(state); }

    /// True when every leg is done (an open-ended leg never is).
    bool finished() const { return leg_ >= legs_.size(); }
    /// The leg the next step belongs to (legs().size() when finished); steps of it done.
    std::size_t leg() const { return leg_; }
    /// Steps done of the current leg.
    long long leg_steps() const { return leg_steps_; }
    /// The protocol's legs.
    const std::vector<Leg>& legs() const { return legs_; }
    /// The flow of the current leg, anchored where it began.
    const Flow& flow() const { return flow_; }
    /// The time the current leg ends (infinite when open-ended).
    double leg_end() const { return t_end_; }

    /// The step the integrator takes now: dt, or heun_adaptive's controller step.
    double current_dt() const { return adaptive() ? h_adaptive_ : settings_.dt; }
    /// Whether the method is heun_adaptive.
    bool adaptive() const { return settings_.method == Method::heun_adaptive; }
    /// heun_adaptive's controller state, saved in checkpoints.
    double controller_step() const { return h_adaptive_; }
    /// heun_adaptive's previous error ratio, saved in checkpoints.
    double controller_error() const { return previous_error_; }
    /// Restores the controller's step and previous error (a resumed run).
    void restore_controller(double h, double previous_error) {
        h_adaptive_ = h;
        previous_error_ = previous_error;
    }

    /// Changes method, dt or the guard between steps: the current leg is re-anchored at
    /// `state` for what remains of it (a changed skin rebuilds the force field).
    void set_settings(const StepperSettings& settings, const State& state);
    /// The settings now.
    const StepperSettings& settings() const { return settings_; }

    /// The force field it evaluates.
    ForceField& forces() { return *forces_; }
    /// The force field it evaluates.
    const ForceField& forces() const { return *forces_; }

private:
    /// Anchors the next leg of non-zero length at `state` unless one is under way.
    void start_leg(const State& state);
    /// Anchors the current leg's flow at `state` for `duration` more time.
    void anchor(const State& state, double duration);
    /// One accepted heun_adaptive step landing on min(leg end, event); `last`: it ended the leg.
    double adaptive_step(State& state, double event, long& rejected, bool& last);

    StapleShape shape_;                       ///< the particles' shape
    StepperSettings settings_;                ///< the settings now
    std::unique_ptr<ForceField> forces_;      ///< the force field
    std::unique_ptr<Integrator> integrator_;  ///< the integrator of settings_.method
    std::vector<Leg> legs_;                   ///< the protocol
    std::size_t leg_ = 0;                     ///< the current leg
    bool leg_started_ = false;                ///< the current leg is anchored
    long long leg_steps_ = 0;                 ///< steps done of it
    Flow flow_;                               ///< its flow
    double t_end_ = INFINITY;                 ///< the time it ends
    double h_adaptive_ = 0.0;                 ///< heun_adaptive's next trial step
    double previous_error_ = 1.0;             ///< heun_adaptive's previous error ratio (PI controller)
};

}  // namespace staples
