#include "paper_observable.hpp"

#include "error.hpp"
#include "observables_rotation.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

namespace staples::paper {

const std::vector<double>& PaperSample::angular_velocities() const {
    if (!rates_) rates_ = staples::angular_velocities(state, report.forces, instant.shear_rate);
    return *rates_;
}

double PaperSample::mean_step_rate() const {
    const std::vector<double>* before = instant.theta_before;
    if (!before || before->size() != state.theta.size() || !(instant.step_h > 0) || n == 0)
        return std::numeric_limits<double>::quiet_NaN();
    double sum = 0.0;
    for (int i = 0; i < n; ++i) sum += state.theta[i] - (*before)[i];
    return sum / (n * instant.step_h);
}

std::string fmt(double x) {
    if (!std::isfinite(x)) return "nan";
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.10g", x);
    return buf;
}

std::string csv_row(std::initializer_list<double> v) {
    std::string r;
    for (double x : v) r += (r.empty() ? "" : ",") + fmt(x);
    return r + "\n";
}

double json_number(double x) { return std::isfinite(x) ? x : std::numeric_limits<double>::quiet_NaN(); }

}  // namespace staples::paper
