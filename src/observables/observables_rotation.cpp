#include "observables_rotation.hpp"

#include <cmath>

namespace staples {

std::vector<double> angular_velocities(const State& state, const Forces& forces, double shear_rate) {
    const int n = state.size();
    std::vector<double> w(n);
    for (int i = 0; i < n; ++i)
        w[i] = forces.torque[i] / state.shape.moment - shear_rate * state.shape.rotation_factor(state.theta[i]);
    return w;
}

RotationSample rotation_sample(const State& state, const Forces& forces, const std::vector<double>& rates) {
    RotationSample s;
    const int n = state.size();
    if (n == 0) return s;
    for (int i = 0; i < n; ++i) {
        s.mean_rate += rates[i];
        s.mean_abs_rate += std::abs(rates[i]);
        s.mean_square += rates[i] * rates[i];
        s.mean_f += state.shape.rotation_factor(state.theta[i]);
        s.mean_elastic += forces.torque[i] / state.shape.moment;
    }
    s.mean_rate /= n;
    s.mean_abs_rate /= n;
    s.mean_square /= n;
    s.mean_f /= n;
    s.mean_elastic /= n;
    return s;
}

double mean_angle(const State& state) {
    const int n = state.size();
    if (n == 0) return 0.0;
    double s = 0;
    for (double t : state.theta) s += t;
    return s / n;
}

double elastic_rate_from_stress(const State& state, const Eigen::Matrix2d& stress) {
    const int n = state.size();
    if (n == 0) return 0.0;
    return state.L * state.L * (stress(0, 1) - stress(1, 0)) / (n * state.shape.moment);
}

}  // namespace staples
