#pragma once
/// \file observables_rotation.hpp
/// Rotation under shear (docs/physics.md, "Observables"; the paper's Fig. 11): each staple's
/// angular velocity theta-dot_i = tau_i / I - gamma-dot f(theta_i), and the averages
/// omega-bar = |<theta-dot_i>|, <f(theta_i)>, <|theta-dot_i|>, the variance, and the
/// elastic part -<tau_i>/I, whose sum with <f> (times -gamma-dot) is <theta-dot>.

#include "forces.hpp"
#include "state.hpp"

#include <optional>
#include <vector>

namespace staples {

/// theta-dot of every staple at this instant (overdamped, k_d A = 1).
std::vector<double> angular_velocities(const State& state, const Forces& forces, double shear_rate);

/// Per-configuration averages over staples.
struct RotationSample {
    double mean_rate = 0.0;      ///< <theta-dot_i> (signed; negative for gamma-dot > 0)
    double mean_abs_rate = 0.0;  ///< <|theta-dot_i|>
    double mean_square = 0.0;    ///< <theta-dot_i^2>
    double mean_f = 0.0;         ///< <f(theta_i)>
    double mean_elastic = 0.0;   ///< <tau_i> / I
};

/// Averages of the given angular velocities, with <f> and <tau>/I from the state.
RotationSample rotation_sample(const State& state, const Forces& forces, const std::vector<double>& rates);

/// The mean of the staples' unwrapped angles, (1/N) sum_i theta_i (the engine keeps theta
/// unwrapped: docs/physics.md, "Equations of motion").
double mean_angle(const State& state);

/// omega-bar from the unwrapped change of theta (docs/physics.md, "Cross-checks of the
/// shear observables"): between successive samples, the change of the mean unwrapped
/// angle and the time between them. Summed over the window they telescope to
///   <theta_i(t_end) - theta_i(t_start)> / (t_end - t_start),
/// a time average of theta-dot over the whole window (no sampling), to set against the
/// average of theta-dot sampled at the instants.
struct AngleIncrements {
    bool has_previous = false;
    double previous_time = 0.0;
    double previous_mean_angle = 0.0;
    /// The increment (d<theta>, dt) since the previous sample, or nothing at the first one.
    struct Step {
        double dtheta = 0.0, dt = 0.0;
    };
    std::optional<Step> add(double time, double mean_theta) {
        std::optional<Step> s;
        if (has_previous) s = Step{mean_theta - previous_mean_angle, time - previous_time};
        has_previous = true;
        previous_time = time;
        previous_mean_angle = mean_theta;
        return s;
    }
};

/// -<tau_i>/I from the antisymmetric part of the stress: sum_i tau_i = -L^2 (P_xy - P_yx)
/// (docs/physics.md), so -<tau_i>/I = L^2 (P_xy - P_yx) / (N I). The same number as the
/// torques' up to rounding; a check that torques and stress share their arms.
double elastic_rate_from_stress(const State& state, const Eigen::Matrix2d& stress);

}  // namespace staples
