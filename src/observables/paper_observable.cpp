#include "paper_observable.hpp"

#include "error.hpp"
#include "observables_rotation.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

namespace staples::paper {

namespace {

bool has_step(const Instant& in) {
    return in.theta_before && in.theta_before->size() == in.state.theta.size() && in.step_h > 0;
}

}  // namespace

bool PaperSample::has_rates() const { return !step_rates || has_step(instant); }

const std::vector<double>& PaperSample::angular_velocities() const {
    if (rates_) return *rates_;
    if (!step_rates) {
        rates_ = staples::angular_velocities(state, report.forces, instant.shear_rate);
    } else {
        rates_.emplace(static_cast<std::size_t>(n), std::numeric_limits<double>::quiet_NaN());
        if (has_step(instant))
            for (int i = 0; i < n; ++i) (*rates_)[i] = (state.theta[i] - (*instant.theta_before)[i]) / instant.step_h;
    }
    return *rates_;
}

double PaperSample::mean_step_rate() const {
    if (!has_step(instant) || n == 0) return std::numeric_limits<double>::quiet_NaN();
    double sum = 0.0;
    for (int i = 0; i < n; ++i) sum += state.theta[i] - (*instant.theta_before)[i];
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
