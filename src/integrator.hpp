#pragma once
/// \file integrator.hpp
/// Overdamped equations of motion (MODEL.md) and the fixed-step integrators that
/// advance them: euler, heun (the paper's), rk4, and heun_adaptive (Heun with its Euler
/// predictor as an embedded error estimate and a PI step-size controller).

#include "forces.hpp"
#include "state.hpp"

#include <string>
#include <vector>

namespace staples {

/// The affine background flow of one stage, anchored at the state the stage starts from:
/// L(t) = L0 exp(-epsilon (t - t0)), gamma(t) = gamma0 + gamma-dot (t - t0).
struct Flow {
    double compression_rate = 0.0;  ///< epsilon (negative: decompression)
    double shear_rate = 0.0;        ///< gamma-dot
    double t0 = 0.0;
    double L0 = 0.0;
    double strain0 = 0.0;

    /// The box at time t.
    Box box_at(double t) const;
};

/// Integration methods by name.
enum class Method { euler, heun, rk4, heun_adaptive };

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
    bool accepted = false;
    double error = 0.0;       ///< local error / tolerance
    double h_skin = 0.0;      ///< the step at which the fastest rod end moves skin/2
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
    AdaptiveAttempt attempt(State& state, const Flow& flow, double h, double t_new,
                            const AdaptiveControl& control);

    Method method() const { return method_; }

private:
    struct Rates {
        std::vector<Eigen::Vector2d> ds;  // d(r/L)/dt
        std::vector<double> dtheta;
    };
    void rates(const std::vector<Eigen::Vector2d>& scaled, const std::vector<double>& theta,
               const Flow& flow, double t, Rates& out);

    // Commits s_new/th_new (checked) as the state at t_new.
    void commit(State& state, const Flow& flow, double h, double t_new,
                const std::vector<Eigen::Vector2d>& s_new, const std::vector<double>& th_new);
    // Largest non-affine rod-end move of the candidate step, and which staple.
    double largest_move(const State& state, const Flow& flow, double h,
                        const std::vector<Eigen::Vector2d>& s_new, const std::vector<double>& th_new,
                        int& which) const;

    Method method_;
    ForceField& forces_;
    StepGuard guard_;
    Forces work_forces_;
    std::vector<Eigen::Vector2d> s0_, s1_, real_;
    std::vector<double> th1_;
    Rates k1_, k2_, k3_, k4_;
    std::vector<Eigen::Vector2d> s_new_;
    std::vector<double> th_new_;
    bool k1_valid_ = false;     // k1_ holds the rates at the current state (after a rejection)
    double k1_time_ = 0.0;
};

}  // namespace staples
