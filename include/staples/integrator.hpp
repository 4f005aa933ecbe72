#pragma once
/// \file integrator.hpp
/// Overdamped equations of motion (docs/physics.md) and the fixed-step integrators that
/// advance them: euler, heun (the paper's), rk4, and heun_adaptive (Heun with its Euler
/// predictor as an embedded error estimate and a PI step-size controller).

#include "forces.hpp"
#include "state.hpp"
#include "team.hpp"

#include <string>
#include <vector>

namespace staples {

/// The affine background flow of one stage, anchored at the state the stage starts from:
/// L(t) = L0 exp(-epsilon (t - t0)), gamma(t) = gamma0 + gamma-dot (t - t0).
struct Flow {
    double compression_rate = 0.0;  ///< epsilon (negative: decompression)
    double shear_rate = 0.0;        ///< gamma-dot
    double t0 = 0.0;                ///< time the stage starts
    double L0 = 0.0;                ///< box side then
    double strain0 = 0.0;           ///< gamma0, the strain then

    /// The box at time t.
    Box box_at(double t) const;
};

/// Integration methods by name.
enum class Method {
    euler,          ///< forward Euler
    heun,           ///< Heun's method (explicit trapezoid), the default
    rk4,            ///< classical fourth-order Runge-Kutta
    heun_adaptive,  ///< Heun with an embedded Euler error estimate and a PI step controller
};

/// "euler", "heun", "rk4", "heun_adaptive".
std::string to_string(Method method);
/// Parses a method name; false when unknown.
bool parse_method(const std::string& text, Method& out);
/// Force evaluations per step (per attempt for heun_adaptive).
int evaluations_per_step(Method method);

/// Settings of the adaptive step-size control.
struct AdaptiveControl {
    double tolerance = 1e-4;  ///< RMS over staples of the local error |dr| + reach |dtheta|, in D
    double dt_min = 1e-9;     ///< below this the run stops as unstable
    double dt_max = 1.0;      ///< stability cap
    double skin = 0.5;        ///< no rod end may move more than skin/2 in one step
};

/// Outcome of one adaptive attempt.
struct AdaptiveAttempt {
    bool accepted = false;  ///< the state was replaced
    double error = 0.0;     ///< local error / tolerance
    double h_skin = 0.0;    ///< the step at which the fastest rod end moves skin/2
};

/// Safety bounds checked after every step.
struct StepGuard {
    double max_displacement = 1.0;  ///< largest non-affine rod-end move in one step, in D
};

/// Advances a State with one method, keeping work vectors between steps.
class Integrator {
public:
    /// Integrates with `method` using `forces` for the elastic part.
    Integrator(Method method, ForceField& forces, StepGuard guard = {});

    /// One step of length h from state.time to t_new (= state.time + h up to rounding;
    /// t_new is taken as the new time so that t = t0 + n dt stays exact). On success the
    /// state is replaced and positions are wrapped; on a non-finite value or a step past
    /// the guard it throws SimulationError and leaves the state as it was.
    void step(State& state, const Flow& flow, double h, double t_new);

    /// One heun_adaptive attempt of length h: the Euler predictor y + h k1 and the Heun
    /// corrector differ by the local error estimate. The state is replaced only when the
    /// error is within tolerance, h is within the skin cap and the step guard holds;
    /// otherwise the state is kept and k1 is reused by the next attempt from it.
    AdaptiveAttempt attempt(State& state, const Flow& flow, double h, double t_new, const AdaptiveControl& control);

    /// The method it integrates with.
    Method method() const { return method_; }

private:
    /// Per-staple rates in the force field's internal order (structure of arrays), so
    /// that each thread works on the staples it owns there.
    struct Rates {
        std::vector<double> dsx, dsy;  ///< d(r/L)/dt
        std::vector<double> dtheta;    ///< d(theta)/dt
    };
    /// A configuration in the same order.
    struct Config {
        std::vector<double> sx, sy;  ///< r/L
        std::vector<double> theta;   ///< theta
    };
    /// The largest non-affine rod-end move of a candidate step (or a non-finite value) and
    /// the user index of the staple that makes it.
    struct Move {
        double worst = 0.0;  ///< the move, in D (non-finite: a non-finite value)
        long which = -1;     ///< its staple's user index; -1: none
    };
    /// Sizes the work vectors for n staples.
    void resize(int n);
    /// The state in internal order into s0_ (this member's share), from what the force
    /// field's update() has just gathered.
    void begin(const Team& team, const State& state);
    /// Rates at configuration c and time t, this member's share, calling finish(k, lanes)
    /// for each of its staples once its rate is known (lanes a double: staple k; a vector
    /// of the SIMD layer: the vector of staples from k); `checked`: c is the state the
    /// force field's update() has just checked.
    template <class Finish>
    void rates(const Team& team, const Config& c, const Flow& flow, double t, Rates& out, bool checked,
               Finish&& finish);
    /// The step's move check over the team (the same answer for all members).
    Move largest_move(const Team& team, const State& state, const Flow& flow, double h);
    /// Writes new_ (this member's share) into the state at t_new, positions wrapped.
    void commit(const Team& team, State& state, const Flow& flow, double t_new);
    /// Sets the state's box, strain and time to the flow's at t_new.
    void commit_clock(State& state, const Flow& flow, double t_new) const;
    /// Throws SimulationError for a bad move.
    void check(const Move& move, const State& state) const;

    Method method_;                               ///< the method
    ForceField& forces_;                          ///< the elastic forces
    StepGuard guard_;                             ///< the bounds checked after each step
    InternalForces work_forces_;                  ///< forces and torques of the last rate evaluation
    Config s0_, y1_, new_;                        ///< the step's start, its stage value, its result
    std::vector<double> real_x_, real_y_, err2_;  ///< real positions of a rate evaluation; squared local errors
    Rates k1_, k2_, k3_, k4_;                     ///< the method's stage rates
    PerThread<Move> moves_;                       ///< each member's largest move
    PerThread<double> speeds_;                    ///< each member's fastest rod end (heun_adaptive's skin cap)
    bool k1_valid_ = false;                       ///< k1_ holds the rates at the current state (after a rejection)
    double k1_time_ = 0.0;                        ///< ... at this time
    long k1_order_ = -1;                          ///< ... in this internal order of the force field
};

}  // namespace staples
