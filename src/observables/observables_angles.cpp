#include "observables_angles.hpp"

#include <cmath>
#include <numbers>

namespace staples {

double wrap_angle(double theta) {
    constexpr double two_pi = 2 * std::numbers::pi;
    double w = theta - two_pi * std::floor(theta / two_pi);
    if (w >= two_pi) w -= two_pi;  // rounding just below a multiple of 2 pi
    return w;
}

std::complex<double> orientation_moment(const std::vector<double>& theta, int m) {
    if (theta.empty()) return {0.0, 0.0};
    double c = 0, s = 0;
    for (double t : theta) {
        c += std::cos(m * t);
        s += std::sin(m * t);
    }
    const double n = static_cast<double>(theta.size());
    return {c / n, s / n};
}

OrderParameter order_parameter(std::complex<double> moment, int m) {
    OrderParameter o;
    o.S = std::abs(moment);
    o.angle = o.S > 0 ? std::arg(moment) / m : 0.0;
    return o;
}

void add_angle_counts(const std::vector<double>& theta, std::vector<double>& counts) {
    const int bins = static_cast<int>(counts.size());
    if (bins == 0) return;
    const double width = 2 * std::numbers::pi / bins;
    for (double t : theta) {
        int k = static_cast<int>(wrap_angle(t) / width);
        if (k >= bins) k = bins - 1;
        counts[k] += 1.0;
    }
}

std::vector<double> angle_density(const std::vector<double>& theta, int bins) {
    std::vector<double> h(bins, 0.0);
    if (theta.empty() || bins <= 0) return h;
    const double width = 2 * std::numbers::pi / bins;
    add_angle_counts(theta, h);
    for (double& v : h) v /= static_cast<double>(theta.size()) * width;
    return h;
}

std::vector<double> isolated_angle_density(const StapleShape& shape, int bins) {
    // P = ratio / (2 pi f); each bin averaged with Simpson's rule on 32 intervals.
    const double ratio = shape.isolated_rotation_ratio();
    const double width = 2 * std::numbers::pi / bins;
    std::vector<double> out(bins);
    constexpr int n = 32;
    for (int k = 0; k < bins; ++k) {
        double s = 0;
        for (int j = 0; j <= n; ++j) {
            const double t = (k + static_cast<double>(j) / n) * width;
            const double w = (j == 0 || j == n) ? 1 : (j % 2 ? 4 : 2);
            s += w * ratio / (2 * std::numbers::pi * shape.rotation_factor(t));
        }
        out[k] = s / (3.0 * n);
    }
    return out;
}

}  // namespace staples
