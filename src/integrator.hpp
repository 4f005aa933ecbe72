#pragma once
/// \file integrator.hpp
/// Overdamped equations of motion (MODEL.md) and the fixed-step integrators that
/// advance them: euler, heun (the paper's), rk4.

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
enum class Method { euler, heun, rk4 };

/// "euler", "heun", "rk4".
std::string to_string(Method method);
/// Parses a method name; false when unknown.
bool parse_method(const std::string& text, Method& out);
/// Force evaluations per step.
int evaluations_per_step(Method method);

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

    Method method() const { return method_; }

private:
    struct Rates {
        std::vector<Eigen::Vector2d> ds;  // d(r/L)/dt
        std::vector<double> dtheta;
    };
    void rates(const std::vector<Eigen::Vector2d>& scaled, const std::vector<double>& theta,
               const Flow& flow, double t, Rates& out);

    Method method_;
    ForceField& forces_;
    StepGuard guard_;
    Forces work_forces_;
    std::vector<Eigen::Vector2d> s0_, s1_, real_;
    std::vector<double> th1_;
    Rates k1_, k2_, k3_, k4_;
};

}  // namespace staples
