#pragma once
/// \file observables_rotation.hpp
/// Rotation under shear (docs/physics.md, "Observables"; the paper's Fig. 11): each staple's
/// angular velocity theta-dot_i = tau_i / I - gamma-dot f(theta_i), and the averages
/// omega-bar = |<theta-dot_i>|, <f(theta_i)>, <|theta-dot_i|>, the variance, and the
/// elastic part -<tau_i>/I, whose sum with <f> (times -gamma-dot) is <theta-dot>.

#include "forces.hpp"
#include "state.hpp"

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

}  // namespace staples
